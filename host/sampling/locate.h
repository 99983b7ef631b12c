// Point location and gather (paper §3: "v_i = S(u_i)": locate u_i in the
// parameterization's triangulation, interpolate with its barycentric
// coordinates; DESIGN.md §4 and §7 inverse sampling).
//
// locate: many uv points in a planar triangulation (M's, the proxy's, or the
// sampling grid R's own) -> triangle + barycentric coordinates, with a uniform
// bucket grid over the triangles and a walk from the triangle a point was in
// before (relaxation iterations move points a little). gather: a per-vertex
// vec4 attribute interpolated at located points. Each has a CPU reference
// (same float arithmetic as the GLSL) and a GPU kernel
// (shaders/sampling_locate.comp, shaders/sampling_gather.comp). This is the
// pipeline's one point location: float, because the relaxation re-locates every
// sample it moves inside its GPU kernels and the CPU reference must match them.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/sampling/locate_gpu_structs.h"

namespace meshwave::sampling {

// Location (locate_gpu_structs.h): triangle index + barycentric coordinates (b0, b1, b2) of a
// point with respect to the triangle's vertices 0, 1, 2. triangle == kNoTriangle when the
// triangulation has no valid triangle at all.
inline constexpr uint32_t kNoTriangle = 0xffffffffu;

struct LocateOptions {
  // Walk steps from the previous triangle before falling back to the buckets.
  uint32_t max_walk = 64;
  // Average number of triangles per bucket cell the grid is sized for.
  double triangles_per_bucket = 2.0;
  // Largest bucket grid side (memory bound for very large triangulations).
  uint32_t max_grid_size = 2048;
};

// A planar triangulation prepared for point location. Triangles with
// non-positive uv area (ears mapped to a segment) are kept in the arrays but
// never contain a point: points in the sliver such a triangle leaves go to
// the nearest valid triangle.
struct LocateIndex {
  std::vector<glm::vec2> uv;           // float copy of the vertex uv
  std::vector<uint32_t> triangles;     // 3 vertex indices per triangle
  std::vector<int32_t> adjacency;      // per triangle corner k: triangle across the edge opposite k, -1 none
  uint32_t grid_size = 1;              // bucket grid is grid_size x grid_size
  glm::vec2 origin{0.0f};              // lower-left corner of the bucket grid
  glm::vec2 cell{1.0f};                // size of one bucket cell
  std::vector<uint32_t> bucket_start;  // grid_size^2 + 1 offsets into bucket_triangles
  std::vector<uint32_t> bucket_triangles;
  uint32_t max_walk = 64;
  std::size_t triangle_count() const { return triangles.size() / 3; }
  std::size_t vertex_count() const { return uv.size(); }
};

// Builds the index. Throws InputError on an index out of range, a non-finite
// uv, or an empty triangulation.
LocateIndex build_locate_index(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles,
                               const LocateOptions& options = {});

// CPU reference. `locations` is in/out: with use_hint, each entry's triangle
// is where the walk starts (kNoTriangle or out of range: bucket search).
void locate_cpu(std::span<Location> locations, std::span<const glm::vec2> points, const LocateIndex& index,
                bool use_hint);
// locate_cpu for one point: `hint` is where the walk starts (with use_hint).
Location locate_one(const LocateIndex& index, glm::vec2 p, uint32_t hint, bool use_hint);
// CPU reference of gather: values[i] = sum_k b_k * vertex_values[triangle vertex k].
void gather_cpu(std::span<glm::vec4> values, std::span<const Location> locations, const LocateIndex& index,
                std::span<const glm::vec4> vertex_values);

// The index resident on the GPU (uploaded once, used by many dispatches).
struct GpuLocateIndex {
  GpuLocateIndex(gpu::Context& context, const LocateIndex& index);
  gpu::Buffer uv, triangles, adjacency, bucket_start, bucket_triangles;
  gpu::Buffer idle_state;  // a zeroed relaxation state for dispatches outside a relaxation
  SamplingLocatePush push{};
  std::size_t triangle_count = 0;
};

// Records a locate of `count` points (buffers of vec2 points and Location).
// With `state`, the dispatch does nothing once the relaxation state says stopped.
void record_locate(gpu::CommandRecorder& recorder, const gpu::Buffer& locations, const gpu::Buffer& points,
                   std::size_t count, const GpuLocateIndex& index, bool use_hint,
                   const gpu::Buffer* state = nullptr);
// Records a gather of `count` located points of a vec4-per-vertex buffer.
void record_gather(gpu::CommandRecorder& recorder, const gpu::Buffer& values, const gpu::Buffer& locations,
                   std::size_t count, const GpuLocateIndex& index, const gpu::Buffer& vertex_values,
                   const gpu::Buffer* state = nullptr);

// GPU versions with the CPU references' signatures (upload, one submission, download).
void locate_gpu(gpu::Context& context, std::span<Location> locations, std::span<const glm::vec2> points,
                const LocateIndex& index, bool use_hint);
void gather_gpu(gpu::Context& context, std::span<glm::vec4> values, std::span<const Location> locations,
                const LocateIndex& index, std::span<const glm::vec4> vertex_values);

}  // namespace meshwave::sampling
