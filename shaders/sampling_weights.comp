#version 450
// Weights of the relaxation (DESIGN.md §4, paper Eq. 5 + integrating factor):
// D^ = density / mean, T^ = 1 (adaptive) or D_M / mean D_M (zhou),
// r = (T^ + p) / (D^ + p), L = log W + beta log r (literal mode: L = 0,
// W is not used), and the stop criterion term |D^ - T^|. Writes (r, L) per
// sample and one partial sum of (L, |D^ - T^|) per workgroup.
// CPU reference: weights_cpu in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#define SAMPLING_WORKGROUP_SUM
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

// Specialization constants (see sampling_density.comp): literal mode, zhou's target.
layout(constant_id = 0) const bool kLiteral = false;
layout(constant_id = 1) const bool kZhou = false;

layout(std430, binding = 0) writeonly buffer RatioLog { vec2 ratio_log[]; };
layout(std430, binding = 1) writeonly buffer Partials { vec2 partials[]; };
layout(std430, binding = 2) readonly buffer Density { float density[]; };
layout(std430, binding = 3) readonly buffer Samples3d { vec4 v[]; };
layout(std430, binding = 4) readonly buffer LogWeight { float log_weight[]; };
layout(std430, binding = 5) readonly buffer State { RelaxState state; };

SAMPLING_PUSH_RELAX

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const uint local = gl_LocalInvocationID.x;
  if (state.status != 0u) return;
  vec2 mine = vec2(0.0);
  if (i < pc.n * pc.n) {
    const float d = density[i] / state.mean_density;
    const float t = kZhou ? v[i].w / state.mean_target : 1.0;
    const float r = (t + pc.p_relative) / (d + pc.p_relative);
    const float l = !kLiteral ? log_weight[i] + pc.beta * log(r) : 0.0;
    ratio_log[i] = vec2(r, l);
    mine = vec2(l, abs(d - t));
  }
  const vec2 total = workgroup_sum(mine);
  if (local == 0u) partials[gl_WorkGroupID.x] = total;
}
