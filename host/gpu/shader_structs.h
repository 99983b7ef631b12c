// Host mirrors of the push-constant and buffer structs the GLSL compute
// shaders declare, one section per stage, each with static_asserts on size
// and layout so a change on one side that is not made on the other fails the
// build. std430 rules: vec2 aligns to 8, vec3/vec4 to 16; structs here use
// only 4-byte scalars and explicit padding.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshwave::gpu {

// ---- gpu: reduce (shaders/gpu_reduce_sum.comp) -------------------------------
struct ReduceSumPush {
  uint32_t count;          // number of input values
  uint32_t per_thread;     // values each invocation sums before the tree
};
static_assert(sizeof(ReduceSumPush) == 8);

// ---- sampling (shaders/sampling_*.comp) --------------------------------------

// ---- wavelet (shaders/wavelet_*.comp) ----------------------------------------

// ---- synth (shaders/synth_*.comp) --------------------------------------------

// ---- render (shaders/render_*) -----------------------------------------------

}  // namespace meshwave::gpu
