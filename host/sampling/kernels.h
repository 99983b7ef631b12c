// Internal: the sampling module's compute pipelines, built once per context.
#pragma once

#include <cstdint>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"

namespace meshwave::sampling {
struct GpuLocateIndex;
}

namespace meshwave::sampling::detail {

enum class Kernel { locate, gather, cell_area, density, weights, finish, relax, colour };

// Specialization of a kernel (its constant_id 0, 1, ... values): llvmpipe runs
// both sides of a branch under a lane mask, so mode switches are compiled out.
//   cell_area: 0 chord quads, 1 patch density;
//   density: bit 0 literal, bit 1 fused finish, bit 2 cell areas inline, bit 3 (inline) patch density;
//   weights: bit 0 literal, bit 1 zhou's target, bit 2 fused finish;  relax: 1 literal;
//   locate: 1 also gathers a vec4 attribute at the located points.
using Variant = uint32_t;

// The pipeline of `kernel` (and `variant`) on `context` (created on first use, thread-safe).
const gpu::ComputePipeline& pipeline(gpu::Context& context, Kernel kernel, Variant variant = 0);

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
