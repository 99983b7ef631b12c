// samples.png: the sampling grid in uv over M's parameterization (as the
// paper's Fig. 3k/3l and Fig. 4 show it), drawn with host/plot.
#pragma once

#include <filesystem>
#include <string>

#include "host/plot/image.h"
#include "host/sampling/sample.h"

namespace meshwave::sampling {

struct SamplesPlotOptions {
  // Width and height in pixels.
  int size = 1024;
  // Draw every line_step-th grid line; 0 = automatic (every line up to N = 64,
  // then N/64, i.e. every 8th at N = 512).
  uint32_t line_step = 0;
  // Fill the grid cells by their quad density relative to the mean
  // (colour map over [0.5, 1.5]; uniform = one colour).
  bool density_fill = true;
  // Title in the top-left corner (empty: none).
  std::string title;
};

plot::Image plot_samples(const SampledSurface& surface, const SamplingGrid& grid,
                         const SamplesPlotOptions& options = {});

// plot_samples + atomic PNG write.
void write_samples_png(const std::filesystem::path& path, const SampledSurface& surface,
                       const SamplingGrid& grid, const SamplesPlotOptions& options = {});

}  // namespace meshwave::sampling
