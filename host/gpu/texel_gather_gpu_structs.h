// Host mirror of the push constants of shaders/gpu_texel_gather.comp (texel_gather.h). std430:
// only 4-byte scalars and explicit padding; the static_assert fails the build when one side
// changes and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::gpu {

struct TexelGatherPush {
  uint32_t count;  // number of gathered values
};
static_assert(sizeof(TexelGatherPush) == 4);

}  // namespace meshwave::gpu
