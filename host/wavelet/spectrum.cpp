#include "host/wavelet/spectrum.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "host/common/errors.h"

namespace meshwave::wavelet {
namespace {

void check(std::span<const double> coefficients, int resolution, int levels) {
  DwtOptions options;
  options.levels = levels;
  resolve_levels(resolution, options);  // throws on a bad N or depth
  const std::size_t plane = std::size_t(resolution) * resolution;
  if (coefficients.empty() || coefficients.size() % plane != 0)
    throw InputError("wavelet spectrum: " + std::to_string(coefficients.size()) +
                     " coefficients are not whole " + std::to_string(resolution) + "x" +
                     std::to_string(resolution) + " channels");
}

double block_energy(const double* a, int stride, const BandRect& r) {
  double e = 0.0;
  for (int y = r.y0; y < r.y0 + r.size; ++y)
    for (int x = r.x0; x < r.x0 + r.size; ++x)
      e += a[std::size_t(y) * stride + x] * a[std::size_t(y) * stride + x];
  return e;
}

}  // namespace

std::vector<BandEnergy> band_energies(std::span<const double> coefficients, int resolution, int levels) {
  check(coefficients, resolution, levels);
  const std::size_t plane = std::size_t(resolution) * resolution;
  std::vector<BandEnergy> out;
  for (std::size_t c = 0; c < coefficients.size() / plane; ++c) {
    const double* a = coefficients.data() + c * plane;
    const std::size_t first = out.size();
    out.push_back(
        {int(c), levels, Band::LL, block_energy(a, resolution, band_rect(resolution, levels, Band::LL))});
    for (int level = levels; level >= 1; --level)
      for (Band band : {Band::HL, Band::LH, Band::HH})
        out.push_back({int(c), level, band, block_energy(a, resolution, band_rect(resolution, level, band))});
    double total = 0.0;
    for (std::size_t i = first; i < out.size(); ++i) total += out[i].energy;
    for (std::size_t i = first; i < out.size(); ++i)
      out[i].fraction = total > 0 ? out[i].energy / total : 0.0;
  }
  return out;
}

plot::Image coefficient_picture(std::span<const double> coefficients, int resolution, int levels,
                                const CoefficientPictureOptions& options) {
  check(coefficients, resolution, levels);
  if (options.panel_size < 8 || options.decades <= 0)
    throw InputError("coefficient picture: panel size must be >= 8 and decades > 0");
  const std::size_t plane = std::size_t(resolution) * resolution;
  const int channels = static_cast<int>(coefficients.size() / plane);
  const int panel = std::min(options.panel_size, resolution);
  const int block = std::max(1, resolution / panel);
  const int margin = 12, top = 20;
  plot::Image image(channels * (panel + margin) + margin, panel + top + margin, plot::kWhite);
  const char* names[] = {"x", "y", "z"};
  for (int c = 0; c < channels; ++c) {
    const double* a = coefficients.data() + c * plane;
    double peak = 0.0;
    for (std::size_t i = 0; i < plane; ++i) peak = std::max(peak, std::abs(a[i]));
    const double hi = std::log10(std::max(peak, 1e-300)), lo = hi - options.decades;
    const int x0 = margin + c * (panel + margin), y0 = top;
    for (int py = 0; py < panel; ++py)
      for (int px = 0; px < panel; ++px) {
        double m = 0.0;  // max-pool the block
        for (int by = 0; by < block; ++by)
          for (int bx = 0; bx < block; ++bx)
            m = std::max(m, std::abs(a[std::size_t(py * block + by) * resolution + px * block + bx]));
        const double t = m > 0 ? (std::log10(m) - lo) / (hi - lo) : 0.0;
        image.set(x0 + px, y0 + py, plot::colormap(std::clamp(t, 0.0, 1.0)));
      }
    if (options.band_lines)
      for (int level = 1; level <= levels; ++level) {
        const double h = double(resolution >> level) / block;
        image.line(x0 + h, y0, x0 + h, y0 + 2 * h, plot::kWhite, 0.8);
        image.line(x0, y0 + h, x0 + 2 * h, y0 + h, plot::kWhite, 0.8);
      }
    image.text(x0, 6, c < 3 ? std::string(names[c]) : "c" + std::to_string(c), plot::kBlack, 1);
  }
  return image;
}

}  // namespace meshwave::wavelet
