#include "host/sampling/sample.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <sstream>

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/gpu/context.h"
#include "host/mesh/adjacency.h"
#include "host/sampling/fold_guard.h"
#include "host/sampling/relax.h"

namespace meshwave::sampling {
namespace {

bool is_power_of_two(uint32_t n) {
  return n != 0 && (n & (n - 1)) == 0;
}

std::vector<glm::vec2> regular_grid(uint32_t n) {
  std::vector<glm::vec2> u(std::size_t(n) * n);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x)
      u[std::size_t(y) * n + x] = glm::vec2(float(x) / float(n - 1), float(y) / float(n - 1));
  return u;
}

// Bilinear interpolation in index space from an n_c x n_c grid to n_f x n_f.
template <class T>
std::vector<T> upsample(const std::vector<T>& coarse, uint32_t n_c, uint32_t n_f) {
  std::vector<T> fine(std::size_t(n_f) * n_f);
  const double scale = double(n_c - 1) / double(n_f - 1);
  for (uint32_t y = 0; y < n_f; ++y) {
    const double fy = y * scale;
    const uint32_t y0 = std::min<uint32_t>(uint32_t(fy), n_c - 2);
    const float ty = float(fy - y0);
    for (uint32_t x = 0; x < n_f; ++x) {
      const double fx = x * scale;
      const uint32_t x0 = std::min<uint32_t>(uint32_t(fx), n_c - 2);
      const float tx = float(fx - x0);
      const T a = coarse[std::size_t(y0) * n_c + x0], b = coarse[std::size_t(y0) * n_c + x0 + 1];
      const T c = coarse[std::size_t(y0 + 1) * n_c + x0], d = coarse[std::size_t(y0 + 1) * n_c + x0 + 1];
      fine[std::size_t(y) * n_f + x] =
          (a * (1.0f - tx) + b * tx) * (1.0f - ty) + (c * (1.0f - tx) + d * tx) * ty;
    }
  }
  return fine;
}

// Location hints of an n_f x n_f grid from an n_c x n_c one: the nearest coarse sample in index space.
std::vector<Location> upsample_hints(const std::vector<Location>& coarse, uint32_t n_c, uint32_t n_f) {
  std::vector<Location> fine(std::size_t(n_f) * n_f);
  const double scale = double(n_c - 1) / double(n_f - 1);
  for (uint32_t y = 0; y < n_f; ++y) {
    const uint32_t cy = std::min<uint32_t>(uint32_t(std::lround(y * scale)), n_c - 1);
    for (uint32_t x = 0; x < n_f; ++x) {
      const uint32_t cx = std::min<uint32_t>(uint32_t(std::lround(x * scale)), n_c - 1);
      fine[std::size_t(y) * n_f + x] = coarse[std::size_t(cy) * n_c + cx];
    }
  }
  return fine;
}

}  // namespace

const char* to_string(SamplingMode mode) {
  return name_of<SamplingMode>(kSamplingModeNames, mode);
}

const char* to_string(LevelMethod method) {
  return method == LevelMethod::flow ? "flow" : "relaxation";
}

uint32_t SamplingGrid::iterations() const {
  uint32_t total = 0;
  for (const auto& level : levels) total += level.iterations;
  return total;
}

double SamplingGrid::max_step() const {
  return levels.empty() ? 0.0 : levels.back().max_step;
}

std::vector<glm::uvec3> SamplingGrid::triangles() const {
  const uint32_t n = resolution;
  std::vector<glm::uvec3> t;
  t.reserve(std::size_t(n - 1) * (n - 1) * 2);
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const uint32_t a = y * n + x, b = a + 1, c = a + n + 1, d = a + n;
      t.push_back({a, b, c});
      t.push_back({a, c, d});
    }
  return t;
}

uint32_t level_count(const SamplingOptions& options) {
  if (options.relax.levels > 0) return options.relax.levels;
  uint32_t levels = 1;
  while ((options.resolution >> levels) >= 16) ++levels;
  return levels;
}

void validate(const SampledSurface& surface, const SamplingOptions& options) {
  const uint32_t n = options.resolution;
  const RelaxOptions& relax = options.relax;
  if (!is_power_of_two(n) || n < 64 || n > 4096)
    throw InputError("sampling resolution " + std::to_string(n) + " must be a power of two in [64, 4096]");
  if (relax.levels > 12 || (relax.levels > 0 && (n >> (relax.levels - 1)) < 4))
    throw InputError("sampling levels " + std::to_string(relax.levels) +
                     " leave a coarsest grid below 4 at N = " + std::to_string(n));
  if (!(relax.coarse_stall_improvement >= 0.0 && relax.coarse_stall_improvement < 1.0))
    throw InputError("sampling coarse stall improvement must be in [0, 1)");
  if (relax.patch_samples < 1 || relax.patch_samples > 8)
    throw InputError("sampling patch samples " + std::to_string(relax.patch_samples) + " must be in [1, 8]");
  if (!(relax.lambda > 0.0 && relax.lambda <= 2.0))
    throw InputError("sampling lambda " + std::to_string(relax.lambda) + " must be in (0, 2]");
  if (!(relax.beta >= 0.0 && relax.beta <= 1.0))
    throw InputError("sampling beta " + std::to_string(relax.beta) + " must be in [0, 1]");
  if (!(relax.p_relative > 0.0))
    throw InputError("sampling density offset p " + std::to_string(relax.p_relative) +
                     " must be positive (a fraction of the mean density)");
  if (!(options.epsilon >= 0.0)) throw InputError("sampling epsilon must be >= 0");
  if (!(relax.weight_clip >= 1.0)) throw InputError("sampling weight clip must be >= 1");
  if (!(relax.rho_max >= 0.0))
    throw InputError("sampling rho bound " + std::to_string(relax.rho_max) + " must be >= 0 (0: rho = 1)");
  if (!(relax.step_shrink >= 0.0 && relax.step_shrink < 1.0))
    throw InputError("sampling step shrink " + std::to_string(relax.step_shrink) +
                     " must be in [0, 1) (0: no step control)");
  if (!(relax.step_grow >= 1.0 && relax.step_grow <= 10.0))
    throw InputError("sampling step growth " + std::to_string(relax.step_grow) + " must be in [1, 10]");
  if (!(relax.step_scale_min > 0.0 && relax.step_scale_min <= 1.0))
    throw InputError("sampling step factor bound " + std::to_string(relax.step_scale_min) +
                     " must be in (0, 1]");
  if (surface.uv.size() != surface.positions.size())
    throw InputError("sampling: " + std::to_string(surface.uv.size()) + " uv for " +
                     std::to_string(surface.positions.size()) + " vertices");
  if (surface.triangles.empty()) throw InputError("sampling: the surface has no triangles");
  const double tolerance = 1e-9;
  for (std::size_t i = 0; i < surface.uv.size(); ++i) {
    const glm::dvec2 u = surface.uv[i];
    if (!std::isfinite(u.x) || !std::isfinite(u.y) || u.x < -tolerance || u.y < -tolerance ||
        u.x > 1 + tolerance || u.y > 1 + tolerance)
      throw InputError("sampling: uv of vertex " + std::to_string(i) + " is outside [0,1]^2");
    const glm::dvec3 p = surface.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError("sampling: position of vertex " + std::to_string(i) + " is not finite");
  }
  std::size_t flipped = 0, first = 0;
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    const glm::uvec3 tri = surface.triangles[t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= surface.uv.size())
        throw InputError("sampling: triangle " + std::to_string(t) + " names vertex " +
                         std::to_string(tri[k]) + " of " + std::to_string(surface.uv.size()));
    const glm::dvec2 a = surface.uv[tri[0]], b = surface.uv[tri[1]], c = surface.uv[tri[2]];
    const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (area < 0) {
      if (flipped == 0) first = t;
      ++flipped;
    }
  }
  if (flipped)
    throw InputError("sampling: the parameterization has " + std::to_string(flipped) +
                     " flipped triangle(s) in uv (first: triangle " + std::to_string(first) + ")");
}

std::vector<double> vertex_density(const std::vector<glm::dvec3>& positions,
                                   const std::vector<glm::uvec3>& triangles) {
  std::vector<double> ring_area(positions.size(), 0.0), density(positions.size(), 0.0);
  std::vector<uint32_t> incident(positions.size(), 0);
  double total = 0;
  for (const glm::uvec3& t : triangles) {
    const double a =
        0.5 * glm::length(glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]));
    total += a;
    for (int k = 0; k < 3; ++k) {
      ring_area[t[k]] += a;
      ++incident[t[k]];
    }
  }
  // Valence: the vertex's neighbours along edges.
  const VertexAdjacency adjacency = vertex_adjacency(positions.size(), triangles);
  const double count = double(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double valence = double(adjacency.offsets[i + 1] - adjacency.offsets[i]);
    const double area = std::max(ring_area[i], 1e-300);
    density[i] = incident[i] ? (valence + 1.0) / (count * area / std::max(total, 1e-300)) : 0.0;
  }
  return density;
}

SurfaceData prepare_surface(const SampledSurface& surface) {
  SurfaceData data;
  data.index = build_locate_index(surface.uv, surface.triangles);
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const auto& p : surface.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double diagonal = std::max(glm::length(hi - lo), 1e-300);
  const std::vector<double> density = vertex_density(surface.positions, surface.triangles);
  double mean = 0;
  for (double d : density) mean += d;
  mean = std::max(mean / std::max<std::size_t>(1, density.size()), 1e-300);
  data.vertex_values.resize(surface.positions.size());
  for (std::size_t i = 0; i < surface.positions.size(); ++i)
    data.vertex_values[i] =
        glm::vec4(glm::vec3((surface.positions[i] - centre) / diagonal), float(density[i] / mean));
  return data;
}

std::vector<glm::dvec3> gather(std::span<const Location> locations, std::span<const glm::uvec3> triangles,
                               std::span<const glm::dvec3> vertex_values) {
  std::vector<glm::dvec3> out(locations.size(), glm::dvec3(0.0));
  for (std::size_t i = 0; i < locations.size(); ++i) {
    const Location& l = locations[i];
    if (l.triangle == kNoTriangle) continue;
    if (l.triangle >= triangles.size())
      throw InputError("gather: location " + std::to_string(i) + " names triangle " +
                       std::to_string(l.triangle) + " of " + std::to_string(triangles.size()));
    const glm::uvec3 t = triangles[l.triangle];
    for (int k = 0; k < 3; ++k)
      if (t[k] >= vertex_values.size())
        throw InputError("gather: triangle " + std::to_string(l.triangle) + " names vertex " +
                         std::to_string(t[k]) + " of " + std::to_string(vertex_values.size()));
    // Renormalize: float barycentrics sum to 1 within a few ulps.
    const double b0 = l.b0, b1 = l.b1, b2 = l.b2, s = b0 + b1 + b2;
    out[i] = (b0 * vertex_values[t[0]] + b1 * vertex_values[t[1]] + b2 * vertex_values[t[2]]) / s;
  }
  return out;
}

std::vector<Location> locate(std::span<const glm::dvec2> points, std::span<const glm::dvec2> uv,
                             std::span<const glm::uvec3> triangles, Backend backend) {
  const LocateIndex index = build_locate_index(uv, triangles);
  std::vector<glm::vec2> p(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) p[i] = glm::vec2(points[i]);
  std::vector<Location> out(points.size(), Location{kNoTriangle, 0, 0, 0});
  if (backend == Backend::gpu)
    locate_gpu(gpu::Context::shared(), out, p, index, false);
  else
    locate_cpu(out, p, index, false);
  return out;
}

SamplingGrid sample(const SampledSurface& surface, const SamplingOptions& options, Backend backend,
                    StageTimes* times) {
  validate(surface, options);
  Stopwatch total;
  SamplingGrid grid;
  grid.resolution = options.resolution;
  grid.mode = options.mode;
  grid.backend = backend;
  trace("sample: validated");
  SurfaceData data = prepare_surface(surface);
  trace("sample: located and weighed the surface");
  const uint32_t n = options.resolution;
  std::vector<glm::vec2> u;
  std::vector<Location> locations;
  if (options.mode == SamplingMode::regular) {
    u = regular_grid(n);
    locations.assign(u.size(), Location{kNoTriangle, 0, 0, 0});
    if (backend == Backend::gpu)
      locate_gpu(gpu::Context::shared(), locations, u, data.index, false);
    else
      locate_cpu(locations, u, data.index, false);
  }
  // adaptive: the flow first; where it does not reach the criterion the relaxation runs too,
  // and the better grid is kept.
  bool relax = options.mode != SamplingMode::regular;
  std::vector<glm::vec2> flow_u;
  std::vector<Location> flow_locations;
  double flow_error = 0;
  std::size_t flow_level = 0;
  if (options.mode == SamplingMode::adaptive && options.flow) {
    u.assign(std::size_t(n) * n, glm::vec2(0.0f));
    locations.assign(u.size(), Location{kNoTriangle, 0, 0, 0});
    EqualizeOptions flow = options.flow_options;
    flow.epsilon = options.epsilon;
    StageTimes flow_times;
    const EqualizeResult r = equalize_density(u, locations, data, n, flow, &flow_times);
    trace("sample: density flow");
    for (std::size_t k = 0; k < r.levels.size(); ++k) {
      const EqualizeLevel& level = r.levels[k];
      LevelReport report;
      report.method = LevelMethod::flow;
      report.backend = Backend::cpu;
      report.resolution = level.nodes;
      report.iterations = level.rounds + level.sweeps;
      report.retries = level.halvings;
      report.first_error = level.first_error;
      report.error = level.error;
      add_time(times, indexed_stage("level", grid.levels.size()), flow_times.ms(indexed_stage("level", k)));
      report.converged = level.nodes < n || r.converged;
      grid.levels.push_back(report);
    }
    relax = !r.converged;
    if (relax) {
      // The relaxation's levels carry the verdict unless the flow's grid is kept (below).
      grid.levels.back().converged = true;
      flow_level = grid.levels.size() - 1;
      flow_u = u;
      flow_locations = locations;
      flow_error = r.error;
      std::ostringstream line;
      line << "the density flow stopped at criterion " << r.error << " (threshold " << options.epsilon
           << "); the relaxation runs too and the better grid is kept";
      progress("sampling", line.str());
    }
  }
  if (relax) {
    const RelaxOptions& relax_options = options.relax;
    const uint32_t levels = level_count(options);
    uint32_t level_n = n >> (levels - 1);
    u = regular_grid(level_n);
    std::vector<float> log_weight(u.size(), 0.0f);
    for (uint32_t level = 0; level < levels; ++level) {
      if (level > 0) {
        const uint32_t fine = level_n * 2;
        u = upsample(u, level_n, fine);
        log_weight = upsample(log_weight, level_n, fine);
        level_n = fine;
        if (const uint32_t folded = grid_samples_on_folds(u, level_n); folded > 0) {
          const uint32_t off = untangle_grid(u, level_n, relax_options.max_halvings);
          progress("sampling", "level " + std::to_string(level_n) + "x" + std::to_string(level_n) +
                                   ": the upsampled grid folded at " + std::to_string(folded) +
                                   " samples; untangled (" + std::to_string(off) +
                                   " samples left off their upsampled position)");
        }
      }
      RelaxLevel relax_level;
      relax_level.n = level_n;
      relax_level.literal = options.mode == SamplingMode::adaptive_literal;
      relax_level.zhou_target = options.mode == SamplingMode::zhou;
      relax_level.coarse = level + 1 < levels;
      relax_level.epsilon = options.epsilon;
      // The coarse levels' patch density is measured on the finest regular grid, once.
      if (uses_patch_density(relax_options, relax_level) && data.finest_area_density.side == 0)
        data.finest_area_density = regular_grid_area_density(data.index, data.vertex_values, n);
      // A coarse level's budget: reaching it is a stop, not a failure (it only seeds the next level).
      const bool budgeted = level_iteration_cap(relax_options, relax_level) < relax_options.iteration_cap;
      // The walk of the first locate starts at the coarse level's location of the
      // nearest coarse sample (reused instead of a bucket search per sample).
      locations = level == 0 ? std::vector<Location>(u.size(), Location{kNoTriangle, 0, 0, 0})
                             : upsample_hints(locations, level_n / 2, level_n);
      Stopwatch watch;
      const Backend level_backend = backend == Backend::gpu && level_n >= relax_options.gpu_min_resolution
                                        ? Backend::gpu
                                        : Backend::cpu;
      const RelaxResult r = level_backend == Backend::gpu
                                ? relax_level_gpu(gpu::Context::shared(), u, log_weight, locations, data,
                                                  relax_options, relax_level)
                                : relax_level_cpu(u, log_weight, locations, data, relax_options, relax_level);
      LevelReport report;
      report.backend = level_backend;
      report.resolution = level_n;
      report.iterations = r.iterations;
      report.budget = budgeted && r.status == 2;
      report.converged = r.status == 1 || r.status == 3 || report.budget;
      report.stalled = r.status == 3;
      report.first_error = r.first_error;
      report.error = r.error;
      report.max_step = r.max_step;
      report.submissions = r.submissions;
      const double level_ms = watch.ms();
      add_time(times, indexed_stage("level", grid.levels.size()), level_ms);
      grid.levels.push_back(report);
      std::ostringstream line;
      line << to_string(options.mode) << " level " << level_n << "x" << level_n << ": " << r.iterations
           << " iterations, criterion " << r.first_error << " -> " << r.error << " ("
           << (report.stalled     ? "coarse level stalled"
               : report.budget    ? "coarse level at its budget"
               : report.converged ? "converged"
                                  : "stopped on the cap")
           << ", " << level_ms << " ms)";
      progress("sampling", line.str());
      if (!report.converged) {
        grid.converged = false;
        std::ostringstream warning;
        warning << "level " << level_n << "x" << level_n << " did not converge within "
                << relax_options.iteration_cap << " iterations: criterion " << r.error << " (threshold "
                << options.epsilon << "), last max step " << r.max_step;
        grid.warnings.push_back(warning.str());
      }
    }
  }
  if (!flow_u.empty()) {
    const double relaxed_error = grid.levels.back().error;
    if (flow_error <= relaxed_error) {
      u = std::move(flow_u);
      locations = std::move(flow_locations);
      grid.converged = false;
      grid.levels[flow_level].converged = false;
      grid.warnings.clear();
      std::ostringstream warning;
      warning << "the density flow stopped at criterion " << flow_error << " (threshold " << options.epsilon
              << "), the relaxation at " << relaxed_error << "; the flow's grid is kept";
      grid.warnings.push_back(warning.str());
    }
  }
  grid.uv.resize(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) grid.uv[i] = glm::dvec2(u[i]);
  grid.locations = std::move(locations);
  grid.positions = gather(grid.locations, surface.triangles, surface.positions);
  add_time(times, "sample", total.ms());
  return grid;
}

std::string grid_key(const SamplingOptions& o, Backend backend) {
  std::ostringstream key;
  key.precision(17);
  key << "mode=" << to_string(o.mode) << ";n=" << o.resolution << ";backend=" << to_string(backend);
  if (o.mode == SamplingMode::regular) return key.str();
  if (o.mode == SamplingMode::adaptive && o.flow) {
    const EqualizeOptions& f = o.flow_options;
    key << ";flow=" << f.first_nodes << "," << f.coarse_rounds << "," << f.max_rounds << "," << f.damping
        << "," << f.min_gain << "," << f.max_raster << "," << f.max_cells_per_step << "," << f.max_steps
        << "," << f.max_halvings << ";clip=" << f.round_clip << "," << f.hard_g << "," << f.fold_clip << ","
        << f.max_fold_clip << "," << f.min_fold_clip << "," << f.max_hard_rounds << "," << f.guard_rounds
        << "," << f.guard_keep << ";epsilon=" << o.epsilon;
    return key.str();
  }
  const RelaxOptions& r = o.relax;
  key << ";levels=" << r.levels << ";patch=" << r.patch_density << "," << r.patch_samples
      << ";coarse=" << r.coarse_stall_window << "," << r.coarse_stall_improvement << ","
      << r.coarse_iteration_cap << ";lambda=" << r.lambda << ";beta=" << r.beta << ";p=" << r.p_relative
      << ";epsilon=" << o.epsilon << ";clip=" << r.weight_clip << ";rho=" << r.rho_max
      << ";halvings=" << r.max_halvings << ";step=" << r.step_shrink << "," << r.step_grow << ","
      << r.step_scale_min << "," << r.step_control_after << ";cap=" << r.iteration_cap
      << ";literal_tolerance=" << r.literal_step_tolerance << ";gpu_min=" << r.gpu_min_resolution;
  return key.str();
}

GridSamples keep_grid(const SamplingGrid& grid, const SamplingOptions& options, Backend backend) {
  GridSamples kept;
  kept.key = grid_key(options, backend);
  kept.resolution = grid.resolution;
  kept.uv.resize(grid.uv.size());
  for (std::size_t i = 0; i < grid.uv.size(); ++i) kept.uv[i] = glm::vec2(grid.uv[i]);
  kept.levels = grid.levels;
  kept.locations = grid.locations;
  return kept;
}

bool kept_locations_fit(std::span<const Location> kept, std::size_t points, std::size_t triangles,
                        const char* what, bool may_miss) {
  if (kept.empty()) return false;
  if (kept.size() != points)
    throw InputError("kept grid: " + std::to_string(kept.size()) + " locations for " +
                     std::to_string(points) +
                     (std::string(what) == "vertex" ? " vertices" : " " + std::string(what) + "s"));
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Location& l = kept[i];
    if ((l.triangle == kNoTriangle ? !may_miss : l.triangle >= triangles) || !std::isfinite(l.b0) ||
        !std::isfinite(l.b1) || !std::isfinite(l.b2))
      throw InputError("kept grid: " + std::string(what) + " " + std::to_string(i) + " names triangle " +
                       std::to_string(l.triangle) + " of " + std::to_string(triangles) +
                       " (or its barycentrics are not finite)");
  }
  return true;
}

SamplingGrid grid_from_samples(const SampledSurface& surface, const GridSamples& samples,
                               const SamplingOptions& options, Backend backend, StageTimes* times) {
  validate(surface, options);
  Stopwatch total;
  const uint32_t n = options.resolution;
  if (samples.resolution != n || samples.uv.size() != std::size_t(n) * n)
    throw InputError("kept grid: " + std::to_string(samples.resolution) + "^2 samples, wanted " +
                     std::to_string(n) + "^2");
  for (std::size_t i = 0; i < samples.uv.size(); ++i) {
    const glm::vec2 u = samples.uv[i];
    if (!std::isfinite(u.x) || !std::isfinite(u.y) || u.x < 0 || u.y < 0 || u.x > 1 || u.y > 1)
      throw InputError("kept grid: sample " + std::to_string(i) + " is not in [0,1]^2");
  }
  SamplingGrid grid;
  grid.resolution = n;
  grid.mode = options.mode;
  grid.backend = backend;
  grid.levels = samples.levels;
  for (const LevelReport& level : grid.levels) grid.converged = grid.converged && level.converged;
  std::vector<Location> locations;
  if (kept_locations_fit(samples.locations, samples.uv.size(), surface.triangles.size(), "sample", true)) {
    // Kept with the grid: no locate index over the surface (most of the work at 1M vertices).
    locations = samples.locations;
  } else {
    const LocateIndex index = build_locate_index(surface.uv, surface.triangles);
    locations.assign(samples.uv.size(), Location{kNoTriangle, 0, 0, 0});
    if (backend == Backend::gpu)
      locate_gpu(gpu::Context::shared(), locations, samples.uv, index, false);
    else
      locate_cpu(locations, samples.uv, index, false);
  }
  grid.uv.resize(samples.uv.size());
  for (std::size_t i = 0; i < samples.uv.size(); ++i) grid.uv[i] = glm::dvec2(samples.uv[i]);
  grid.locations = std::move(locations);
  grid.positions = gather(grid.locations, surface.triangles, surface.positions);
  add_time(times, "sample", total.ms());
  return grid;
}

}  // namespace meshwave::sampling
