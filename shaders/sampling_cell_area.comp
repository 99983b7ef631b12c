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

vec3 at(int x, int y) { return texelFetch(v, y * int(pc.n) + x).xyz; }
vec2 uv_at(int x, int y) { return texelFetch(uv, y * int(pc.n) + x).xy; }

// Mirrors sample_area_density() in host/sampling/area_density.cpp.
float sample_area_density(vec2 q) {
  const int side = int(pc.patch_side);
  const float fx = clamp(q.x * float(side) - 0.5, 0.0, float(side - 1));
  const float fy = clamp(q.y * float(side) - 0.5, 0.0, float(side - 1));
  const int x0 = min(int(fx), max(side - 2, 0)), y0 = min(int(fy), max(side - 2, 0));
  const int x1 = min(x0 + 1, side - 1), y1 = min(y0 + 1, side - 1);
  const float tx = fx - float(x0), ty = fy - float(y0);
  const float a = texelFetch(area_density, y0 * side + x0).x, b = texelFetch(area_density, y0 * side + x1).x;
  const float c = texelFetch(area_density, y1 * side + x0).x, d = texelFetch(area_density, y1 * side + x1).x;
  return (a * (1.0 - tx) + b * tx) * (1.0 - ty) + (c * (1.0 - tx) + d * tx) * ty;
}

// Patch area of cell (cx, cy): its uv area times the mean of sigma at k x k points.
float patch_area(int cx, int cy) {
  const vec2 a = uv_at(cx, cy), b = uv_at(cx + 1, cy), c = uv_at(cx + 1, cy + 1), e = uv_at(cx, cy + 1);
  const float uv_area = 0.5 * cross2(c - a, e - b);
  const int k = int(pc.patch_samples);
  float sum = 0.0;
  for (int sy = 0; sy < k; ++sy)
    for (int sx = 0; sx < k; ++sx) {
      const float tx = (float(sx) + 0.5) / float(k), ty = (float(sy) + 0.5) / float(k);
      const vec2 q = (a * (1.0 - tx) + b * tx) * (1.0 - ty) + (e * (1.0 - tx) + c * tx) * ty;
      sum += sample_area_density(q);
    }
  return uv_area * sum / float(k * k);
}


void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= pc.n * pc.n) return;
  if (state.status != 0u) return;
  const int x = int(i % pc.n), y = int(i / pc.n), n = int(pc.n);
  if (x >= n - 1 || y >= n - 1) return;
  if (kPatch) {
    cell_area[i] = patch_area(x, y);
  } else {
    const vec3 a = at(x, y), b = at(x + 1, y), c = at(x + 1, y + 1), e = at(x, y + 1);
    cell_area[i] = 0.5 * length(cross(c - a, e - b));
  }
}
