// Point location in a planar triangulation (host/sampling/locate.h; CPU
// reference locate_one in host/sampling/locate.cpp, same arithmetic in float),
// shared by sampling_locate.comp and sampling_relax.comp (which re-locates each
// sample it moves). Walk from `hint` (with use_hint), crossing the edge with the
// most negative barycentric coordinate, up to pc.max_walk steps; else search the
// uniform bucket grid outwards from the point's cell, ring by ring. A point
// inside no triangle (outside the domain, or in a sliver that a zero-area
// triangle leaves) gets the triangle it is least outside of, with its
// barycentric coordinates clamped to that triangle.
//
// The includer declares, before the include: mesh_uv(k), mesh_triangles(k),
// vertex_value(k) (the per-vertex vec4 that gather_at interpolates);
// the texel views adjacency_texels (R32I), bucket_start_texels and
// bucket_triangle_texels (R32UI); and push constants pc.grid_size, pc.origin_x,
// pc.origin_y, pc.cell_w, pc.cell_h, pc.max_walk (the bucket grid), and the
// Location struct (sampling_common.glsl).

const float kInsideTolerance = 1e-6;

bool barycentric(uint t, vec2 p, out vec3 b) {
  const vec2 p0 = mesh_uv(mesh_triangles(3u * t));
  const vec2 p1 = mesh_uv(mesh_triangles(3u * t + 1u));
  const vec2 p2 = mesh_uv(mesh_triangles(3u * t + 2u));
  const float area = cross2(p1 - p0, p2 - p0);
  b = vec3(0.0);
  if (!(area > 0.0)) return false;
  b.x = cross2(p1 - p, p2 - p) / area;
  b.y = cross2(p2 - p, p0 - p) / area;
  b.z = cross2(p0 - p, p1 - p) / area;
  return true;
}

// Squared distance from p to triangle t's closest point (on an edge: p is
// outside), and that point's barycentric coordinates.
float closest_point(uint t, vec2 p, out vec3 b) {
  const vec2 q[3] = vec2[3](mesh_uv(mesh_triangles(3u * t)), mesh_uv(mesh_triangles(3u * t + 1u)),
                            mesh_uv(mesh_triangles(3u * t + 2u)));
  float best = 3.0e38;
  b = vec3(1.0, 0.0, 0.0);
  for (uint k = 0u; k < 3u; ++k) {
    const vec2 a = q[(k + 1u) % 3u], c = q[(k + 2u) % 3u];
    const vec2 d = c - a;
    const float len2 = dot(d, d);
    const float s = len2 > 0.0 ? clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const vec2 e = p - (a + s * d);
    const float dist = dot(e, e);
    if (dist < best) {
      best = dist;
      vec3 w = vec3(0.0);
      w[(k + 1u) % 3u] = 1.0 - s;
      w[(k + 2u) % 3u] = s;
      b = w;
    }
  }
  return best;
}

// The location of p; `hint` is where the walk starts when use_hint (a triangle
// index, or anything out of range for the bucket search).
Location locate_point(vec2 p, uint hint, bool use_hint) {
  const uint triangle_count = uint(textureSize(mesh_triangle_texels)) / 3u;
  uint t = hint;
  vec3 b = vec3(0.0);
  bool found = false;
  if (use_hint && t < triangle_count) {
    for (uint step = 0u; step < pc.max_walk; ++step) {
      if (!barycentric(t, p, b)) break;
      const float m = min(b.x, min(b.y, b.z));
      if (m >= -kInsideTolerance) {
        found = true;
        break;
      }
      const uint k = (b.x == m) ? 0u : ((b.y == m) ? 1u : 2u);
      const int next = texelFetch(adjacency_texels, int(3u * t + k)).x;
      if (next < 0) break;
      t = uint(next);
    }
  }
  if (!found) {
    const int g = int(pc.grid_size);
    const int cx = clamp(int(floor((p.x - pc.origin_x) / pc.cell_w)), 0, g - 1);
    const int cy = clamp(int(floor((p.y - pc.origin_y) / pc.cell_h)), 0, g - 1);
    uint best = 0xffffffffu;
    float best_distance = 3.0e38;
    vec3 best_b = vec3(0.0);
    int last_ring = g - 1;
    for (int r = 0; r <= last_ring && !found; ++r) {
      for (int dy = -r; dy <= r && !found; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= g) continue;
        for (int dx = -r; dx <= r && !found; ++dx) {
          if (max(abs(dx), abs(dy)) != r) continue;
          const int x = cx + dx;
          if (x < 0 || x >= g) continue;
          const uint cell = uint(y * g + x);
          const uint first = texelFetch(bucket_start_texels, int(cell)).x;
          const uint end = texelFetch(bucket_start_texels, int(cell + 1u)).x;
          for (uint k = first; k < end; ++k) {
            const uint candidate = texelFetch(bucket_triangle_texels, int(k)).x;
            vec3 cb;
            if (!barycentric(candidate, p, cb)) continue;
            if (min(cb.x, min(cb.y, cb.z)) >= -kInsideTolerance) {
              found = true;
              best = candidate;
              best_b = cb;
              break;
            }
            vec3 nb;
            const float d = closest_point(candidate, p, nb);
            if (d < best_distance) {
              best_distance = d;
              best = candidate;
              best_b = nb;
            }
          }
        }
      }
      // Outside every triangle: the nearest may be one ring further out.
      if (best != 0xffffffffu && last_ring == g - 1) last_ring = min(g - 1, r + 1);
    }
    t = best;
    b = best_b;
  }
  Location result;
  result.triangle = t;
  result.b0 = b.x;
  result.b1 = b.y;
  result.b2 = b.z;
  return result;
}

// The per-vertex value interpolated at a location (vec4(0) for none); mirrors gather_cpu
// (host/sampling/locate.cpp).
vec4 gather_at(Location l) {
  const uint t = l.triangle;
  if (t == 0xffffffffu) return vec4(0.0);
  return l.b0 * vertex_value(mesh_triangles(3u * t)) + l.b1 * vertex_value(mesh_triangles(3u * t + 1u)) +
         l.b2 * vertex_value(mesh_triangles(3u * t + 2u));
}
