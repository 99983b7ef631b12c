#version 450
// Colour pass of a relaxation step (DESIGN.md §4 "a step that would fold a
// grid triangle in uv is halved for that sample (a few times at most), else
// not taken"): the samples of colour pc.colour = (x + y) mod 3 (1 or 2;
// sampling_relax.comp applies colour 0) apply the step sampling_relax.comp
// stored for them, halved while it would leave one of their 6 grid triangles
// with uv area <= min_area against the neighbours' current uv. No grid
// triangle has two vertices of one colour, so the samples of a pass never
// share a triangle: the check is exact and the grid cannot fold. In place:
// only colour-c samples are written, only other colours' uv are read.
// CPU reference: apply_colour_cpu in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(std430, binding = 0) writeonly buffer UvOut { vec2 u_out[]; };
layout(binding = 1) uniform samplerBuffer u_texels;      // RG32F view of the same buffer
layout(binding = 2) uniform samplerBuffer step_texels;   // RG32F
layout(std430, binding = 3) buffer State { RelaxState state; };

SAMPLING_PUSH_RELAX

vec2 guard_uv(int k) { return texelFetch(u_texels, k).xy; }
#include "sampling_fold_guard.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const uint n = pc.n;
  if (i >= n * n) return;
  if (state.status != 0u) return;
  const int x = int(i % n), y = int(i / n), last = int(n) - 1;
  if (uint(x + y) % 3u != pc.colour) return;
  if ((x == 0 || x == last) && (y == 0 || y == last)) return;  // corners stay
  const vec2 step = texelFetch(step_texels, int(i)).xy;
  if (step == vec2(0.0)) return;
  const vec2 u_i = texelFetch(u_texels, int(i)).xy;
  const vec2 accepted = guarded_position(x, y, u_i, step);
  u_out[i] = accepted;
  // One atomic per subgroup (steps are >= 0: their float bits order as uints).
  const uint step_bits = subgroupMax(floatBitsToUint(length(accepted - u_i)));
  if (subgroupElect()) atomicMax(state.max_step_bits, step_bits);
}
