// Host mirror of the push constants of the wavelet level passes (shaders/wavelet_common.glsl:
// the fused passes and the small-level tile; dwt_gpu.h). std430: only 4-byte scalars and
// explicit padding; the static_asserts fail the build when one side changes and the other does
// not.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshwave::wavelet {

// Where the bands of one level lie. Offsets and strides in floats (multiples of 4 for the fused
// passes, which address vec4 texels).
struct WaveletLevelPush {
  uint32_t n;                      // side of the plain band; the subbands have side n/2
  uint32_t block_shift;            // fused passes (n >= 16): log2(n / 16), column blocks per strip row
  uint32_t plain_offset;           // first float of the plain band (forward: input; inverse: output)
  uint32_t plain_stride;           // its row stride
  uint32_t plain_channel_stride;   // its channel stride
  uint32_t low_offset;             // first float of the LL band (forward: output; inverse: input)
  uint32_t low_stride;             // its row stride
  uint32_t low_channel_stride;     // its channel stride
  uint32_t detail_stride;          // row stride of the Mallat coefficient array (N)
  uint32_t detail_channel_stride;  // its channel stride (N * N)
  uint32_t pad[2];
};
static_assert(sizeof(WaveletLevelPush) == 48);
static_assert(offsetof(WaveletLevelPush, detail_channel_stride) == 36);

}  // namespace meshwave::wavelet
