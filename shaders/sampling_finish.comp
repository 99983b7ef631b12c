#version 450
// One workgroup: sums the per-workgroup partials and updates the relaxation
// state. stage 0: means of the density and of D_M. stage 1: mean of L (the
// geometric-mean normalization of W), the stop criterion
// |R|^-1 sum |D^ - T^| (paper Eq. 3 on the quad density), and the decision:
// stop on the criterion (literal mode: on the step size, as the paper
// prints), stop on the cap, stop on a stall (coarse levels: stall_window
// checks without the criterion falling below best * (1 - stall_improvement)),
// or take one more step.
// CPU reference: the same decisions in relax_level_cpu (host/sampling/relax.cpp).
#extension GL_GOOGLE_include_directive : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(std430, binding = 0) buffer State { RelaxState state; };
layout(std430, binding = 1) readonly buffer Partials { vec2 partials[]; };
// Workgroup counts of the per-sample kernels (VkDispatchIndirectCommand x 2:
// local size 256 at 0, local size 64 at 4), set to 0 once the level stops so
// that the rest of the submission dispatches nothing.
layout(std430, binding = 2) buffer Indirect { uint dispatch_args[8]; };

SAMPLING_PUSH_RELAX

shared vec2 tile[256];

void main() {
  const uint local = gl_LocalInvocationID.x;
  if (state.status != 0u) return;
  vec2 sum = vec2(0.0);
  for (uint k = local; k < pc.partial_count; k += 256u) sum += partials[k];
  tile[local] = sum;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (local < stride) tile[local] += tile[local + stride];
    barrier();
  }
  if (local != 0u) return;
  const vec2 mean = tile[0] / float(pc.n * pc.n);
  if (pc.stage == 0u) {
    state.mean_density = mean.x;
    state.mean_target = mean.y;
    return;
  }
  state.mean_log_weight = mean.x;
  state.error = mean.y;
  if (state.checks == 0u) state.first_error = mean.y;
  if (state.checks == 0u || mean.y < state.best_error * (1.0 - pc.stall_improvement)) {
    state.best_error = mean.y;
    state.best_check = state.checks;
  }
  state.checks += 1u;
  uint status = 0u;
  if (pc.mode == 0u) {
    if (mean.y < pc.epsilon) status = 1u;
  } else if (state.checks > 1u && uintBitsToFloat(state.max_step_bits) < pc.step_tolerance) {
    status = 1u;
  }
  if (status == 0u && state.iterations >= pc.cap) status = 2u;
  if (status == 0u && pc.stall_window > 0u && state.checks - 1u - state.best_check >= pc.stall_window)
    status = 3u;
  if (status == 0u) {
    state.iterations += 1u;
    state.max_step_bits = 0u;
  }
  state.status = status;
  if (status != 0u) {
    dispatch_args[0] = 0u;
    dispatch_args[4] = 0u;
  }
}
