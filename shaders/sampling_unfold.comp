#version 450
// Fold repair after a Jacobi step (DESIGN.md §4 "a step that would fold a
// grid triangle ... is not taken"): the relax kernel checks each sample's
// step against its neighbours' old positions, but neighbours move at the
// same time. Here every sample one of whose 6 grid triangles has uv area
// <= min_area with the new positions goes back to its old position. Run
// twice per step (reverting can expose a fold next to it once).
// CPU reference: unfold_cpu in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(std430, binding = 0) writeonly buffer UvOut { vec2 u_out[]; };
layout(binding = 1) uniform samplerBuffer u_new;  // RG32F view
layout(std430, binding = 2) readonly buffer UvOld { vec2 u_old[]; };
layout(std430, binding = 3) readonly buffer State { RelaxState state; };

SAMPLING_PUSH_RELAX

// Grid triangle (x,y), (x,y)+a, (x,y)+b with sample (x,y) at p: false when
// it exists and its uv area is <= min_area.
bool triangle_ok(int x, int y, int ax, int ay, int bx, int by, vec2 p, float min_area) {
  const int last = int(pc.n) - 1;
  const int xa = x + ax, ya = y + ay, xb = x + bx, yb = y + by;
  if (xa < 0 || ya < 0 || xa > last || ya > last || xb < 0 || yb < 0 || xb > last || yb > last) return true;
  const vec2 ua = texelFetch(u_new, ya * int(pc.n) + xa).xy, ub = texelFetch(u_new, yb * int(pc.n) + xb).xy;
  return cross2(ua - p, ub - p) > min_area;
}

void main() {
  const uint i = gl_GlobalInvocationID.x;
  const uint n = pc.n;
  if (i >= n * n) return;
  if (state.status != 0u) return;
  const int x = int(i % n), y = int(i / n), last = int(n) - 1;
  const float min_area = 1e-6 / float((n - 1u) * (n - 1u));
  const vec2 u_i = texelFetch(u_new, int(i)).xy;
  // The 6 grid triangles (self, a, b), unrolled (no dynamically indexed arrays).
  const bool ok = triangle_ok(x, y, 1, 0, 1, 1, u_i, min_area) && triangle_ok(x, y, 1, 1, 0, 1, u_i, min_area) &&
                  triangle_ok(x, y, 0, 1, -1, 0, u_i, min_area) && triangle_ok(x, y, -1, -1, 0, -1, u_i, min_area) &&
                  triangle_ok(x, y, -1, 0, -1, -1, u_i, min_area) && triangle_ok(x, y, 0, -1, 1, 0, u_i, min_area);
  u_out[i] = ok ? u_i : u_old[i];
}
