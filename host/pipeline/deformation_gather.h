// The proxy deformation at the samples (paper §3: "v_i = S(u_i)", locate u_i
// in P_i's triangulation and interpolate barycentrically; applied to the
// per-vertex difference D = M'_i - M_i, which the edit pipeline's linear form
// transforms: host/pipeline/session.h). The samples' locations in the proxy
// never change, so a session turns them once into a table of three proxy
// vertices and three renormalized weights per sample; per edit the kernel
// only reads that table and D.
//
// CPU reference and GPU kernel (shaders/pipeline_gather.comp) with the same
// arguments; tests/pipeline_inverse_sampling_test.cpp holds them together.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/sampling/locate.h"

namespace meshwave::pipeline {

// Per sample: the three vertices of its triangle and their weights (summing
// to 1; all 0 for a sample with no triangle, which then gathers 0).
struct GatherTable {
  std::vector<glm::uvec4> vertices;  // v0, v1, v2, 0
  std::vector<glm::vec4> weights;    // w0, w1, w2, 0
  std::size_t vertex_count = 0;      // values the table indexes
  std::size_t size() const { return vertices.size(); }
};

// Builds the table. Throws InputError naming the sample or triangle on a
// triangle or vertex index out of range.
GatherTable gather_table(std::span<const sampling::Location> locations, std::span<const glm::uvec3> triangles,
                         std::size_t vertex_count);

// out[c * table.size() + i] = sum_k w_k values[v_k][c], c = x, y, z (planar).
// Throws InputError when out does not hold 3 values per sample or `values`
// does not match the table's vertex count.
void gather_planar_cpu(std::span<float> out, const GatherTable& table, std::span<const glm::vec4> values);
// GPU version (uploads, one submission, downloads).
void gather_planar_gpu(gpu::Context& context, std::span<float> out, const GatherTable& table,
                       std::span<const glm::vec4> values);
// Records the kernel into a caller's command buffer: `vertices` and `weights`
// hold the table (16 bytes per sample each), `values` one vec4 per vertex,
// `out` 3 floats per sample. No barrier is added after it.
void record_gather_planar(gpu::CommandRecorder& recorder, const gpu::Buffer& out, const gpu::Buffer& vertices,
                          const gpu::Buffer& weights, std::size_t count, const gpu::Buffer& values,
                          std::size_t value_count);

}  // namespace meshwave::pipeline
