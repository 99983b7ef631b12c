// Where each wavelet coefficient of an N x N x 3 geometry signal lives, as
// the synthesizer sees it (DESIGN.md steps 5-6). The synthesizer only needs
// to know, for every stored coefficient, its level, its subband and its
// position inside that band; this struct is that knowledge, written down in
// one place so it can follow the wavelet module's storage.
//
// Arrangement (Mallat's, the one PyWavelets' `coeffs_to_array` and JPEG 2000
// use): the N x N array of one channel holds, for level l = 1 (finest) .. L
// (coarsest), with h = N >> l,
//   HL_l at rows [0, h),  cols [h, 2h)   (high-pass along x = along a row)
//   LH_l at rows [h, 2h), cols [0, h)    (high-pass along y = down a column)
//   HH_l at rows [h, 2h), cols [h, 2h)
// and LL_L at rows [0, N >> L), cols [0, N >> L). Row r, column c of the
// array is sample row r, column c of the grid at the finest level.
//
// Storage of the three channels: element index
//   channel * channel_stride + row * row_stride + col * column_stride
// which covers planar (channel_stride = N*N, row_stride = N, column_stride = 1)
// and interleaved (channel_stride = 1, row_stride = channels*N, column_stride
// = channels, e.g. 4 for vec4 with a padding lane) storage.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace meshwave::synth {

// The four subbands of a 2D dyadic level. First letter: the filter applied
// along x (along a row); second: along y (down a column). LL exists only at
// the coarsest level. Same names, order and placement as
// meshwave::wavelet::Band (host/wavelet/dwt.h), whose transform this follows.
enum class Subband : uint32_t { LL = 0, HL = 1, LH = 2, HH = 3 };
constexpr uint32_t kSubbandCount = 4;
constexpr uint32_t kChannelCount = 3;

// Lower-case name ("ll", "lh", "hl", "hh") and the inverse; returns false on
// an unknown name (case-insensitive).
const char* subband_name(Subband band);
bool parse_subband(const std::string& name, Subband& band);

// Where one stored coefficient sits in the decomposition.
struct CoefficientSite {
  uint32_t level = 0;  // 1 = finest .. L = coarsest
  Subband band = Subband::LL;
  uint32_t band_row = 0;     // row inside the band, 0 .. (N >> level) - 1
  uint32_t band_column = 0;  // column inside the band
};

struct SpectrumLayout {
  uint32_t resolution = 0;  // N, a power of two
  uint32_t levels = 0;      // L, 1 <= L <= log2(N)
  uint32_t channel_stride = 0;
  uint32_t row_stride = 0;
  uint32_t column_stride = 0;
  uint32_t element_count = 0;  // floats the storage spans (>= the largest index + 1)

  // Planar storage: channel c is a contiguous row-major N x N block.
  static SpectrumLayout planar(uint32_t resolution, uint32_t levels);
  // Interleaved storage with `lanes` floats per sample (3, or 4 for vec4).
  static SpectrumLayout interleaved(uint32_t resolution, uint32_t levels, uint32_t lanes);

  std::size_t index(uint32_t channel, uint32_t row, uint32_t column) const {
    return std::size_t(channel) * channel_stride + std::size_t(row) * row_stride +
           std::size_t(column) * column_stride;
  }
  // Level, band and band position of array cell (row, column).
  CoefficientSite site(uint32_t row, uint32_t column) const;
  // Throws InputError naming the problem when N is not a power of two >= 2,
  // L is out of range, or the strides overlap or exceed element_count.
  void validate() const;
};

}  // namespace meshwave::synth
