#version 450
// Point location in a planar triangulation (host/sampling/locate.h; CPU
// reference locate_cpu, same arithmetic in float): each point located by
// sampling_locate.glsl (walk from the triangle already stored in its location
// when use_hint, else the uniform bucket grid). Variant kGather also
// interpolates a per-vertex attribute at the located point.
#extension GL_GOOGLE_include_directive : require
#include "sampling_common.glsl"

layout(local_size_x = 64) in;

layout(std430, binding = 0) buffer Locations { Location locations[]; };
// Read-only data through texel views (on llvmpipe a texelFetch at a
// per-invocation address is a vector gather, an SSBO load a per-lane loop):
// RG32F, RG32F, R32UI (exactly the triangles), R32I, R32UI, R32UI.
layout(binding = 1) uniform samplerBuffer point_texels;
layout(binding = 2) uniform samplerBuffer mesh_uv_texels;
layout(binding = 3) uniform usamplerBuffer mesh_triangle_texels;
layout(binding = 4) uniform isamplerBuffer adjacency_texels;
layout(binding = 5) uniform usamplerBuffer bucket_start_texels;
layout(binding = 6) uniform usamplerBuffer bucket_triangle_texels;
vec2 mesh_uv(uint k) { return texelFetch(mesh_uv_texels, int(k)).xy; }
uint mesh_triangles(uint k) { return texelFetch(mesh_triangle_texels, int(k)).x; }
layout(std430, binding = 7) readonly buffer State { RelaxState state; };
// kGather (a specialization constant): also interpolates the RGBA32F
// per-vertex attribute at the located point (sampling_gather.comp's function)
// into `values` — the first locate of a relaxation level.
layout(constant_id = 0) const bool kGather = false;
layout(std430, binding = 8) writeonly buffer Values { vec4 values[]; };
layout(binding = 9) uniform samplerBuffer vertex_value_texels;
vec4 vertex_value(uint k) { return texelFetch(vertex_value_texels, int(k)); }

layout(push_constant) uniform Push {
  uint count;
  uint grid_size;
  float origin_x;
  float origin_y;
  float cell_w;
  float cell_h;
  uint use_hint;
  uint max_walk;
  uint check_state;
  uint pad0;
  uint pad1;
  uint pad2;
} pc;

#include "sampling_locate.glsl"

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  if (pc.check_state != 0u && state.status != 0u) return;
  const vec2 p = texelFetch(point_texels, int(i)).xy;
  const Location result = locate_point(p, locations[i].triangle, pc.use_hint != 0u);
  locations[i] = result;
  if (kGather) values[i] = gather_at(result);
}
