#include "host/pipeline/deformation_gather.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "host/common/errors.h"
#include "host/pipeline/deformation_gather_gpu_structs.h"
#include "meshwave/spirv/pipeline_gather_comp.h"

namespace meshwave::pipeline {
namespace {

constexpr uint32_t kLocalSize = 64;  // local_size_x of shaders/pipeline_gather.comp

void check_arguments(std::size_t out, const GatherTable& table, std::size_t values) {
  if (out != 3 * table.size())
    throw InputError("gather: " + std::to_string(out) + " outputs for " + std::to_string(table.size()) +
                     " samples (expected 3 per sample)");
  if (values != table.vertex_count || values == 0)
    throw InputError("gather: " + std::to_string(values) + " values for a table over " +
                     std::to_string(table.vertex_count) + " vertices");
  if (table.weights.size() != table.vertices.size())
    throw InputError("gather: the table has " + std::to_string(table.vertices.size()) + " vertex rows and " +
                     std::to_string(table.weights.size()) + " weight rows");
}

const gpu::ComputePipeline& gather_pipeline(gpu::Context& context) {
  using gpu::BindingKind;
  return gpu::cached_pipeline(context, pipeline_gather_comp,
                              {BindingKind::storage_buffer, BindingKind::uniform_texel_buffer,
                               BindingKind::uniform_texel_buffer, BindingKind::uniform_texel_buffer},
                              sizeof(PipelineGatherPush));
}

}  // namespace

GatherTable gather_table(std::span<const sampling::Location> locations, std::span<const glm::uvec3> triangles,
                         std::size_t vertex_count) {
  GatherTable table;
  table.vertex_count = vertex_count;
  table.vertices.resize(locations.size(), glm::uvec4(0));
  table.weights.resize(locations.size(), glm::vec4(0.0f));
  for (std::size_t i = 0; i < locations.size(); ++i) {
    const sampling::Location& l = locations[i];
    if (l.triangle == sampling::kNoTriangle) continue;
    if (l.triangle >= triangles.size())
      throw InputError("gather table: sample " + std::to_string(i) + " names triangle " +
                       std::to_string(l.triangle) + " of " + std::to_string(triangles.size()));
    const glm::uvec3 t = triangles[l.triangle];
    for (int k = 0; k < 3; ++k)
      if (t[k] >= vertex_count)
        throw InputError("gather table: triangle " + std::to_string(l.triangle) + " names vertex " +
                         std::to_string(t[k]) + " of " + std::to_string(vertex_count));
    // Renormalized: float barycentrics sum to 1 within a few ulps.
    const double sum = double(l.b0) + double(l.b1) + double(l.b2);
    table.vertices[i] = glm::uvec4(t, 0u);
    table.weights[i] = glm::vec4(float(l.b0 / sum), float(l.b1 / sum), float(l.b2 / sum), 0.0f);
  }
  return table;
}

void gather_planar_cpu(std::span<float> out, const GatherTable& table, std::span<const glm::vec4> values) {
  check_arguments(out.size(), table, values.size());
  const std::size_t count = table.size();
  for (std::size_t i = 0; i < count; ++i) {
    const glm::uvec4 v = table.vertices[i];
    const glm::vec4 w = table.weights[i];
    if (v[0] >= values.size() || v[1] >= values.size() || v[2] >= values.size())
      throw InputError("gather: sample " + std::to_string(i) + " names a vertex beyond " +
                       std::to_string(values.size()));
    for (int c = 0; c < 3; ++c) {
      out[c * count + i] = w.x * values[v.x][c] + w.y * values[v.y][c] + w.z * values[v.z][c];
    }
  }
}

void record_gather_planar(gpu::CommandRecorder& recorder, const gpu::Buffer& out, const gpu::Buffer& vertices,
                          const gpu::Buffer& weights, std::size_t count, const gpu::Buffer& values,
                          std::size_t value_count) {
  const PipelineGatherPush push{static_cast<uint32_t>(count)};
  recorder.dispatch(gather_pipeline(recorder.context()),
                    {out, gpu::Binding::texels(vertices, VK_FORMAT_R32G32B32A32_UINT, 0, count * 16),
                     gpu::Binding::texels(weights, VK_FORMAT_R32G32B32A32_SFLOAT, 0, count * 16),
                     gpu::Binding::texels(values, VK_FORMAT_R32G32B32A32_SFLOAT, 0, value_count * 16)},
                    push, gpu::group_count(count, kLocalSize));
}

void gather_planar_gpu(gpu::Context& context, std::span<float> out, const GatherTable& table,
                       std::span<const glm::vec4> values) {
  check_arguments(out.size(), table, values.size());
  if (table.size() == 0) return;
  for (std::size_t i = 0; i < table.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (table.vertices[i][k] >= values.size())
        throw InputError("gather: sample " + std::to_string(i) + " names a vertex beyond " +
                         std::to_string(values.size()));
  gpu::Buffer out_buffer(context, out.size_bytes()), vertex_buffer(context, table.size() * 16),
      weight_buffer(context, table.size() * 16), value_buffer(context, values.size_bytes());
  vertex_buffer.upload(std::span<const glm::uvec4>(table.vertices));
  weight_buffer.upload(std::span<const glm::vec4>(table.weights));
  value_buffer.upload(values);
  gpu::CommandRecorder recorder(context, 0);
  record_gather_planar(recorder, out_buffer, vertex_buffer, weight_buffer, table.size(), value_buffer,
                       values.size());
  recorder.submit();
  out_buffer.download(out);
}

}  // namespace meshwave::pipeline
