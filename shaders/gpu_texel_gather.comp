#version 450
// out_values[i] = values[indices[i]] through a uniform texel buffer (vec4
// texels): the kernel that checks the texel-view path of host/gpu (views at an
// offset, R32G32B32A32 formats). Mirrors meshwave::gpu::TexelGatherPush
// (host/gpu/texel_gather_gpu_structs.h).
layout(local_size_x = 64) in;

layout(std430, binding = 0) writeonly buffer Out { vec4 out_values[]; };
layout(binding = 1) uniform samplerBuffer values;
layout(std430, binding = 2) readonly buffer Indices { uint indices[]; };

layout(push_constant) uniform Push {
  uint count;  // number of gathered values
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= pc.count) return;
  out_values[i] = texelFetch(values, int(indices[i]));
}
