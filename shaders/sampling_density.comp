#version 450
// Per-sample density of the resampled mesh M_R (DESIGN.md §4), unnormalized:
// corrected mode: q(j) / A_q(j), q = incident grid quads (4, 2 or 1), A_q
// their total 3D area (quad area = |(v_c - v_a) x (v_d - v_b)| / 2);
// literal mode (paper Eq. 2 on M_R): (n(j) + 1) / (area of the triangle
// 1-ring), n(j) the valence. Both are later divided by their mean, which is
// all the relaxation needs (the global factors A_Q/|Q| and A(M_R)/|M_R|
// cancel). Writes one partial sum per workgroup of (density, D_M) where D_M
// is the original vertex density gathered into v.w (zhou's target).
// CPU reference: density_cpu in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(std430, binding = 0) writeonly buffer Density { float density[]; };
layout(std430, binding = 1) writeonly buffer Partials { vec2 partials[]; };
layout(std430, binding = 2) readonly buffer Samples3d { vec4 v[]; };
layout(std430, binding = 3) readonly buffer State { RelaxState state; };

SAMPLING_PUSH_RELAX

shared vec2 tile[256];

vec3 at(int x, int y) { return v[y * int(pc.n) + x].xyz; }

float triangle_area(vec3 a, vec3 b, vec3 c) { return 0.5 * length(cross(b - a, c - a)); }

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const uint local = gl_LocalInvocationID.x;
  const uint count = pc.n * pc.n;
  if (state.status != 0u) return;  // uniform: every invocation returns
  vec2 mine = vec2(0.0);
  if (i < count) {
    const int n = int(pc.n);
    const int x = int(i % pc.n), y = int(i / pc.n);
    float d;
    if (pc.mode == 0u) {
      float area = 0.0;
      float quads = 0.0;
      for (int cy = y - 1; cy <= y; ++cy)
        for (int cx = x - 1; cx <= x; ++cx) {
          if (cx < 0 || cy < 0 || cx >= n - 1 || cy >= n - 1) continue;
          const vec3 a = at(cx, cy), b = at(cx + 1, cy), c = at(cx + 1, cy + 1), e = at(cx, cy + 1);
          area += 0.5 * length(cross(c - a, e - b));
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
    mine = vec2(d, v[i].w);
  }
  tile[local] = mine;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (local < stride) tile[local] += tile[local + stride];
    barrier();
  }
  if (local == 0u) partials[gl_WorkGroupID.x] = tile[0];
}
