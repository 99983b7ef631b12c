#include "host/pipeline/inverse_sampling.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "host/common/errors.h"
#include "host/pipeline/inverse_sampling_gpu_structs.h"
#include "meshwave/spirv/pipeline_displace_comp.h"

namespace meshwave::pipeline {
namespace {

constexpr uint32_t kLocalSize = 64;  // local_size_x of shaders/pipeline_displace.comp

void check_arguments(std::size_t out, std::span<const sampling::Location> locations, std::size_t inverse,
                     std::size_t patch, std::size_t offset, const DisplaceOptions& options) {
  const std::size_t n = options.resolution, plane = n * n;
  if (n < 2 || n > 16384)
    throw InputError("displace: grid resolution " + std::to_string(n) + " (expected 2..16384)");
  if (out != 3 * locations.size())
    throw InputError("displace: " + std::to_string(out) + " outputs for " + std::to_string(locations.size()) +
                     " vertices (expected 3 per vertex)");
  const std::size_t side = options.inverse_side == 0 ? n : options.inverse_side;
  if (side < n || (side - n) % 2 != 0 || inverse != 3 * side * side || (patch != 0 && patch != 3 * plane) ||
      (offset != 0 && offset != 3 * plane))
    throw InputError("displace: signals of " + std::to_string(inverse) + ", " + std::to_string(patch) +
                     " and " + std::to_string(offset) + " values for a " + std::to_string(n) + "x" +
                     std::to_string(n) + " grid (expected 3 side^2 for the inverse of a " +
                     std::to_string(side) + "x" + std::to_string(side) +
                     " grid, 3 N^2 for patch and offset, which may be empty)");
  const std::size_t triangles = 2 * (n - 1) * (n - 1);
  for (std::size_t v = 0; v < locations.size(); ++v)
    if (locations[v].triangle != sampling::kNoTriangle && locations[v].triangle >= triangles)
      throw InputError("displace: vertex " + std::to_string(v) + " names grid triangle " +
                       std::to_string(locations[v].triangle) + " of " + std::to_string(triangles));
}

const gpu::ComputePipeline& displace_pipeline(gpu::Context& context) {
  using gpu::BindingKind;
  return gpu::cached_pipeline(
      context, pipeline_displace_comp,
      {BindingKind::storage_buffer, BindingKind::uniform_texel_buffer, BindingKind::uniform_texel_buffer,
       BindingKind::uniform_texel_buffer, BindingKind::uniform_texel_buffer},
      sizeof(PipelineDisplacePush));
}

}  // namespace

template <class T>
void displace_at_vertices_cpu(std::span<T> out, std::span<const sampling::Location> locations,
                              std::span<const T> inverse, std::span<const T> patch, std::span<const T> offset,
                              const DisplaceOptions& options) {
  check_arguments(out.size(), locations, inverse.size(), patch.size(), offset.size(), options);
  const std::size_t n = options.resolution, plane = n * n;
  const std::size_t side = options.inverse_side == 0 ? n : options.inverse_side, origin = (side - n) / 2;
  const bool has_offset = !offset.empty(), has_patch = !patch.empty();
  for (std::size_t v = 0; v < locations.size(); ++v) {
    const sampling::Location& l = locations[v];
    T* d = out.data() + 3 * v;
    if (l.triangle == sampling::kNoTriangle) {
      d[0] = d[1] = d[2] = T(0);
      continue;
    }
    const std::size_t quad = l.triangle >> 1;
    const std::size_t a = (quad / (n - 1)) * n + quad % (n - 1);
    const bool second = (l.triangle & 1u) != 0;
    const std::size_t corner[3] = {a, second ? a + n + 1 : a + 1, second ? a + n : a + n + 1};
    const T sum = T(l.b0) + T(l.b1) + T(l.b2);
    const T b[3] = {T(l.b0) / sum, T(l.b1) / sum, T(l.b2) / sum};
    for (std::size_t c = 0; c < 3; ++c) {
      T value = 0;
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = c * plane + corner[k];
        const std::size_t row = corner[k] / n, column = corner[k] % n;
        T at = inverse[c * side * side + (row + origin) * side + column + origin];
        if (has_patch) at += patch[i];
        if (has_offset) at += offset[i];
        value += b[k] * at;
      }
      d[c] = value;
    }
  }
}

template void displace_at_vertices_cpu<float>(std::span<float>, std::span<const sampling::Location>,
                                              std::span<const float>, std::span<const float>,
                                              std::span<const float>, const DisplaceOptions&);
template void displace_at_vertices_cpu<double>(std::span<double>, std::span<const sampling::Location>,
                                               std::span<const double>, std::span<const double>,
                                               std::span<const double>, const DisplaceOptions&);

void record_displace_at_vertices(gpu::CommandRecorder& recorder, const gpu::Buffer& out,
                                 const gpu::Buffer& locations, std::size_t count, const gpu::Buffer& inverse,
                                 const gpu::Buffer* patch, const gpu::Buffer* offset,
                                 const DisplaceOptions& options) {
  const uint32_t side = options.inverse_side == 0 ? options.resolution : options.inverse_side;
  const PipelineDisplacePush push{static_cast<uint32_t>(count), options.resolution,
                                  (offset ? 1u : 0u) | (patch ? 2u : 0u), side};
  const std::size_t signal_bytes = 3 * std::size_t(options.resolution) * options.resolution * sizeof(float);
  auto signal = [&](const gpu::Buffer& b, std::size_t bytes) {
    return gpu::Binding::texels(b, VK_FORMAT_R32_SFLOAT, 0, bytes);
  };
  // A missing patch or offset is bound to the inverse's first 3 N^2 floats (never read).
  const std::size_t inverse_bytes = 3 * std::size_t(side) * side * sizeof(float);
  recorder.dispatch(displace_pipeline(recorder.context()),
                    {out, gpu::Binding::texels(locations, VK_FORMAT_R32G32B32A32_UINT, 0, count * 16),
                     signal(inverse, inverse_bytes), signal(patch ? *patch : inverse, signal_bytes),
                     signal(offset ? *offset : inverse, signal_bytes)},
                    push, gpu::group_count(count, kLocalSize));
}

void displace_at_vertices_gpu(gpu::Context& context, std::span<float> out,
                              std::span<const sampling::Location> locations, std::span<const float> inverse,
                              std::span<const float> patch, std::span<const float> offset,
                              const DisplaceOptions& options) {
  check_arguments(out.size(), locations, inverse.size(), patch.size(), offset.size(), options);
  if (locations.empty()) return;
  gpu::Buffer out_buffer(context, out.size_bytes()), location_buffer(context, locations.size_bytes()),
      inverse_buffer(context, inverse.size_bytes());
  location_buffer.upload(locations);
  inverse_buffer.upload(inverse);
  gpu::Buffer patch_buffer;
  if (!patch.empty()) {
    patch_buffer = gpu::Buffer(context, patch.size_bytes());
    patch_buffer.upload(patch);
  }
  gpu::Buffer offset_buffer;
  if (!offset.empty()) {
    offset_buffer = gpu::Buffer(context, offset.size_bytes());
    offset_buffer.upload(offset);
  }
  gpu::CommandRecorder recorder(context, 0);
  record_displace_at_vertices(recorder, out_buffer, location_buffer, locations.size(), inverse_buffer,
                              patch.empty() ? nullptr : &patch_buffer,
                              offset.empty() ? nullptr : &offset_buffer, options);
  recorder.submit();
  out_buffer.download(out);
}

}  // namespace meshwave::pipeline
