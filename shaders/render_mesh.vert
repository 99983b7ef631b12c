#version 450
// Vertex pulling for the offscreen mesh renderer (host/render/rasterize_gpu.cpp):
// vertex v of the draw is corner v % 3 of triangle v / 3; the three corners
// are read so the flat (geometric) normal is exact. Orthographic camera.
layout(std430, set = 0, binding = 0) readonly buffer Positions { vec4 positions[]; };
layout(std430, set = 0, binding = 1) readonly buffer Normals { vec4 normals[]; };
layout(std430, set = 0, binding = 2) readonly buffer Colors { vec4 colors[]; };
layout(std430, set = 0, binding = 3) readonly buffer Triangles { uint triangles[]; };

layout(push_constant) uniform Push {
  vec4 center;
  vec4 right;
  vec4 up;
  vec4 forward;
  vec4 light;
  vec4 wire_color;
  uint flags;
  float wire_width;
  uint pad0, pad1;
} push;

layout(location = 0) noperspective out vec3 out_bary;
layout(location = 1) out vec3 out_color;
layout(location = 2) out vec3 out_normal;
layout(location = 3) flat out vec3 out_face_normal;

void main() {
  const uint triangle = uint(gl_VertexIndex) / 3u;
  const uint corner = uint(gl_VertexIndex) % 3u;
  const uint i0 = triangles[3u * triangle], i1 = triangles[3u * triangle + 1u],
             i2 = triangles[3u * triangle + 2u];
  const vec3 p0 = positions[i0].xyz, p1 = positions[i1].xyz, p2 = positions[i2].xyz;
  const uint index = corner == 0u ? i0 : (corner == 1u ? i1 : i2);
  const vec3 p = corner == 0u ? p0 : (corner == 1u ? p1 : p2);
  const vec3 rel = p - push.center.xyz;
  gl_Position = vec4(dot(rel, push.right.xyz), -dot(rel, push.up.xyz),
                     dot(rel, push.forward.xyz) + push.forward.w, 1.0);
  out_bary = vec3(corner == 0u ? 1.0 : 0.0, corner == 1u ? 1.0 : 0.0, corner == 2u ? 1.0 : 0.0);
  out_color = colors[index].rgb;
  out_normal = normals[index].xyz;
  const vec3 n = cross(p1 - p0, p2 - p0);
  const float len = length(n);
  out_face_normal = len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0);
}
