#include "host/sampling/samples_plot.h"

#include <algorithm>

#include "host/sampling/measures.h"

namespace meshwave::sampling {

plot::Image plot_samples(const SampledSurface& surface, const SamplingGrid& grid,
                         const SamplesPlotOptions& options) {
  plot::Image image(options.size, options.size);
  plot::UvFrame frame;
  frame.size = options.size;
  frame.margin = std::max(8, options.size / 48);
  const uint32_t n = grid.resolution;
  if (options.density_fill && n >= 2) {
    const std::vector<double> density = quad_density(grid.positions, n);
    double mean = 0;
    for (double d : density) mean += d;
    mean /= double(density.size());
    for (uint32_t y = 0; y + 1 < n; ++y)
      for (uint32_t x = 0; x + 1 < n; ++x) {
        const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
        const double ratio = (density[a] + density[b] + density[c] + density[d]) / (4.0 * mean);
        const plot::Color colour = plot::colormap(std::clamp(ratio - 0.5, 0.0, 1.0));
        const plot::Color light{uint8_t(128 + colour.r / 2), uint8_t(128 + colour.g / 2),
                                uint8_t(128 + colour.b / 2)};
        auto px = [&](std::size_t i) { return frame.px(grid.uv[i].x); };
        auto py = [&](std::size_t i) { return frame.py(grid.uv[i].y); };
        image.fill_triangle(px(a), py(a), px(b), py(b), px(c), py(c), light);
        image.fill_triangle(px(a), py(a), px(c), py(c), px(d), py(d), light);
      }
  }
  // M's parameterization, faint.
  const double mesh_alpha =
      std::clamp(2000.0 / double(std::max<std::size_t>(1, surface.triangles.size())), 0.05, 0.35);
  for (const glm::uvec3& t : surface.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 a = surface.uv[t[k]], b = surface.uv[t[(k + 1) % 3]];
      image.line(frame.px(a.x), frame.py(a.y), frame.px(b.x), frame.py(b.y), plot::kGray, mesh_alpha);
    }
  // Grid lines.
  const uint32_t step = options.line_step ? options.line_step : std::max<uint32_t>(1, n / 64);
  auto segment = [&](std::size_t i, std::size_t j) {
    image.line(frame.px(grid.uv[i].x), frame.py(grid.uv[i].y), frame.px(grid.uv[j].x), frame.py(grid.uv[j].y),
               plot::kBlue, 0.9);
  };
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x)
      if (y % step == 0 || y == n - 1) segment(std::size_t(y) * n + x, std::size_t(y) * n + x + 1);
  for (uint32_t x = 0; x < n; ++x)
    for (uint32_t y = 0; y + 1 < n; ++y)
      if (x % step == 0 || x == n - 1) segment(std::size_t(y) * n + x, std::size_t(y + 1) * n + x);
  if (!options.title.empty())
    image.text(frame.margin, 2, options.title, plot::kBlack, std::max(1, options.size / 512));
  return image;
}

void write_samples_png(const std::filesystem::path& path, const SampledSurface& surface,
                       const SamplingGrid& grid, const SamplesPlotOptions& options) {
  plot_samples(surface, grid, options).write_png(path);
}

}  // namespace meshwave::sampling
