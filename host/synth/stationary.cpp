#include "host/synth/stationary.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/common/parallel.h"

namespace meshwave::synth {
namespace {

// g_M of (level, band, channel) at mask pyramid cell `cell` of that level:
// the base table's, then each coefficient-domain region's blended in with its
// mask weight, as synthesize_spectrum_cpu does.
double blended_gain(const SynthesisPlan& plan, uint32_t level, Subband band, uint32_t channel,
                    std::size_t cell) {
  const std::size_t e = BandGains::index(level, band, channel);
  double g = plan.tables[0].original[e];
  for (uint32_t k = 0; k < plan.region_count(); ++k) {
    const double weight = plan.mask_pyramids[k * plan.pyramid_size + cell];
    if (weight != 0.0) g += weight * (double(plan.tables[k + 1].original[e]) - g);
  }
  return g;
}

}  // namespace

void stationary_change_cpu(std::span<double> out, std::span<const double> signal, const SynthesisPlan& plan) {
  const SpectrumLayout& layout = plan.layout;
  layout.validate();
  const std::size_t side = layout.resolution, plane = side * side, levels = layout.levels;
  if (layout.column_stride != 1 || layout.row_stride != side || layout.channel_stride != plane)
    throw InputError("stationary transform: the layout must be planar (" + std::to_string(side) + " x " +
                     std::to_string(side) + " x 3)");
  if (levels < 1 || (std::size_t(1) << (levels - 1)) >= side)
    throw InputError("stationary transform: " + std::to_string(levels) + " levels for a side of " +
                     std::to_string(side));
  if (out.size() != kChannelCount * plane || signal.size() != kChannelCount * plane)
    throw InputError("stationary transform: expected " + std::to_string(kChannelCount * plane) +
                     " values, got " + std::to_string(signal.size()) + " in and " +
                     std::to_string(out.size()) + " out");
  if (plan.tables.empty()) throw InputError("stationary transform: the plan has no gain table");
  for (const BandGains& table : plan.tables)
    if (table.original.size() < BandGains::size(uint32_t(levels)))
      throw InputError("stationary transform: a gain table covers fewer than " + std::to_string(levels) +
                       " levels");
  const uint32_t regions = plan.region_count();
  if (regions > 0 && (plan.pyramid_size < mask_pyramid_size(layout.resolution, layout.levels) ||
                      plan.mask_pyramids.size() < std::size_t(regions) * plan.pyramid_size))
    throw InputError("stationary transform: the plan's region masks do not cover the layout");
  const BandGains& base = plan.tables[0];
  // The signal is copied before `out` is written, so the two may be the same span.
  std::vector<double> coarse(signal.begin(), signal.end()), along_x(out.size()), both(out.size());
  std::fill(out.begin(), out.end(), 0.0);
  // Rows of all three channels at once: row r of channel c is index c * side + r.
  auto for_each_row = [&](auto&& body) {
    parallel_for(
        kChannelCount * side,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t row_index = begin; row_index < end; ++row_index)
            body(static_cast<uint32_t>(row_index / side), row_index % side);
        },
        16);
  };
  for (std::size_t level = 1; level <= levels; ++level) {
    const std::size_t step = std::size_t(1) << (level - 1);
    const auto up_row = [&](const std::vector<double>& a, uint32_t c, std::size_t r) {
      return a.data() + c * plane + ((r + side - step) % side) * side;
    };
    const auto down_row = [&](const std::vector<double>& a, uint32_t c, std::size_t r) {
      return a.data() + c * plane + ((r + step) % side) * side;
    };
    // h_x of c_{l-1}, then c_l = k *y h_x (h_y is formed where the bands are).
    for_each_row([&](uint32_t c, std::size_t r) {
      const double* here = coarse.data() + c * plane + r * side;
      double* x_out = along_x.data() + c * plane + r * side;
      for (std::size_t col = 0; col < side; ++col) {
        const std::size_t left = (col + side - step) % side, right = (col + step) % side;
        x_out[col] = 0.25 * (here[left] + here[right]) + 0.5 * here[col];
      }
    });
    for_each_row([&](uint32_t c, std::size_t r) {
      const double *here = along_x.data() + c * plane + r * side, *up = up_row(along_x, c, r),
                   *down = down_row(along_x, c, r);
      double* b = both.data() + c * plane + r * side;
      for (std::size_t col = 0; col < side; ++col) b[col] = 0.25 * (up[col] + down[col]) + 0.5 * here[col];
    });
    // The bands and their gains (less one), per sample; at the last level also
    // c_L with the LL gain.
    const uint32_t l = static_cast<uint32_t>(level);
    const bool last = level == levels;
    const std::size_t band_side = side >> level;
    for_each_row([&](uint32_t c, std::size_t r) {
      const double g_base[4] = {double(base.original[BandGains::index(l, Subband::HL, c)]),
                                double(base.original[BandGains::index(l, Subband::LH, c)]),
                                double(base.original[BandGains::index(l, Subband::HH, c)]),
                                last ? double(base.original[BandGains::index(l, Subband::LL, c)]) : 1.0};
      const std::size_t offset = std::size_t(c) * plane + r * side;
      const double *up = up_row(coarse, c, r), *down = down_row(coarse, c, r);
      const std::size_t cells = mask_pyramid_offset(layout.resolution, l) + (r >> level) * band_side;
      for (std::size_t col = 0; col < side; ++col) {
        double g[4] = {g_base[0], g_base[1], g_base[2], g_base[3]};
        if (regions > 0) {
          const std::size_t cell = cells + (col >> level);
          g[0] = blended_gain(plan, l, Subband::HL, c, cell);
          g[1] = blended_gain(plan, l, Subband::LH, c, cell);
          g[2] = blended_gain(plan, l, Subband::HH, c, cell);
          if (last) g[3] = blended_gain(plan, l, Subband::LL, c, cell);
        }
        const std::size_t i = offset + col;
        const double along_y = 0.25 * (up[col] + down[col]) + 0.5 * coarse[i];
        const double hl = along_y - both[i], lh = along_x[i] - both[i];
        const double hh = coarse[i] - along_x[i] - along_y + both[i];
        out[i] += (g[0] - 1.0) * hl + (g[1] - 1.0) * lh + (g[2] - 1.0) * hh;
        if (g[3] != 1.0) out[i] += (g[3] - 1.0) * both[i];  // c_L (g_base[3] is 1 below the last level)
      }
    });
    std::swap(coarse, both);
  }
}

}  // namespace meshwave::synth
