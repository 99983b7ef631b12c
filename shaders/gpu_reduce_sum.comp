#version 450
// Partial sums of a float array: each workgroup of 256 invocations sums
// 256 * per_thread consecutive values (each invocation a strided run, then a
// shared-memory tree) and writes one partial. Run again on the partials until
// one value is left. Mirrors meshwave::gpu::ReduceSumPush
// (host/gpu/reduce_gpu_structs.h).
layout(local_size_x = 256) in;

layout(std430, binding = 0) writeonly buffer Partials { float partials[]; };
layout(std430, binding = 1) readonly buffer Values { float values[]; };

layout(push_constant) uniform Push {
  uint count;
  uint per_thread;
} pc;

shared float tile[256];

void main() {
  const uint local = gl_LocalInvocationID.x;
  const uint base = gl_WorkGroupID.x * 256u * pc.per_thread;
  float sum = 0.0;
  for (uint k = 0u; k < pc.per_thread; ++k) {
    const uint i = base + k * 256u + local;
    if (i < pc.count) sum += values[i];
  }
  tile[local] = sum;
  barrier();
  for (uint stride = 128u; stride > 0u; stride >>= 1u) {
    if (local < stride) tile[local] += tile[local + stride];
    barrier();
  }
  if (local == 0u) partials[gl_WorkGroupID.x] = tile[0];
}
