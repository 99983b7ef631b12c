// Area of grid cell (cx, cy)-(cx+1, cy+1) (DESIGN.md §4): kPatch = false:
// the chord quad over its 4 corners, |(v_c - v_a) x (v_d - v_b)| / 2;
// kPatch = true: the patch density of the coarse levels, the cell's uv area
// times sigma averaged over k x k points of the cell
// (host/sampling/area_density.h). Used by sampling_cell_area.comp (each cell
// once) and by sampling_density.comp on small grids (each cell once per
// corner, a dispatch less). The includer declares kPatch, SAMPLING_PUSH_RELAX
// and the texel views v (RGBA32F), uv (RG32F), area_density (R32F).
// CPU reference: density_cpu in host/sampling/relax.cpp.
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

float cell_area_at(int cx, int cy) {
  if (kPatch) return patch_area(cx, cy);
  const vec3 a = at(cx, cy), b = at(cx + 1, cy), c = at(cx + 1, cy + 1), e = at(cx, cy + 1);
  return 0.5 * length(cross(c - a, e - b));
}
