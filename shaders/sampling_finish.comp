#version 450
// One workgroup: sums the per-subgroup partials of sampling_density.comp
// (stage 0) or sampling_weights.comp (stage 1) and updates the relaxation
// state (sampling_finish.glsl). Large grids only: small ones do this in the
// last subgroup of those kernels (their kFusedFinish).
// CPU reference: the same decisions in relax_level_cpu (host/sampling/relax.cpp).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(std430, binding = 0) buffer State { RelaxState state; };
layout(std430, binding = 1) readonly buffer Partials { vec2 partials[]; };
// Workgroup counts (VkDispatchIndirectCommand x 2: the per-sample kernels at 0,
// the colour passes at 4), set to 0 once the level stops so that the rest of
// the submission dispatches nothing.
layout(std430, binding = 2) buffer Indirect { uint dispatch_args[8]; };

SAMPLING_PUSH_RELAX

#include "sampling_finish.glsl"

shared vec2 tile[256];

void main() {
  const uint local = gl_LocalInvocationID.x;
  if (state.status != 0u) return;
  // The partials the density / weights dispatch stored: pc.partial_count
  // workgroups of 256 x their subgroups (the same local size as this kernel,
  // so the same gl_NumSubgroups).
  const uint partial_count = pc.partial_count * gl_NumSubgroups;
  vec2 sum = vec2(0.0);
  for (uint k = local; k < partial_count; k += 256u) sum += partials[k];
  tile[local] = sum;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (local < stride) tile[local] += tile[local + stride];
    barrier();
  }
  if (local == 0u) finish_stage(pc.stage, tile[0]);
}
