// Host mirror of the push constants of shaders/fourier_stockham.comp (fft.h). std430: only
// 4-byte scalars and explicit padding; the static_assert fails the build when one side changes
// and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::fourier {

// One radix-2 pass over every line.
struct FourierPassPush {
  uint32_t n;               // line length (a power of two)
  uint32_t ns;              // sub-transform size of this pass: 1, 2, ..., n/2
  uint32_t element_stride;  // between neighbours along a line (1: rows, n: columns)
  uint32_t line_stride;     // between lines (n: rows, 1: columns)
  uint32_t lines;           // lines per channel
  uint32_t channel_stride;  // n * n
  float scale;              // factor on the output (1/n^2 on the inverse's last pass)
  uint32_t pad;
};
static_assert(sizeof(FourierPassPush) == 32);

}  // namespace meshwave::fourier
