#include "host/synth/spectrum_layout.h"

#include <algorithm>
#include <bit>
#include <cctype>

#include "host/common/errors.h"

namespace meshwave::synth {

const char* subband_name(Subband band) {
  switch (band) {
    case Subband::LL:
      return "ll";
    case Subband::HL:
      return "hl";
    case Subband::LH:
      return "lh";
    case Subband::HH:
      return "hh";
  }
  return "?";
}

bool parse_subband(const std::string& name, Subband& band) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  for (uint32_t b = 0; b < kSubbandCount; ++b) {
    if (lower == subband_name(Subband(b))) {
      band = Subband(b);
      return true;
    }
  }
  return false;
}

SpectrumLayout SpectrumLayout::planar(uint32_t resolution, uint32_t levels) {
  SpectrumLayout layout;
  layout.resolution = resolution;
  layout.levels = levels;
  layout.column_stride = 1;
  layout.row_stride = resolution;
  layout.channel_stride = resolution * resolution;
  layout.element_count = kChannelCount * resolution * resolution;
  return layout;
}

SpectrumLayout SpectrumLayout::interleaved(uint32_t resolution, uint32_t levels, uint32_t lanes) {
  SpectrumLayout layout;
  layout.resolution = resolution;
  layout.levels = levels;
  layout.channel_stride = 1;
  layout.column_stride = lanes;
  layout.row_stride = lanes * resolution;
  layout.element_count = lanes * resolution * resolution;
  return layout;
}

CoefficientSite SpectrumLayout::site(uint32_t row, uint32_t column) const {
  CoefficientSite s;
  const uint32_t coarsest = resolution >> levels;
  const uint32_t m = std::max(row, column);
  if (m < coarsest) {
    s.level = levels;
    s.band = Subband::LL;
    s.band_row = row;
    s.band_column = column;
    return s;
  }
  // m in [h, 2h) with h = N >> level.
  const uint32_t h = std::bit_floor(m);
  s.level = static_cast<uint32_t>(std::countr_zero(resolution) - std::countr_zero(h));
  const bool low_rows = row < h, low_columns = column < h;
  s.band = low_rows ? Subband::HL : (low_columns ? Subband::LH : Subband::HH);
  s.band_row = low_rows ? row : row - h;
  s.band_column = low_columns ? column : column - h;
  return s;
}

void SpectrumLayout::validate() const {
  if (resolution < 2 || !std::has_single_bit(resolution))
    throw InputError("spectrum layout: resolution " + std::to_string(resolution) +
                     " is not a power of two >= 2");
  const uint32_t max_levels = static_cast<uint32_t>(std::countr_zero(resolution));
  if (levels < 1 || levels > max_levels)
    throw InputError("spectrum layout: " + std::to_string(levels) + " levels, expected 1.." +
                     std::to_string(max_levels) + " for resolution " + std::to_string(resolution));
  if (column_stride == 0 || row_stride == 0 || channel_stride == 0)
    throw InputError("spectrum layout: a stride is 0");
  // The three channels of one cell, and the cells, must not overlap: the
  // smallest stride pattern that is valid is either planar or interleaved.
  const bool interleaved = std::size_t(kChannelCount) * channel_stride <= column_stride &&
                           std::size_t(column_stride) * resolution <= row_stride;
  const bool planar = std::size_t(column_stride) * resolution <= row_stride &&
                      std::size_t(row_stride) * resolution <= channel_stride;
  if (!interleaved && !planar)
    throw InputError("spectrum layout: strides (channel " + std::to_string(channel_stride) + ", row " +
                     std::to_string(row_stride) + ", column " + std::to_string(column_stride) +
                     ") make coefficients overlap");
  const std::size_t last = index(kChannelCount - 1, resolution - 1, resolution - 1);
  if (last >= element_count)
    throw InputError("spectrum layout: element_count " + std::to_string(element_count) +
                     " is smaller than the largest index + 1 (" + std::to_string(last + 1) + ")");
}

}  // namespace meshwave::synth
