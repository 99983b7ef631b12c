#version 450
// Area of each grid cell (x, y)-(x+1, y+1), x, y < n-1, stored at y*n + x,
// for sampling_density.comp (each cell once instead of once per corner).
// kPatch = false: the chord quad over its 4 corners, |(v_c - v_a) x (v_d - v_b)| / 2
// (DESIGN.md §4); kPatch = true: the patch density of the coarse levels — the
// cell's uv area times sigma averaged over k x k points of the cell
// (host/sampling/area_density.h).
// CPU reference: density_cpu in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(constant_id = 0) const bool kPatch = false;

layout(std430, binding = 0) writeonly buffer CellArea { float cell_area[]; };
// Texel views: RGBA32F, RG32F, R32F (sigma on patch_side^2 texels).
layout(binding = 1) uniform samplerBuffer v;
layout(binding = 2) uniform samplerBuffer uv;
layout(binding = 3) uniform samplerBuffer area_density;
layout(std430, binding = 4) readonly buffer State { RelaxState state; };

SAMPLING_PUSH_RELAX

#include "sampling_cell_area.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n * pc.n) return;
  if (state.status != 0u) return;
  const int x = int(i % pc.n), y = int(i / pc.n), n = int(pc.n);
  if (x >= n - 1 || y >= n - 1) return;
  cell_area[i] = cell_area_at(x, y);
}
