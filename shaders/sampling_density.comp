#version 450
// Per-sample density of the resampled mesh M_R (DESIGN.md §4), unnormalized:
// corrected mode: q(j) / A_q(j), q = incident grid quads (4, 2 or 1), A_q
// their total area (each cell's area computed once by sampling_cell_area.comp,
// or on small grids by each of its corners, kInlineCells);
// literal mode (paper Eq. 2 on M_R): (n(j) + 1) / (area of the triangle
// 1-ring), n(j) the valence. Both are later divided by their mean, which is
// all the relaxation needs (the global factors A_Q/|Q| and A(M_R)/|M_R|
// cancel). Writes one partial sum per subgroup of (density, D_M) where D_M
// is the original vertex density gathered into v.w (zhou's target); their
// sum goes to sampling_finish.comp, or with kFusedFinish (small grids) to the
// last subgroup of this dispatch (finish stage 0, sampling_finish.glsl).
// CPU reference: density_cpu in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#define SAMPLING_SUBGROUP_PARTIALS
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

// 0: corrected (quad areas from sampling_cell_area.comp); 1: literal (paper
// Eq. 2). A specialization constant: llvmpipe runs both sides of a branch
// under a lane mask, so the unused variant must not be in the code at all.
layout(constant_id = 0) const uint kVariant = 0u;
layout(constant_id = 1) const bool kFusedFinish = false;
// Small grids: each sample computes its (up to 4) cells' areas itself
// (sampling_cell_area.glsl, kPatch as sampling_cell_area.comp) instead of
// reading them from sampling_cell_area.comp's output: a dispatch less.
layout(constant_id = 2) const bool kInlineCells = false;
layout(constant_id = 3) const bool kPatch = false;

layout(std430, binding = 0) writeonly buffer Density { float density[]; };
layout(std430, binding = 1) coherent buffer Partials { vec2 partials[]; };
// Texel views (RGBA32F, RG32F): on llvmpipe a texelFetch at a per-invocation
// address is a vector gather, an SSBO load a per-lane loop.
layout(binding = 2) uniform samplerBuffer v;
layout(std430, binding = 3) coherent buffer State { RelaxState state; };
// Corrected mode: the area of cell (x, y) at y*n + x (R32F view).
layout(binding = 4) uniform samplerBuffer cell_area;
layout(std430, binding = 5) buffer Indirect { uint dispatch_args[8]; };
// kInlineCells: the cell corners' uv (RG32F) and sigma (R32F) of the patch density.
layout(binding = 6) uniform samplerBuffer uv;
layout(binding = 7) uniform samplerBuffer area_density;

SAMPLING_PUSH_RELAX

#include "sampling_finish.glsl"

#include "sampling_cell_area.glsl"
float triangle_area(vec3 a, vec3 b, vec3 c) { return 0.5 * length(cross(b - a, c - a)); }

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const uint count = pc.n * pc.n;
  if (state.status != 0u) return;  // uniform: every invocation returns
  vec2 mine = vec2(0.0);
  if (i < count) {
    const int n = int(pc.n);
    const int x = int(i % pc.n), y = int(i / pc.n);
    float d;
    if (kVariant != 1u) {
      float area = 0.0;
      float quads = 0.0;
      for (int cy = y - 1; cy <= y; ++cy)
        for (int cx = x - 1; cx <= x; ++cx) {
          if (cx < 0 || cy < 0 || cx >= n - 1 || cy >= n - 1) continue;
          area += kInlineCells ? cell_area_at(cx, cy) : texelFetch(cell_area, cy * n + cx).x;
          quads += 1.0;
        }
      d = quads / max(area, 1e-20);
    } else {
      const vec3 s = at(x, y);
      float area = 0.0;
      float triangles = 0.0;
      if (x < n - 1 && y < n - 1) {
        area += triangle_area(s, at(x + 1, y), at(x + 1, y + 1));
        area += triangle_area(s, at(x + 1, y + 1), at(x, y + 1));
        triangles += 2.0;
      }
      if (x > 0 && y < n - 1) {
        area += triangle_area(s, at(x, y + 1), at(x - 1, y));
        triangles += 1.0;
      }
      if (x > 0 && y > 0) {
        area += triangle_area(s, at(x - 1, y - 1), at(x, y - 1));
        area += triangle_area(s, at(x - 1, y), at(x - 1, y - 1));
        triangles += 2.0;
      }
      if (x < n - 1 && y > 0) {
        area += triangle_area(s, at(x, y - 1), at(x + 1, y));
        triangles += 1.0;
      }
      const bool border = x == 0 || y == 0 || x == n - 1 || y == n - 1;
      const float valence = triangles + (border ? 1.0 : 0.0);
      d = (valence + 1.0) / max(area, 1e-20);
    }
    density[i] = d;
    mine = vec2(d, texelFetch(v, int(i)).w);
  }
  const vec2 sub = subgroupAdd(mine);
  if (kFusedFinish)
    finish_if_last_subgroup(0u, sub);
  else if (subgroupElect())
    partials[subgroup_partial_index()] = sub;
}
