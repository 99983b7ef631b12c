#include "host/gpu/texel_gather.h"

#include <string>

#include "host/common/errors.h"
#include "host/gpu/texel_gather_gpu_structs.h"
#include "meshwave/spirv/gpu_texel_gather_comp.h"

namespace meshwave::gpu {
namespace {

void check(std::span<float> out, std::span<const float> values, std::span<const uint32_t> indices) {
  if (values.size() % 4 != 0)
    throw InputError("texel gather: " + std::to_string(values.size()) + " floats are not whole vec4 values");
  if (out.size() != 4 * indices.size())
    throw InputError("texel gather: output of " + std::to_string(out.size()) + " floats for " +
                     std::to_string(indices.size()) + " indices");
  const std::size_t count = values.size() / 4;
  for (std::size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= count)
      throw InputError("texel gather: index " + std::to_string(i) + " is " + std::to_string(indices[i]) +
                       ", out of range for " + std::to_string(count) + " values");
}

const ComputePipeline& gather_pipeline(Context& context) {
  return cached_pipeline(context, gpu_texel_gather_comp,
                         {BindingKind::storage_buffer, BindingKind::uniform_texel_buffer, BindingKind::storage_buffer},
                         sizeof(TexelGatherPush));
}

}  // namespace

void texel_gather_cpu(std::span<float> out, std::span<const float> values, std::span<const uint32_t> indices) {
  check(out, values, indices);
  for (std::size_t i = 0; i < indices.size(); ++i)
    for (int c = 0; c < 4; ++c) out[4 * i + c] = values[4 * std::size_t(indices[i]) + c];
}

void texel_gather_gpu(Context& context, std::span<float> out, std::span<const float> values,
                      std::span<const uint32_t> indices, std::size_t value_offset_texels) {
  check(out, values, indices);
  if (indices.empty()) return;
  const std::size_t offset = value_offset_texels * 16;
  Buffer value_buffer(context, offset + values.size_bytes());
  value_buffer.upload(values.data(), values.size_bytes(), offset);
  Buffer index_buffer(context, indices.size_bytes());
  index_buffer.upload(indices);
  Buffer out_buffer(context, out.size_bytes());
  CommandRecorder recorder(context, 0);
  const TexelGatherPush push{static_cast<uint32_t>(indices.size())};
  recorder.dispatch(gather_pipeline(context),
                    {out_buffer,
                     Binding::texels(value_buffer, VK_FORMAT_R32G32B32A32_SFLOAT, offset, values.size_bytes()),
                     index_buffer},
                    push, group_count(indices.size(), 64));
  recorder.submit();
  out_buffer.download(out.data(), out.size_bytes());
}

}  // namespace meshwave::gpu
