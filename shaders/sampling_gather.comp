#version 450
// Gather: a per-vertex vec4 attribute interpolated at located points with
// their barycentric coordinates (host/sampling/locate.h; CPU reference
// gather_cpu). A point with no triangle gets 0.
#extension GL_GOOGLE_include_directive : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

layout(std430, binding = 0) writeonly buffer Values { vec4 values[]; };
layout(std430, binding = 1) readonly buffer Locations { Location locations[]; };
layout(std430, binding = 2) readonly buffer MeshTriangles { uint mesh_triangles[]; };
layout(std430, binding = 3) readonly buffer Attribute { vec4 vertex_values[]; };
layout(std430, binding = 4) readonly buffer State { RelaxState state; };

layout(push_constant) uniform Push {
  uint count;
  uint check_state;
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  if (pc.check_state != 0u && state.status != 0u) return;
  const Location l = locations[i];
  if (l.triangle == 0xffffffffu) {
    values[i] = vec4(0.0);
    return;
  }
  const uint t = 3u * l.triangle;
  values[i] = l.b0 * vertex_values[mesh_triangles[t]] + l.b1 * vertex_values[mesh_triangles[t + 1u]] +
              l.b2 * vertex_values[mesh_triangles[t + 2u]];
}
