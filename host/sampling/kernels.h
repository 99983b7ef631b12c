// Internal: the sampling module's compute pipelines, built once per context.
#pragma once

#include <cstddef>
#include <cstdint>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"

namespace meshwave::sampling {
struct GpuLocateIndex;
}

namespace meshwave::sampling::detail {

enum class Kernel { locate, gather, cell_area, density, weights, finish, relax };

// Specialization of a kernel (its constant_id 0, 1, ... values): llvmpipe runs
// both sides of a branch under a lane mask, so mode switches are compiled out.
//   cell_area: 0 chord quads, 1 patch density;
//   density: bit 0 literal, bit 1 fused finish, bit 2 cell areas inline, bit 3 (inline) patch density;
//   weights: bit 0 literal, bit 1 zhou's target, bit 2 fused finish;  relax: 1 literal;
//   locate: 1 also gathers a vec4 attribute at the located points.
using Variant = uint32_t;

// The pipeline of `kernel` (and `variant`) on `context` (created on first use, thread-safe).
const gpu::ComputePipeline& pipeline(gpu::Context& context, Kernel kernel, Variant variant = 0);

// The relaxation's colour passes (shaders/sampling_common.glsl colour_sample): the samples of
// colour (x + y) mod 3 of an n x n grid packed into consecutive invocations, ceil(n / 3) per
// row. colour_sample_count is the invocations of one pass; colour_sample returns sample k's
// index, or kNoSample past a row's end.
inline constexpr uint32_t kNoSample = 0xffffffffu;
inline constexpr std::size_t colour_sample_count(uint32_t n) {
  return std::size_t(n) * ((n + 2u) / 3u);
}
inline constexpr uint32_t colour_sample(uint32_t k, uint32_t n, uint32_t colour) {
  const uint32_t per_row = (n + 2u) / 3u;
  const uint32_t y = k / per_row;
  const uint32_t x = (colour + 3u - y % 3u) % 3u + 3u * (k % per_row);
  return y >= n || x >= n ? kNoSample : y * n + x;
}

// Local sizes the shaders declare.
inline constexpr uint32_t kLocateLocalSize = 64;
inline constexpr uint32_t kLocalSize = 256;

// The bindings of a locate dispatch (sampling_locate.comp). With `gathered`
// (variant 1): values[i] = the vec4 attribute `vertex_values` at location i.
// With `indirect`, the workgroup counts come from it at `indirect_offset`.
void dispatch_locate(gpu::CommandRecorder& recorder, const gpu::Buffer& locations, const gpu::Buffer& points,
                     std::size_t count, const GpuLocateIndex& index, bool use_hint, const gpu::Buffer* state,
                     const gpu::Buffer* values, const gpu::Buffer* vertex_values, const gpu::Buffer* indirect,
                     std::size_t indirect_offset);

}  // namespace meshwave::sampling::detail
