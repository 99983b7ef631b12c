#include "host/fourier/fourier_edit.h"

#include <algorithm>
#include <complex>
#include <string>

#include "host/common/errors.h"
#include "host/fourier/fft.h"
#include "host/gpu/context.h"
#include "host/wavelet/signal.h"

namespace meshwave::fourier {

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
  result.band = fx > edge && fy > edge ? synth::Subband::HH : fx > edge ? synth::Subband::HL : synth::Subband::LH;
  return result;
}

std::vector<glm::dvec3> fourier_displacement(std::span<const glm::dvec3> original,
                                             std::span<const glm::dvec3> proxy,
                                             std::span<const glm::dvec3> edited, int resolution,
                                             const synth::BandGains& gains, const FourierEditOptions& options) {
  const std::size_t plane = std::size_t(resolution) * resolution;
  if (resolution < 4 || resolution > 4096 || (resolution & (resolution - 1)) != 0)
    throw InputError("fourier edit: resolution " + std::to_string(resolution) + " is not a power of two in 4..4096");
  if (original.size() != plane || proxy.size() != plane || edited.size() != plane)
    throw InputError("fourier edit: the grid signals need " + std::to_string(plane) + " samples each");
  int max_levels = 0;
  while ((resolution >> (max_levels + 1)) >= 2) ++max_levels;
  if (gains.levels < 1 || int(gains.levels) > max_levels ||
      gains.original.size() != synth::BandGains::size(gains.levels) ||
      gains.deformation.size() != synth::BandGains::size(gains.levels))
    throw InputError("fourier edit: gains for " + std::to_string(gains.levels) + " levels do not fit an " +
                     std::to_string(resolution) + "^2 grid (1.." + std::to_string(max_levels) + ")");

  // Residuals r = s - Coons(s) of M and of the deformation M'_i - M_i (linear).
  const std::vector<double> original_planar = wavelet::to_planar(original);
  std::vector<double> delta_planar(3 * plane);
  for (std::size_t i = 0; i < plane; ++i)
    for (int c = 0; c < 3; ++c) delta_planar[c * plane + i] = edited[i][c] - proxy[i][c];
  std::vector<double> original_patch(3 * plane), delta_patch(3 * plane);
  wavelet::coons_patch(original_patch, original_planar, resolution);
  wavelet::coons_patch(delta_patch, delta_planar, resolution);

  // Six channels in one batch: r_M (x, y, z), then r_D.
  std::vector<std::complex<float>> signal(6 * plane), spectrum(6 * plane);
  for (std::size_t k = 0; k < 3 * plane; ++k) {
    signal[k] = float(original_planar[k] - original_patch[k]);
    signal[3 * plane + k] = float(delta_planar[k] - delta_patch[k]);
  }
  const bool gpu = options.backend == Backend::gpu;
  if (gpu)
    fft2_gpu(gpu::Context::shared(), spectrum, signal, resolution, 6, FftDirection::forward);
  else
    fft2_cpu(spectrum, signal, resolution, 6, FftDirection::forward);

  // f = (g_M - 1) F(r_M) + g_D F(r_D), per bin and channel.
  const int levels = static_cast<int>(gains.levels);
  std::vector<std::complex<float>> combined(3 * plane);
  for (int ky = 0; ky < resolution; ++ky)
    for (int kx = 0; kx < resolution; ++kx) {
      const FourierBand b = fourier_band(resolution, levels, kx, ky);
      const std::size_t bin = std::size_t(ky) * resolution + kx;
      for (uint32_t c = 0; c < 3; ++c) {
        const std::size_t g = synth::BandGains::index(b.level, b.band, c);
        combined[c * plane + bin] = (gains.original[g] - 1.0f) * spectrum[c * plane + bin] +
                                    gains.deformation[g] * spectrum[(3 + c) * plane + bin];
      }
    }
  std::vector<std::complex<float>> back(3 * plane);
  if (gpu)
    fft2_gpu(gpu::Context::shared(), back, combined, resolution, 3, FftDirection::inverse);
  else
    fft2_cpu(back, combined, resolution, 3, FftDirection::inverse);

  std::vector<glm::dvec3> displacement(plane);
  for (std::size_t i = 0; i < plane; ++i)
    for (int c = 0; c < 3; ++c) displacement[i][c] = double(back[c * plane + i].real()) + delta_patch[c * plane + i];
  return displacement;
}

}  // namespace meshwave::fourier
