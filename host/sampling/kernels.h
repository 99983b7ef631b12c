// Internal: the sampling module's compute pipelines, built once per context.
#pragma once

#include "host/gpu/context.h"
#include "host/gpu/resources.h"

namespace meshwave::sampling::detail {

enum class Kernel { locate, gather, density, weights, finish, relax, unfold };

// The pipeline of `kernel` on `context` (created on first use, thread-safe).
const gpu::ComputePipeline& pipeline(gpu::Context& context, Kernel kernel);

// Local sizes the shaders declare.
inline constexpr uint32_t kLocateLocalSize = 64;
inline constexpr uint32_t kLocalSize = 256;

}  // namespace meshwave::sampling::detail
