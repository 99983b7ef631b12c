// The fold guard of the relaxation step (DESIGN.md §4: "a step that would fold a grid
// triangle in uv is halved for that sample (a few times at most), else not taken"), used by
// sampling_relax.comp in every colour pass.
// CPU reference: host/sampling/fold_guard.h (guarded_position).
// The includer declares SAMPLING_PUSH_RELAX and, before the include,
//   vec2 guard_uv(int k);  // the current uv of grid sample k (index y*n + x)

// Grid triangle (x,y), (x,y)+a, (x,y)+b with sample (x,y) at p: false when it exists and its
// uv area is <= min_area.
bool guard_triangle_ok(int x, int y, int ax, int ay, int bx, int by, vec2 p, float min_area) {
  const int last = int(pc.n) - 1;
  const int xa = x + ax, ya = y + ay, xb = x + bx, yb = y + by;
  if (xa < 0 || ya < 0 || xa > last || ya > last || xb < 0 || yb < 0 || xb > last || yb > last) return true;
  const vec2 ua = guard_uv(ya * int(pc.n) + xa), ub = guard_uv(yb * int(pc.n) + xb);
  return cross2(ua - p, ub - p) > min_area;
}

// Sample (x,y)'s position after the guarded step: u_i + step (clamped to the square), the step
// halved up to pc.max_halvings times while one of its 6 grid triangles would fold, else u_i.
vec2 guarded_position(int x, int y, vec2 u_i, vec2 step) {
  const float min_area = 1e-6 / float((pc.n - 1u) * (pc.n - 1u));
  for (uint h = 0u; h <= pc.max_halvings; ++h) {
    const vec2 candidate = clamp(u_i + step, vec2(0.0), vec2(1.0));
    // The 6 grid triangles (self, a, b), counter-clockwise, unrolled.
    if (guard_triangle_ok(x, y, 1, 0, 1, 1, candidate, min_area) &&
        guard_triangle_ok(x, y, 1, 1, 0, 1, candidate, min_area) &&
        guard_triangle_ok(x, y, 0, 1, -1, 0, candidate, min_area) &&
        guard_triangle_ok(x, y, -1, -1, 0, -1, candidate, min_area) &&
        guard_triangle_ok(x, y, -1, 0, -1, -1, candidate, min_area) &&
        guard_triangle_ok(x, y, 0, -1, 1, 0, candidate, min_area))
      return candidate;
    step *= 0.5;
  }
  return u_i;
}
