#include "host/fourier/fourier_edit.h"

#include <algorithm>
#include <complex>
#include <string>

#include "host/common/errors.h"
#include "host/fourier/fft.h"
#include "host/gpu/context.h"
#include "host/wavelet/signal.h"

namespace meshwave::fourier {

namespace {

// The signal's residual over the transformed grid (3 side^2: the odd
// extension of s - B, or s - Coons(s), or s) and its patch (3 N^2; zero
// for BoundaryHandling::none).
void boundary_residual(std::vector<double>& residual, std::vector<double>& patch,
                       std::span<const double> planar, int resolution, wavelet::BoundaryHandling boundary) {
  const std::size_t plane = std::size_t(resolution) * resolution;
  const int side = wavelet::transform_side(boundary, resolution);
  patch.assign(3 * plane, 0.0);
  residual.assign(3 * std::size_t(side) * side, 0.0);
  if (boundary == wavelet::BoundaryHandling::odd_extension) {
    wavelet::odd_extension_cpu(residual, patch, planar, resolution);
    return;
  }
  if (boundary == wavelet::BoundaryHandling::coons_residual) wavelet::coons_patch(patch, planar, resolution);
  for (std::size_t k = 0; k < 3 * plane; ++k) residual[k] = planar[k] - patch[k];
}

void dft(std::span<std::complex<float>> out, std::span<const std::complex<float>> in, int side, int channels,
         FftDirection direction, Backend backend) {
  if (backend == Backend::gpu)
    fft2_gpu(gpu::Context::shared(), out, in, side, channels, direction);
  else
    fft2_cpu(out, in, side, channels, direction);
}

// The real part of the middle N x N of three planar side x side channels,
// plus `patch` (3 N^2, may be empty), as one dvec3 per sample.
std::vector<glm::dvec3> middle(std::span<const std::complex<float>> back, int side, int resolution,
                               std::span<const double> patch) {
  const std::size_t plane = std::size_t(resolution) * resolution, side_plane = std::size_t(side) * side;
  const std::size_t origin = (std::size_t(side) - resolution) / 2;
  std::vector<glm::dvec3> out(plane);
  for (std::size_t y = 0; y < std::size_t(resolution); ++y)
    for (std::size_t x = 0; x < std::size_t(resolution); ++x) {
      const std::size_t i = y * resolution + x, e = (y + origin) * side + x + origin;
      for (int c = 0; c < 3; ++c)
        out[i][c] = double(back[c * side_plane + e].real()) + (patch.empty() ? 0.0 : patch[c * plane + i]);
    }
  return out;
}

}  // namespace

FourierBand fourier_band(int resolution, int levels, int kx, int ky) {
  const int fx = std::min(kx, resolution - kx), fy = std::min(ky, resolution - ky);
  const int peak = std::max(fx, fy);
  FourierBand result;
  if (peak <= (resolution >> (levels + 1))) {
    result.level = static_cast<uint32_t>(levels);
    result.band = synth::Subband::LL;
    return result;
  }
  int level = 1;
  while (level < levels && peak <= (resolution >> (level + 1))) ++level;
  const int edge = resolution >> (level + 1);
  result.level = static_cast<uint32_t>(level);
  result.band = fx > edge && fy > edge ? synth::Subband::HH
                : fx > edge            ? synth::Subband::HL
                                       : synth::Subband::LH;
  return result;
}

std::vector<glm::dvec3> fourier_displacement(std::span<const glm::dvec3> original,
                                             std::span<const glm::dvec3> proxy,
                                             std::span<const glm::dvec3> edited, int resolution,
                                             const synth::BandGains& gains,
                                             const FourierEditOptions& options) {
  const std::size_t plane = std::size_t(resolution) * resolution;
  if (resolution < 4 || resolution > 4096 || (resolution & (resolution - 1)) != 0)
    throw InputError("fourier edit: resolution " + std::to_string(resolution) +
                     " is not a power of two in 4..4096");
  if (original.size() != plane || proxy.size() != plane || edited.size() != plane)
    throw InputError("fourier edit: the grid signals need " + std::to_string(plane) + " samples each");
  int max_levels = 0;
  while ((resolution >> (max_levels + 1)) >= 2) ++max_levels;
  if (gains.levels < 1 || int(gains.levels) > max_levels ||
      gains.original.size() != synth::BandGains::size(gains.levels) ||
      gains.deformation.size() != synth::BandGains::size(gains.levels))
    throw InputError("fourier edit: gains for " + std::to_string(gains.levels) + " levels do not fit an " +
                     std::to_string(resolution) + "^2 grid (1.." + std::to_string(max_levels) + ")");

  // Residuals r = s - B(s) (or s - Coons(s)) of M and of the deformation
  // M'_i - M_i (linear), extended to the transformed grid.
  const std::vector<double> original_planar = wavelet::to_planar(original);
  std::vector<double> delta_planar(3 * plane);
  for (std::size_t i = 0; i < plane; ++i)
    for (int c = 0; c < 3; ++c) delta_planar[c * plane + i] = edited[i][c] - proxy[i][c];
  const int side = wavelet::transform_side(options.boundary, resolution);
  const std::size_t side_plane = std::size_t(side) * side;
  std::vector<double> original_residual, original_patch, delta_residual, delta_patch;
  boundary_residual(original_residual, original_patch, original_planar, resolution, options.boundary);
  boundary_residual(delta_residual, delta_patch, delta_planar, resolution, options.boundary);

  // Six channels in one batch: r_M (x, y, z), then r_D.
  std::vector<std::complex<float>> signal(6 * side_plane), spectrum(6 * side_plane);
  for (std::size_t k = 0; k < 3 * side_plane; ++k) {
    signal[k] = float(original_residual[k]);
    signal[3 * side_plane + k] = float(delta_residual[k]);
  }
  dft(spectrum, signal, side, 6, FftDirection::forward, options.backend);

  // f = (g_M - 1) F(r_M) + g_D F(r_D), per bin and channel.
  const int levels = static_cast<int>(gains.levels);
  std::vector<std::complex<float>> combined(3 * side_plane);
  for (int ky = 0; ky < side; ++ky)
    for (int kx = 0; kx < side; ++kx) {
      const FourierBand b = fourier_band(side, levels, kx, ky);
      const std::size_t bin = std::size_t(ky) * side + kx;
      for (uint32_t c = 0; c < 3; ++c) {
        const std::size_t g = synth::BandGains::index(b.level, b.band, c);
        combined[c * side_plane + bin] = (gains.original[g] - 1.0f) * spectrum[c * side_plane + bin] +
                                         gains.deformation[g] * spectrum[(3 + c) * side_plane + bin];
      }
    }
  std::vector<std::complex<float>> back(3 * side_plane);
  dft(back, combined, side, 3, FftDirection::inverse, options.backend);
  const std::vector<glm::dvec3> displacement = middle(back, side, resolution, delta_patch);
  return displacement;
}

std::vector<glm::dvec3> fourier_detail(std::span<const glm::dvec3> samples, int resolution,
                                       const synth::BandGains& gains, int detail_levels,
                                       const FourierEditOptions& options) {
  const std::size_t plane = std::size_t(resolution) * resolution;
  if (resolution < 8 || resolution > 4096 || (resolution & (resolution - 1)) != 0)
    throw InputError("fourier detail: resolution " + std::to_string(resolution) +
                     " is not a power of two in 8..4096");
  if (samples.size() != plane)
    throw InputError("fourier detail: the grid signal needs " + std::to_string(plane) + " samples");
  if (gains.levels < 1 || gains.deformation.size() != synth::BandGains::size(gains.levels) ||
      detail_levels < 1 || detail_levels > int(gains.levels))
    throw InputError("fourier detail: " + std::to_string(detail_levels) + " detail levels of " +
                     std::to_string(gains.levels));
  const int side = wavelet::transform_side(options.boundary, resolution);
  const std::size_t side_plane = std::size_t(side) * side;
  std::vector<double> residual, patch;
  boundary_residual(residual, patch, wavelet::to_planar(samples), resolution, options.boundary);
  std::vector<std::complex<float>> signal(3 * side_plane), spectrum(3 * side_plane), back(3 * side_plane);
  for (std::size_t k = 0; k < signal.size(); ++k) signal[k] = float(residual[k]);
  dft(spectrum, signal, side, 3, FftDirection::forward, options.backend);
  const int levels = static_cast<int>(gains.levels);
  for (int ky = 0; ky < side; ++ky)
    for (int kx = 0; kx < side; ++kx) {
      const FourierBand b = fourier_band(side, levels, kx, ky);
      const bool detail = b.band != synth::Subband::LL && int(b.level) <= detail_levels;
      const std::size_t bin = std::size_t(ky) * side + kx;
      for (uint32_t c = 0; c < 3; ++c)
        spectrum[c * side_plane + bin] *=
            detail ? gains.deformation[synth::BandGains::index(b.level, b.band, c)] : 0.0f;
    }
  dft(back, spectrum, side, 3, FftDirection::inverse, options.backend);
  const std::vector<glm::dvec3> detail = middle(back, side, resolution, {});
  return detail;
}

}  // namespace meshwave::fourier
