#version 450
// Weights of the relaxation (DESIGN.md §4, paper Eq. 5 + integrating factor):
// D^ = density / mean, T^ = 1 (adaptive) or D_M / mean D_M (zhou),
// r = (T^ + p) / (D^ + p), L = log W + beta log r (literal mode: L = 0,
// W is not used), and the stop criterion term |D^ - T^|. Writes (r, L) per
// sample and one partial sum of (L, |D^ - T^|) per subgroup; their sum goes
// to sampling_finish.comp, or with kFusedFinish (small grids) to the last
// subgroup of this dispatch, which takes the stop decision (finish stage 1,
// sampling_finish.glsl).
// CPU reference: the weights loop in relax_level_cpu (host/sampling/relax.cpp).
#extension GL_GOOGLE_include_directive : require
#define SAMPLING_SUBGROUP_PARTIALS
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

// Specialization constants (see sampling_density.comp): literal mode, zhou's target, finish here.
layout(constant_id = 0) const bool kLiteral = false;
layout(constant_id = 1) const bool kZhou = false;
layout(constant_id = 2) const bool kFusedFinish = false;

layout(std430, binding = 0) writeonly buffer RatioLog { vec2 ratio_log[]; };
layout(std430, binding = 1) coherent buffer Partials { vec2 partials[]; };
// Texel views (see sampling_density.comp): R32F, RGBA32F, R32F.
layout(binding = 2) uniform samplerBuffer density_texels;
layout(binding = 3) uniform samplerBuffer v_texels;
layout(binding = 4) uniform samplerBuffer log_weight_texels;
layout(std430, binding = 5) coherent buffer State { RelaxState state; };
layout(std430, binding = 6) buffer Indirect { uint dispatch_args[8]; };

SAMPLING_PUSH_RELAX

#include "sampling_finish.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (state.status != 0u) return;  // uniform: every invocation returns
  vec2 mine = vec2(0.0);
  if (i < pc.n * pc.n) {
    const float d = texelFetch(density_texels, int(i)).x / state.mean_density;
    const float t = kZhou ? texelFetch(v_texels, int(i)).w / state.mean_target : 1.0;
    const float r = (t + pc.p_relative) / (d + pc.p_relative);
    const float l = !kLiteral ? texelFetch(log_weight_texels, int(i)).x + pc.beta * log(r) : 0.0;
    ratio_log[i] = vec2(r, l);
    mine = vec2(l, abs(d - t));
  }
  const vec2 sub = subgroupAdd(mine);
  if (kFusedFinish)
    finish_if_last_subgroup(1u, sub);
  else if (subgroupElect())
    partials[subgroup_partial_index()] = sub;
}
