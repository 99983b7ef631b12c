#version 450
// The proxy deformation at the samples (paper §3 "v_i = S(u_i)" applied to
// D = M'_i - M_i; host/pipeline/deformation_gather.h, gather_planar_cpu):
//   out[c * count + i] = sum_k weights[i][k] * values[vertices[i][k]][c]
// with the table of each sample's three proxy vertices and renormalized
// barycentric weights made once per session. Every read is a texel fetch
// (one vector gather on llvmpipe, where a storage-buffer load at a
// per-invocation address is a per-lane loop); the output is planar, the
// layout the Coons residual and the DWT read. Mirrors
// meshwave::pipeline::PipelineGatherPush
// (host/pipeline/deformation_gather_gpu_structs.h).
layout(local_size_x = 64) in;

layout(std430, binding = 0) writeonly buffer Out { float out_values[]; };
layout(binding = 1) uniform usamplerBuffer vertices;  // RGBA32UI: v0, v1, v2, unused
layout(binding = 2) uniform samplerBuffer weights;    // RGBA32F: w0, w1, w2, unused
layout(binding = 3) uniform samplerBuffer values;     // RGBA32F: one vec4 per proxy vertex

layout(push_constant) uniform Push {
  uint count;
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  const uvec4 v = texelFetch(vertices, int(i));
  const vec4 w = texelFetch(weights, int(i));
  const vec3 d = w.x * texelFetch(values, int(v.x)).xyz + w.y * texelFetch(values, int(v.y)).xyz +
                 w.z * texelFetch(values, int(v.z)).xyz;
  out_values[i] = d.x;
  out_values[pc.count + i] = d.y;
  out_values[2u * pc.count + i] = d.z;
}
