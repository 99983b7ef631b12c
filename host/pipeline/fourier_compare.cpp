#include "host/pipeline/fourier_compare.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <unordered_map>

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/fourier/fourier_edit.h"
#include "host/sampling/sample.h"

namespace meshwave::pipeline {
namespace {

// Per vertex: true when its uv is farther than `distance` from every uv in
// `support` (a bucket grid of cell size `distance`, 3 x 3 cells searched).
std::vector<bool> far_from(std::span<const glm::dvec2> uv, std::span<const glm::dvec2> support,
                           double distance) {
  const int cells = std::max(1, static_cast<int>(std::ceil(1.0 / distance)));
  auto cell_of = [&](const glm::dvec2& p) {
    return glm::ivec2(std::clamp(static_cast<int>(p.x / distance), 0, cells - 1),
                      std::clamp(static_cast<int>(p.y / distance), 0, cells - 1));
  };
  std::unordered_map<long long, std::vector<glm::dvec2>> buckets;
  for (const glm::dvec2& p : support) {
    const glm::ivec2 c = cell_of(p);
    buckets[static_cast<long long>(c.y) * cells + c.x].push_back(p);
  }
  std::vector<bool> far(uv.size(), true);
  const double distance2 = distance * distance;
  for (std::size_t v = 0; v < uv.size(); ++v) {
    const glm::ivec2 c = cell_of(uv[v]);
    for (int dy = -1; dy <= 1 && far[v]; ++dy)
      for (int dx = -1; dx <= 1 && far[v]; ++dx) {
        const auto it = buckets.find(static_cast<long long>(c.y + dy) * cells + (c.x + dx));
        if (c.x + dx < 0 || c.y + dy < 0 || c.x + dx >= cells || c.y + dy >= cells || it == buckets.end())
          continue;
        for (const glm::dvec2& p : it->second) {
          const glm::dvec2 d = p - uv[v];
          if (glm::dot(d, d) <= distance2) {
            far[v] = false;
            break;
          }
        }
      }
  }
  return far;
}

FourierComparison::Measures measure(std::span<const glm::dvec3> before, std::span<const glm::dvec3> after,
                                    const std::vector<bool>& far) {
  FourierComparison::Measures m;
  double sum2 = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < before.size(); ++v) {
    const double d = glm::length(after[v] - before[v]);
    m.max_displacement = std::max(m.max_displacement, d);
    if (!far[v]) continue;
    m.far_max = std::max(m.far_max, d);
    sum2 += d * d;
    ++count;
  }
  m.far_rms = count ? std::sqrt(sum2 / double(count)) : 0.0;
  return m;
}

}  // namespace

const char* to_string(FarDistances distances) {
  return distances == FarDistances::grid ? "grid" : "uv";
}

FarDistances parse_far_distances(const std::string& name) {
  if (name == "uv") return FarDistances::uv;
  if (name == "grid") return FarDistances::grid;
  throw UsageError("unknown distances \"" + name + "\" (choices: uv, grid)");
}

FourierComparison compare_with_fourier(EditSession& session, std::span<const glm::dvec3> proxy_positions,
                                       const synth::Filter& filter, const FourierCompareOptions& options,
                                       StageTimes* times) {
  if (!(options.far_distance > 0 && options.far_distance < 1))
    throw InputError("fourier comparison: far_distance must be in (0, 1)");
  FourierComparison result;
  const Mesh& mesh = session.mesh();
  Stopwatch watch;
  result.wavelet_positions = session.edit(proxy_positions, filter);
  add_time(times, "wavelet", watch.ms());

  // The raw deformation s_M'i - s_Mi on the grid and at the vertices.
  watch.reset();
  const Backend backend = session.edit_backend();
  const sampling::SamplingGrid& grid = session.grid();
  const proxy::Proxy& proxy = session.proxy();
  const auto samples_in_proxy = sampling::locate(grid.uv, proxy.uv, proxy.mesh.triangles, backend);
  const auto proxy_samples = sampling::gather(samples_in_proxy, proxy.mesh.triangles, proxy.mesh.positions);
  const auto edited_samples = sampling::gather(samples_in_proxy, proxy.mesh.triangles, proxy_positions);
  const std::vector<glm::uvec3> grid_triangles = grid.triangles();
  const std::vector<glm::dvec2>& uv = session.parameterization().uv;
  const auto vertices_in_grid = sampling::locate(uv, grid.uv, grid_triangles, backend);

  // Fourier: the plan's global gains (set by the wavelet edit above).
  const synth::BandGains& gains = session.plan().tables.at(0);
  fourier::FourierEditOptions fourier_options;
  fourier_options.backend = backend;
  fourier_options.boundary = session.options().boundary;  // the wavelet path's boundary handling
  const std::vector<glm::dvec3> grid_displacement =
      fourier::fourier_displacement(grid.positions, proxy_samples, edited_samples,
                                    static_cast<int>(grid.resolution), gains, fourier_options);
  const auto vertex_displacement = sampling::gather(vertices_in_grid, grid_triangles, grid_displacement);
  result.fourier_positions.resize(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    result.fourier_positions[v] = mesh.positions[v] + vertex_displacement[v];
  add_time(times, "fourier", watch.ms());

  // Far vertices: beyond far_distance of every vertex the raw deformation moves.
  std::vector<glm::dvec3> delta(proxy_samples.size());
  for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = edited_samples[i] - proxy_samples[i];
  const auto raw_vertex = sampling::gather(vertices_in_grid, grid_triangles, delta);
  double peak = 0;
  for (const glm::dvec3& d : raw_vertex) peak = std::max(peak, glm::length(d));
  std::vector<glm::dvec2> grid_coordinates;
  if (options.far_in == FarDistances::grid) grid_coordinates = session.vertex_grid_coordinates();
  const std::vector<glm::dvec2>& where = options.far_in == FarDistances::grid ? grid_coordinates : uv;
  std::vector<glm::dvec2> support;
  std::vector<glm::dvec3> raw_positions(mesh.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    raw_positions[v] = mesh.positions[v] + raw_vertex[v];
    if (glm::length(raw_vertex[v]) > 1e-9 * peak) support.push_back(where[v]);
  }
  const std::vector<bool> far = far_from(where, support, options.far_distance);
  result.far_vertices = static_cast<std::size_t>(std::count(far.begin(), far.end(), true));
  result.raw = measure(mesh.positions, raw_positions, far);
  result.wavelet = measure(mesh.positions, result.wavelet_positions, far);
  result.fourier = measure(mesh.positions, result.fourier_positions, far);
  return result;
}

}  // namespace meshwave::pipeline
