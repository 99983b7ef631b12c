#version 450
// Inverse sampling of the displacement (paper §2 step 7; DESIGN.md "Inverse
// sampling"; host/pipeline/inverse_sampling.h, displace_at_vertices_cpu):
// every original vertex, located in a triangle of the sampling grid R,
// gets the displacement interpolated there with its barycentric coordinates
// (renormalized):
//
//   d(sample) = inverse (+ patch) (+ offset)    (three planar channels each:
//               the inverse side x side with the N x N grid in its middle,
//               patch and offset N x N)
//   out[3 v + c] = sum_k b_k d_c(corner k) / sum_k b_k
//
// R's triangles are implicit: triangle t is half 0 (a, a+1, a+N+1) or half 1
// (a, a+N+1, a+N) of quad q = t / 2, a = (q / (N-1)) N + q % (N-1)
// (host/sampling/sample.h SamplingGrid::triangles()), so no index buffer is
// read. Every read is a texel fetch (one vector gather on llvmpipe, where a
// storage-buffer load at a per-invocation address is a per-lane loop).
// Mirrors meshwave::pipeline::PipelineDisplacePush
// (host/pipeline/inverse_sampling_gpu_structs.h).
layout(local_size_x = 64) in;

layout(std430, binding = 0) writeonly buffer Out { float displacement[]; };
layout(binding = 1) uniform usamplerBuffer locations;     // RGBA32UI: triangle, b0, b1, b2 (float bits)
layout(binding = 2) uniform samplerBuffer inverse_signal;  // R32F, planar 3 side^2
layout(binding = 3) uniform samplerBuffer patch_signal;    // R32F, planar 3 N^2 (read when flags & 2)
layout(binding = 4) uniform samplerBuffer offset_signal;   // R32F, planar 3 N^2 (read when flags & 1)

layout(push_constant) uniform Push {
  uint count;
  uint resolution;
  uint flags;
  uint inverse_side;
} pc;

// Channel c of grid sample i (row-major N x N).
float sum_at(uint c, uint i) {
  const uint n = pc.resolution, side = pc.inverse_side, origin = (side - n) / 2u;
  const uint row = i / n, column = i % n;
  float value = texelFetch(inverse_signal, int(c * side * side + (row + origin) * side + column + origin)).x;
  const uint planar = c * n * n + i;
  if ((pc.flags & 2u) != 0u) value += texelFetch(patch_signal, int(planar)).x;
  if ((pc.flags & 1u) != 0u) value += texelFetch(offset_signal, int(planar)).x;
  return value;
}

void main() {
  const uint v = gl_GlobalInvocationID.x;
  if (v >= pc.count) return;
  const uvec4 l = texelFetch(locations, int(v));
  vec3 d = vec3(0.0);
  if (l.x != 0xffffffffu) {
    const uint n = pc.resolution;
    const uint quad = l.x >> 1u;
    const uint a = (quad / (n - 1u)) * n + quad % (n - 1u);
    const bool second = (l.x & 1u) != 0u;
    const uint s1 = second ? a + n + 1u : a + 1u;
    const uint s2 = second ? a + n : a + n + 1u;
    const vec3 weights = uintBitsToFloat(l.yzw);
    const vec3 b = weights / (weights.x + weights.y + weights.z);
    for (uint c = 0u; c < 3u; ++c) d[c] = dot(b, vec3(sum_at(c, a), sum_at(c, s1), sum_at(c, s2)));
  }
  displacement[3u * v] = d.x;
  displacement[3u * v + 1u] = d.y;
  displacement[3u * v + 2u] = d.z;
}
