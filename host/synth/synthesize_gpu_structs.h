// Host mirrors of the push constants of shaders/synth_spectrum.comp, synth_deformation.comp and
// synth_blend.comp (synthesize.h). std430: only 4-byte scalars and explicit padding; the
// static_asserts fail the build when one side changes and the other does not.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshwave::synth {

// shaders/synth_spectrum.comp and shaders/synth_deformation.comp
struct SynthSpectrumPush {
  uint32_t resolution;      // N
  uint32_t levels;          // L
  uint32_t region_count;    // regions blended per coefficient (gain tables 1..region_count)
  uint32_t pyramid_size;    // floats of one region's mask pyramid
  uint32_t channel_stride;  // element index = channel*channel_stride + row*row_stride + col*column_stride
  uint32_t row_stride;
  uint32_t column_stride;
  uint32_t unused;
};
static_assert(sizeof(SynthSpectrumPush) == 32);
static_assert(offsetof(SynthSpectrumPush, channel_stride) == 16);

// shaders/synth_blend.comp
struct SynthBlendPush {
  uint32_t resolution;
  uint32_t channel_stride;
  uint32_t row_stride;
  uint32_t column_stride;
};
static_assert(sizeof(SynthBlendPush) == 16);

}  // namespace meshwave::synth
