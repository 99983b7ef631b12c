// Sum of a float array: the first kernel, which proves the whole GPU path
// (GLSL compiled at build time, embedded SPIR-V, dispatch, barrier, read back)
// against its CPU reference. Later stages use it for their means and stop
// criteria.
#pragma once

#include <span>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"

namespace meshwave::gpu {

// CPU reference: the sum in double precision.
void reduce_sum_cpu(double& sum, std::span<const float> values);

// GPU: uploads `values`, reduces in float (a tree per workgroup, then over the
// partials), reads the sum back. Relative error vs the CPU reference is
// O(log n) float epsilons.
void reduce_sum_gpu(Context& context, double& sum, std::span<const float> values);

// Records the reduction of `count` floats in `values` into `sum[0]`, using
// `scratch` (at least partial_count(count) floats) for the partials. `values`
// is not changed.
void record_reduce_sum(CommandRecorder& recorder, const Buffer& sum, const Buffer& values,
                       std::size_t count, const Buffer& scratch);
std::size_t reduce_scratch_floats(std::size_t count);

}  // namespace meshwave::gpu
