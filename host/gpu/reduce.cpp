#include "host/gpu/reduce.h"

#include <map>
#include <memory>

#include "host/gpu/reduce_gpu_structs.h"
#include "meshwave/spirv/gpu_reduce_sum_comp.h"

namespace meshwave::gpu {

namespace {

constexpr uint32_t kLocalSize = 256;
constexpr uint32_t kPerThread = 16;
constexpr std::size_t kPerGroup = std::size_t(kLocalSize) * kPerThread;

const ComputePipeline& reduce_pipeline(Context& context) {
  return cached_pipeline(context, gpu_reduce_sum_comp, {BindingKind::storage_buffer, BindingKind::storage_buffer},
                         sizeof(ReduceSumPush));
}

}  // namespace

void reduce_sum_cpu(double& sum, std::span<const float> values) {
  double total = 0.0;
  for (float v : values) total += v;
  sum = total;
}

std::size_t reduce_scratch_floats(std::size_t count) {
  const std::size_t first = ((count + kPerGroup - 1) / kPerGroup + 63) / 64 * 64;
  return first + (first + kPerGroup - 1) / kPerGroup + 64;
}

void record_reduce_sum(CommandRecorder& recorder, const Buffer& sum, const Buffer& values,
                       std::size_t count, const Buffer& scratch) {
  if (count == 0) {
    recorder.fill(sum, 0u, 4);
    recorder.barrier();
    return;
  }
  const ComputePipeline& pipeline = reduce_pipeline(recorder.context());
  // Ping-pong the partials between two regions of `scratch` until one is left.
  const std::size_t ping = 0;
  // Offsets stay multiples of 256 bytes (the largest minStorageBufferOffsetAlignment).
  const std::size_t pong = ((count + kPerGroup - 1) / kPerGroup + 63) / 64 * 64;
  Binding input(values);
  std::size_t remaining = count;
  std::size_t out_offset = ping;
  while (true) {
    const std::size_t groups = (remaining + kPerGroup - 1) / kPerGroup;
    const ReduceSumPush push{static_cast<uint32_t>(remaining), kPerThread};
    if (groups == 1) {
      recorder.dispatch(pipeline, {Binding(sum, 0, 16), input}, push, 1);
      recorder.barrier();
      return;
    }
    const Binding output(scratch, out_offset * 4, groups * 4);
    recorder.dispatch(pipeline, {output, input}, push, static_cast<uint32_t>(groups));
    recorder.barrier();
    input = output;
    remaining = groups;
    out_offset = out_offset == ping ? pong : ping;
  }
}

void reduce_sum_gpu(Context& context, double& sum, std::span<const float> values) {
  Buffer input(context, values.size_bytes());
  input.upload(values);
  Buffer scratch(context, reduce_scratch_floats(values.size()) * 4);
  Buffer result(context, 16);
  CommandRecorder recorder(context, 0);
  record_reduce_sum(recorder, result, input, values.size(), scratch);
  recorder.submit();
  float value = 0.0f;
  result.download(&value, 4);
  sum = value;
}

}  // namespace meshwave::gpu
