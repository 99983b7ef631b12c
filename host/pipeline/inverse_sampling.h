// Inverse sampling of the displacement (paper §2 step 7: "x'_k = x_k +
// d(u_k)"; DESIGN.md "Inverse sampling"): every original vertex, located at
// prepare time in a triangle of the sampling grid R's own triangulation,
// gets the displacement interpolated there with its (renormalized)
// barycentric coordinates. Interpolating the displacement, not positions, is
// what keeps every detail finer than the grid: an identity edit is exact.
//
// The displacement at a sample is the sum of up to three planar x 3 signals
// (the edit pipeline's linear form, host/pipeline/session.h): the inverse
// transform of the synthesized deformation spectrum (N x N, or the middle of
// its 2N x 2N odd extension), the deformation's boundary interpolant (its
// Coons patch; absent with the odd extension) and the filter's own change of
// the original (the offset; may be absent). Summing them here, per vertex, reads
// 3 samples per vertex instead of writing and re-reading a per-sample sum.
//
// R's triangles are the implicit ones of SamplingGrid::triangles(): triangle
// t is half t % 2 of quad t / 2 of the (N-1) x (N-1) quads, row-major.
// CPU reference and GPU kernel (shaders/pipeline_displace.comp) with the same
// arguments; tests/pipeline_inverse_sampling_test.cpp holds them together.
#pragma once

#include <cstdint>
#include <span>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/sampling/locate.h"

namespace meshwave::pipeline {

struct DisplaceOptions {
  uint32_t resolution = 0;  // N of the sampling grid (N >= 2); patch and offset hold 3 N^2 values
  // Side of the inverse signal's grid: 0 or N, or larger when the inverse is
  // the whole odd extension (host/wavelet/signal.h) and the N x N grid sits
  // in its middle, from row and column (side - N) / 2 on.
  uint32_t inverse_side = 0;
};

// out[3 v + c] = displacement of vertex v along axis c. `patch` and `offset`
// may be empty (not added). A location with triangle == sampling::kNoTriangle gives 0.
// Throws InputError on sizes that do not fit, or a triangle outside the grid.
template <class T>
void displace_at_vertices_cpu(std::span<T> out, std::span<const sampling::Location> locations,
                              std::span<const T> inverse, std::span<const T> patch, std::span<const T> offset,
                              const DisplaceOptions& options);
// GPU version (uploads, one submission, downloads).
void displace_at_vertices_gpu(gpu::Context& context, std::span<float> out,
                              std::span<const sampling::Location> locations, std::span<const float> inverse,
                              std::span<const float> patch, std::span<const float> offset,
                              const DisplaceOptions& options);
// Records the kernel for `count` vertices into a caller's command buffer
// (`patch` or `offset` null: none). The locations are trusted (checked when they were
// uploaded). No barrier is added after it.
void record_displace_at_vertices(gpu::CommandRecorder& recorder, const gpu::Buffer& out,
                                 const gpu::Buffer& locations, std::size_t count, const gpu::Buffer& inverse,
                                 const gpu::Buffer* patch, const gpu::Buffer* offset,
                                 const DisplaceOptions& options);

}  // namespace meshwave::pipeline
