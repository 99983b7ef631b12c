// Host mirror of the push constants of shaders/gpu_reduce_sum.comp (reduce.h). std430: only
// 4-byte scalars and explicit padding; the static_assert fails the build when one side changes
// and the other does not.
#pragma once

#include <cstdint>

namespace meshwave::gpu {

struct ReduceSumPush {
  uint32_t count;       // number of input values
  uint32_t per_thread;  // values each invocation sums before the tree
};
static_assert(sizeof(ReduceSumPush) == 8);

}  // namespace meshwave::gpu
