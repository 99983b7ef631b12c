#include "host/sampling/locate.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "host/common/errors.h"
#include "host/sampling/kernels.h"
#include "host/sampling/relax_gpu_structs.h"

namespace meshwave::sampling {
namespace {

constexpr float kInsideTolerance = 1e-6f;

inline float cross2(glm::vec2 a, glm::vec2 b) {
  return a.x * b.y - a.y * b.x;
}

// Mirrors barycentric() in shaders/sampling_locate.comp.
inline bool barycentric(const LocateIndex& index, uint32_t t, glm::vec2 p, glm::vec3& b) {
  const glm::vec2 p0 = index.uv[index.triangles[3 * t]];
  const glm::vec2 p1 = index.uv[index.triangles[3 * t + 1]];
  const glm::vec2 p2 = index.uv[index.triangles[3 * t + 2]];
  const float area = cross2(p1 - p0, p2 - p0);
  b = glm::vec3(0.0f);
  if (!(area > 0.0f)) return false;
  b.x = cross2(p1 - p, p2 - p) / area;
  b.y = cross2(p2 - p, p0 - p) / area;
  b.z = cross2(p0 - p, p1 - p) / area;
  return true;
}

// Mirrors closest_point() in shaders/sampling_locate.comp.
inline float closest_point(const LocateIndex& index, uint32_t t, glm::vec2 p, glm::vec3& b) {
  const glm::vec2 q[3] = {index.uv[index.triangles[3 * t]], index.uv[index.triangles[3 * t + 1]],
                          index.uv[index.triangles[3 * t + 2]]};
  float best = 3.0e38f;
  b = glm::vec3(1.0f, 0.0f, 0.0f);
  for (uint32_t k = 0; k < 3; ++k) {
    const glm::vec2 a = q[(k + 1) % 3], c = q[(k + 2) % 3];
    const glm::vec2 d = c - a;
    const float len2 = glm::dot(d, d);
    const float s = len2 > 0.0f ? std::clamp(glm::dot(p - a, d) / len2, 0.0f, 1.0f) : 0.0f;
    const glm::vec2 e = p - (a + s * d);
    const float dist = glm::dot(e, e);
    if (dist < best) {
      best = dist;
      glm::vec3 w(0.0f);
      w[(k + 1) % 3] = 1.0f - s;
      w[(k + 2) % 3] = s;
      b = w;
    }
  }
  return best;
}

}  // namespace

// Mirrors main() in shaders/sampling_locate.comp for one point.
Location locate_one(const LocateIndex& index, glm::vec2 p, uint32_t hint, bool use_hint) {
  const uint32_t triangle_count = static_cast<uint32_t>(index.triangle_count());
  uint32_t t = hint;
  glm::vec3 b(0.0f);
  bool found = false;
  if (use_hint && t < triangle_count) {
    for (uint32_t step = 0; step < index.max_walk; ++step) {
      if (!barycentric(index, t, p, b)) break;
      const float m = std::min(b.x, std::min(b.y, b.z));
      if (m >= -kInsideTolerance) {
        found = true;
        break;
      }
      const uint32_t k = (b.x == m) ? 0u : ((b.y == m) ? 1u : 2u);
      const int32_t next = index.adjacency[3 * t + k];
      if (next < 0) break;
      t = static_cast<uint32_t>(next);
    }
  }
  if (!found) {
    const int g = static_cast<int>(index.grid_size);
    const int cx = std::clamp(static_cast<int>(std::floor((p.x - index.origin.x) / index.cell.x)), 0, g - 1);
    const int cy = std::clamp(static_cast<int>(std::floor((p.y - index.origin.y) / index.cell.y)), 0, g - 1);
    uint32_t best = kNoTriangle;
    float best_distance = 3.0e38f;
    glm::vec3 best_b(0.0f);
    int last_ring = g - 1;
    for (int r = 0; r <= last_ring && !found; ++r) {
      for (int dy = -r; dy <= r && !found; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= g) continue;
        for (int dx = -r; dx <= r && !found; ++dx) {
          if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
          const int x = cx + dx;
          if (x < 0 || x >= g) continue;
          const uint32_t cell = static_cast<uint32_t>(y * g + x);
          for (uint32_t k = index.bucket_start[cell]; k < index.bucket_start[cell + 1]; ++k) {
            const uint32_t candidate = index.bucket_triangles[k];
            glm::vec3 cb;
            if (!barycentric(index, candidate, p, cb)) continue;
            if (std::min(cb.x, std::min(cb.y, cb.z)) >= -kInsideTolerance) {
              found = true;
              best = candidate;
              best_b = cb;
              break;
            }
            glm::vec3 nb;
            const float d = closest_point(index, candidate, p, nb);
            if (d < best_distance) {
              best_distance = d;
              best = candidate;
              best_b = nb;
            }
          }
        }
      }
      if (best != kNoTriangle && last_ring == g - 1) last_ring = std::min(g - 1, r + 1);
    }
    t = best;
    b = best_b;
  }
  return Location{t, b.x, b.y, b.z};
}

namespace {

gpu::Buffer make_buffer(gpu::Context& context, const void* data, std::size_t bytes) {
  gpu::Buffer buffer(context, std::max<std::size_t>(bytes, 16));
  if (bytes) buffer.upload(data, bytes);
  return buffer;
}

}  // namespace

LocateIndex build_locate_index(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles,
                               const LocateOptions& options) {
  if (triangles.empty()) throw InputError("locate: the triangulation has no triangles");
  if (uv.empty()) throw InputError("locate: the triangulation has no vertices");
  LocateIndex index;
  index.max_walk = options.max_walk;
  index.uv.resize(uv.size());
  glm::dvec2 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (std::size_t i = 0; i < uv.size(); ++i) {
    if (!std::isfinite(uv[i].x) || !std::isfinite(uv[i].y))
      throw InputError("locate: uv of vertex " + std::to_string(i) + " is not finite");
    index.uv[i] = glm::vec2(uv[i]);
  }
  index.triangles.resize(triangles.size() * 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = triangles[t][k];
      if (v >= uv.size())
        throw InputError("locate: triangle " + std::to_string(t) + " names vertex " + std::to_string(v) +
                         " of " + std::to_string(uv.size()));
      index.triangles[3 * t + k] = v;
      lo = glm::min(lo, uv[v]);
      hi = glm::max(hi, uv[v]);
    }
  // Adjacency across the edge opposite each corner: the corners' edges bucketed by their lower
  // vertex (a counting sort, in triangle order), then paired within each bucket by the higher
  // one. The first two triangles on an edge are linked; a third stays unlinked.
  index.adjacency.assign(triangles.size() * 3, -1);
  {
    std::vector<uint32_t> start(uv.size() + 1, 0);
    for (const glm::uvec3& t : triangles)
      for (uint32_t k = 0; k < 3; ++k) ++start[std::min(t[(k + 1) % 3], t[(k + 2) % 3]) + 1];
    for (std::size_t v = 0; v < uv.size(); ++v) start[v + 1] += start[v];
    struct Edge {
      uint32_t high;    // the edge's higher vertex
      uint32_t corner;  // 3 t + k: triangle t's corner k, opposite the edge
    };
    std::vector<Edge> edges(triangles.size() * 3);
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (uint32_t k = 0; k < 3; ++k) {
        const uint32_t a = triangles[t][(k + 1) % 3], c = triangles[t][(k + 2) % 3];
        edges[next[std::min(a, c)]++] = Edge{std::max(a, c), uint32_t(3 * t + k)};
      }
    // Per higher vertex, within the current lower vertex's edges (stamped with it): how many
    // corners so far, and the first. Linear however many edges a vertex has (a fan's centre).
    std::vector<uint32_t> stamp(uv.size(), std::numeric_limits<uint32_t>::max()), seen(uv.size(), 0),
        first(uv.size(), 0);
    for (std::size_t v = 0; v < uv.size(); ++v)
      for (uint32_t e = start[v]; e < start[v + 1]; ++e) {
        const uint32_t high = edges[e].high, corner = edges[e].corner;
        if (stamp[high] != v) {
          stamp[high] = uint32_t(v);
          seen[high] = 1;
          first[high] = corner;
        } else if (++seen[high] == 2) {
          index.adjacency[first[high]] = static_cast<int32_t>(corner / 3);
          index.adjacency[corner] = static_cast<int32_t>(first[high] / 3);
        }
      }
  }
  // Bucket grid over the uv bounding box.
  const double wanted =
      std::ceil(std::sqrt(double(triangles.size()) / std::max(0.1, options.triangles_per_bucket)));
  const uint32_t g =
      static_cast<uint32_t>(std::clamp(wanted, 1.0, double(std::max(1u, options.max_grid_size))));
  index.grid_size = g;
  glm::dvec2 extent = hi - lo;
  extent = glm::max(extent, glm::dvec2(1e-12));
  const glm::dvec2 pad = extent * 1e-6;
  const glm::dvec2 origin = lo - pad;
  const glm::dvec2 cell = (extent + 2.0 * pad) / double(g);
  index.origin = glm::vec2(origin);
  index.cell = glm::vec2(cell);
  auto cell_range = [&](std::size_t t, int& x0, int& x1, int& y0, int& y1) {
    glm::dvec2 a = uv[triangles[t][0]], b = a;
    for (int k = 1; k < 3; ++k) {
      a = glm::min(a, uv[triangles[t][k]]);
      b = glm::max(b, uv[triangles[t][k]]);
    }
    // A little slack so float lookups on a cell boundary still find the triangle.
    const glm::dvec2 slack = cell * 1e-4;
    x0 = std::clamp(int(std::floor((a.x - slack.x - origin.x) / cell.x)), 0, int(g) - 1);
    x1 = std::clamp(int(std::floor((b.x + slack.x - origin.x) / cell.x)), 0, int(g) - 1);
    y0 = std::clamp(int(std::floor((a.y - slack.y - origin.y) / cell.y)), 0, int(g) - 1);
    y1 = std::clamp(int(std::floor((b.y + slack.y - origin.y) / cell.y)), 0, int(g) - 1);
  };
  std::vector<uint32_t> counts(std::size_t(g) * g + 1, 0);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    int x0, x1, y0, y1;
    cell_range(t, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++counts[std::size_t(y) * g + x];
  }
  index.bucket_start.assign(std::size_t(g) * g + 1, 0);
  for (std::size_t c = 0; c < std::size_t(g) * g; ++c)
    index.bucket_start[c + 1] = index.bucket_start[c] + counts[c];
  index.bucket_triangles.resize(index.bucket_start.back());
  std::vector<uint32_t> fill(index.bucket_start.begin(), index.bucket_start.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    int x0, x1, y0, y1;
    cell_range(t, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) index.bucket_triangles[fill[std::size_t(y) * g + x]++] = uint32_t(t);
  }
  return index;
}

void locate_cpu(std::span<Location> locations, std::span<const glm::vec2> points, const LocateIndex& index,
                bool use_hint) {
  if (locations.size() != points.size())
    throw InputError("locate: " + std::to_string(points.size()) + " points but " +
                     std::to_string(locations.size()) + " locations");
  for (std::size_t i = 0; i < points.size(); ++i)
    locations[i] = locate_one(index, points[i], locations[i].triangle, use_hint);
}

// The argument checks gather_cpu and gather_gpu share.
static void check_gather_arguments(std::size_t value_count, std::size_t location_count,
                                   const LocateIndex& index, std::size_t vertex_value_count) {
  if (value_count != location_count)
    throw InputError("gather: " + std::to_string(location_count) + " locations but " +
                     std::to_string(value_count) + " outputs");
  if (vertex_value_count != index.vertex_count())
    throw InputError("gather: " + std::to_string(vertex_value_count) +
                     " vertex values for a triangulation of " + std::to_string(index.vertex_count()) +
                     " vertices");
}

void gather_cpu(std::span<glm::vec4> values, std::span<const Location> locations, const LocateIndex& index,
                std::span<const glm::vec4> vertex_values) {
  check_gather_arguments(values.size(), locations.size(), index, vertex_values.size());
  for (std::size_t i = 0; i < locations.size(); ++i) {
    const Location& l = locations[i];
    if (l.triangle == kNoTriangle) {
      values[i] = glm::vec4(0.0f);
      continue;
    }
    const std::size_t t = 3 * std::size_t(l.triangle);
    values[i] = l.b0 * vertex_values[index.triangles[t]] + l.b1 * vertex_values[index.triangles[t + 1]] +
                l.b2 * vertex_values[index.triangles[t + 2]];
  }
}

GpuLocateIndex::GpuLocateIndex(gpu::Context& context, const LocateIndex& index)
    : uv(make_buffer(context, index.uv.data(), index.uv.size() * sizeof(glm::vec2))),
      triangles(make_buffer(context, index.triangles.data(), index.triangles.size() * 4)),
      adjacency(make_buffer(context, index.adjacency.data(), index.adjacency.size() * 4)),
      bucket_start(make_buffer(context, index.bucket_start.data(), index.bucket_start.size() * 4)),
      bucket_triangles(
          make_buffer(context, index.bucket_triangles.data(), index.bucket_triangles.size() * 4)),
      idle_state(context, sizeof(SamplingRelaxState)),
      triangle_count(index.triangle_count()) {
  const SamplingRelaxState zero{};
  idle_state.upload(&zero, sizeof(zero));
  push.grid_size = index.grid_size;
  push.origin_x = index.origin.x;
  push.origin_y = index.origin.y;
  push.cell_w = index.cell.x;
  push.cell_h = index.cell.y;
  push.max_walk = index.max_walk;
}

void detail::dispatch_locate(gpu::CommandRecorder& recorder, const gpu::Buffer& locations,
                             const gpu::Buffer& points, std::size_t count, const GpuLocateIndex& index,
                             bool use_hint, const gpu::Buffer* state, const gpu::Buffer* values,
                             const gpu::Buffer* vertex_values, const gpu::Buffer* indirect,
                             std::size_t indirect_offset) {
  SamplingLocatePush push = index.push;
  push.count = static_cast<uint32_t>(count);
  push.use_hint = use_hint ? 1u : 0u;
  push.check_state = state ? 1u : 0u;
  const bool gathered = values && vertex_values;
  const gpu::ComputePipeline& kernel = pipeline(recorder.context(), Kernel::locate, gathered ? 1u : 0u);
  using gpu::Binding;
  const std::initializer_list<Binding> bindings = {
      locations, Binding::texels(points, VK_FORMAT_R32G32_SFLOAT),
      Binding::texels(index.uv, VK_FORMAT_R32G32_SFLOAT),
      // Exactly the triangle array (buffers are padded to 16 bytes).
      Binding::texels(index.triangles, VK_FORMAT_R32_UINT, 0, index.triangle_count * 12),
      Binding::texels(index.adjacency, VK_FORMAT_R32_SINT),
      Binding::texels(index.bucket_start, VK_FORMAT_R32_UINT),
      Binding::texels(index.bucket_triangles, VK_FORMAT_R32_UINT), state ? *state : index.idle_state,
      gathered ? *values : index.idle_state,  // unused without the gather
      Binding::texels(gathered ? *vertex_values : index.idle_state, VK_FORMAT_R32G32B32A32_SFLOAT)};
  if (indirect)
    recorder.dispatch_indirect(kernel, bindings, push, *indirect, indirect_offset);
  else
    recorder.dispatch(kernel, bindings, push, gpu::group_count(count, kLocateLocalSize));
}

void record_locate(gpu::CommandRecorder& recorder, const gpu::Buffer& locations, const gpu::Buffer& points,
                   std::size_t count, const GpuLocateIndex& index, bool use_hint, const gpu::Buffer* state) {
  detail::dispatch_locate(recorder, locations, points, count, index, use_hint, state, nullptr, nullptr,
                          nullptr, 0);
}

void record_gather(gpu::CommandRecorder& recorder, const gpu::Buffer& values, const gpu::Buffer& locations,
                   std::size_t count, const GpuLocateIndex& index, const gpu::Buffer& vertex_values,
                   const gpu::Buffer* state) {
  const SamplingGatherPush push{static_cast<uint32_t>(count), state ? 1u : 0u};
  recorder.dispatch(detail::pipeline(recorder.context(), detail::Kernel::gather),
                    {values, locations, index.triangles, vertex_values, state ? *state : index.idle_state},
                    push, gpu::group_count(count, detail::kLocalSize));
}

void locate_gpu(gpu::Context& context, std::span<Location> locations, std::span<const glm::vec2> points,
                const LocateIndex& index, bool use_hint) {
  if (locations.size() != points.size())
    throw InputError("locate: " + std::to_string(points.size()) + " points but " +
                     std::to_string(locations.size()) + " locations");
  if (points.empty()) return;
  GpuLocateIndex resident(context, index);
  gpu::Buffer point_buffer = make_buffer(context, points.data(), points.size_bytes());
  gpu::Buffer location_buffer = make_buffer(context, locations.data(), locations.size_bytes());
  gpu::CommandRecorder recorder(context, 0);
  record_locate(recorder, location_buffer, point_buffer, points.size(), resident, use_hint);
  recorder.submit();
  location_buffer.download(locations.data(), locations.size_bytes());
}

void gather_gpu(gpu::Context& context, std::span<glm::vec4> values, std::span<const Location> locations,
                const LocateIndex& index, std::span<const glm::vec4> vertex_values) {
  check_gather_arguments(values.size(), locations.size(), index, vertex_values.size());
  if (values.empty()) return;
  GpuLocateIndex resident(context, index);
  gpu::Buffer vertex_buffer = make_buffer(context, vertex_values.data(), vertex_values.size_bytes());
  gpu::Buffer location_buffer = make_buffer(context, locations.data(), locations.size_bytes());
  gpu::Buffer value_buffer(context, values.size_bytes());
  gpu::CommandRecorder recorder(context, 0);
  record_gather(recorder, value_buffer, location_buffer, values.size(), resident, vertex_buffer);
  recorder.submit();
  value_buffer.download(values.data(), values.size_bytes());
}

}  // namespace meshwave::sampling
