// Shading shared by render_mesh.frag; host/render/rasterize.cpp mirrors it
// line by line for the CPU reference rasterizer (keep the two identical).
//
// base:        surface colour (linear 0..1)
// face_normal: unit geometric normal of the triangle (CCW winding)
// vertex_normal: interpolated smooth normal (any length)
// smooth_shading: use vertex_normal instead of face_normal
// view_dir:    unit direction the camera looks along
// light:       unit direction towards the light
vec3 render_shade(vec3 base, vec3 face_normal, vec3 vertex_normal, bool smooth_shading,
                  vec3 view_dir, vec3 light) {
  const bool front = dot(face_normal, view_dir) <= 0.0;
  vec3 n = face_normal;
  if (smooth_shading) {
    const float len = length(vertex_normal);
    if (len > 1e-20) n = vertex_normal / len;
  }
  if (!front) {
    n = -n;
    base = base * vec3(0.70, 0.76, 0.95);  // back faces: a cooler tint
  }
  const vec3 to_eye = -view_dir;
  const float key = max(dot(n, light), 0.0);
  const float fill = max(dot(n, to_eye), 0.0);
  const vec3 h = normalize(light + to_eye);
  const float specular = pow(max(dot(n, h), 0.0), 40.0);
  return clamp(base * (0.16 + 0.62 * key + 0.22 * fill) + vec3(0.10 * specular), 0.0, 1.0);
}

// Opacity in [0, 1] of a wireframe line `width` pixels wide centred on the
// nearest triangle edge, from the barycentric coordinates and their
// per-pixel rate of change (fwidth). Lines fade (down to 0.3) on triangles
// whose altitudes are under 4 line widths, so dense meshes stay readable.
float render_wire_alpha(vec3 bary, vec3 bary_fwidth, float width) {
  const vec3 pixels = bary / max(bary_fwidth, vec3(1e-12));
  const float edge = min(min(pixels.x, pixels.y), pixels.z);
  const vec3 altitude = 1.0 / max(bary_fwidth, vec3(1e-12));  // pixels from an edge to its vertex
  const float density_fade = clamp(min(min(altitude.x, altitude.y), altitude.z) / (4.0 * width), 0.3, 1.0);
  return clamp(0.5 * width + 0.5 - edge, 0.0, 1.0) * density_fade;
}
