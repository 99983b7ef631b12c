#include "host/sampling/relax.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/sampling/area_density.h"
#include "host/sampling/fold_guard.h"
#include "host/sampling/kernels.h"

namespace meshwave::sampling {
namespace {

inline float cross2(glm::vec2 a, glm::vec2 b) {
  return a.x * b.y - a.y * b.x;
}

// The CPU reference reads the level's parameters from the GPU's push constants (relax_push), so
// that both compute with the same float values.
inline bool is_literal(const SamplingRelaxPush& p) {
  return p.mode == 1u;
}

void check_sizes(std::span<glm::vec2> u, std::span<float> log_weight, std::span<Location> locations,
                 const SurfaceData& surface, const SamplingRelaxPush& p) {
  const std::size_t count = std::size_t(p.n) * p.n;
  if (u.size() != count || log_weight.size() != count || locations.size() != count)
    throw InputError("relax: buffers of " + std::to_string(u.size()) + "/" +
                     std::to_string(log_weight.size()) + "/" + std::to_string(locations.size()) +
                     " samples for a " + std::to_string(p.n) + "^2 grid");
  if (surface.vertex_values.size() != surface.index.vertex_count())
    throw InputError("relax: " + std::to_string(surface.vertex_values.size()) + " vertex values for " +
                     std::to_string(surface.index.vertex_count()) + " vertices");
}

float triangle_area(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  return 0.5f * glm::length(glm::cross(b - a, c - a));
}

// The chord-quad or patch area of one cell (x, y) of the grid (shaders/sampling_cell_area.glsl).
float cell_area_cpu(const std::vector<glm::vec4>& v, const std::vector<glm::vec2>& u, int n, int cx, int cy,
                    const AreaDensityRaster* patch, const SamplingRelaxPush& p) {
  auto at = [&](int x, int y) { return glm::vec3(v[std::size_t(y) * n + x]); };
  auto uv_at = [&](int x, int y) { return u[std::size_t(y) * n + x]; };
  if (!patch) {
    const glm::vec3 a = at(cx, cy), b = at(cx + 1, cy), c = at(cx + 1, cy + 1), e = at(cx, cy + 1);
    return 0.5f * glm::length(glm::cross(c - a, e - b));
  }
  const glm::vec2 a = uv_at(cx, cy), b = uv_at(cx + 1, cy), c = uv_at(cx + 1, cy + 1), e = uv_at(cx, cy + 1);
  const float uv_area = 0.5f * cross2(c - a, e - b);
  const int k = int(p.patch_samples);
  float sum = 0.0f;
  for (int sy = 0; sy < k; ++sy)
    for (int sx = 0; sx < k; ++sx) {
      const float tx = (float(sx) + 0.5f) / float(k), ty = (float(sy) + 0.5f) / float(k);
      const glm::vec2 q = (a * (1.0f - tx) + b * tx) * (1.0f - ty) + (e * (1.0f - tx) + c * tx) * ty;
      sum += sample_area_density(*patch, q);
    }
  return uv_area * sum / float(k * k);
}

// Mirrors shaders/sampling_density.comp (per-sample value; sums in double). Corrected modes:
// each cell's area once (`cells`, (n-1)^2, as sampling_cell_area.comp), then each sample's
// incident cells summed in the shader's order.
void density_cpu(std::vector<float>& density, std::vector<float>& cells, const std::vector<glm::vec4>& v,
                 const std::vector<glm::vec2>& u, const AreaDensityRaster* patch,
                 const SamplingRelaxPush& p) {
  const int n = int(p.n);
  const bool literal = is_literal(p);
  auto at = [&](int x, int y) { return glm::vec3(v[std::size_t(y) * n + x]); };
  if (!literal) {
    cells.resize(std::size_t(n - 1) * (n - 1));
    for (int cy = 0; cy < n - 1; ++cy)
      for (int cx = 0; cx < n - 1; ++cx)
        cells[std::size_t(cy) * (n - 1) + cx] = cell_area_cpu(v, u, n, cx, cy, patch, p);
  }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      float d;
      if (!literal) {
        float area = 0.0f, quads = 0.0f;
        for (int cy = y - 1; cy <= y; ++cy)
          for (int cx = x - 1; cx <= x; ++cx) {
            if (cx < 0 || cy < 0 || cx >= n - 1 || cy >= n - 1) continue;
            area += cells[std::size_t(cy) * (n - 1) + cx];
            quads += 1.0f;
          }
        d = quads / std::max(area, 1e-20f);
      } else {
        const glm::vec3 s = at(x, y);
        float area = 0.0f, triangles = 0.0f;
        if (x < n - 1 && y < n - 1) {
          area += triangle_area(s, at(x + 1, y), at(x + 1, y + 1));
          area += triangle_area(s, at(x + 1, y + 1), at(x, y + 1));
          triangles += 2.0f;
        }
        if (x > 0 && y < n - 1) {
          area += triangle_area(s, at(x, y + 1), at(x - 1, y));
          triangles += 1.0f;
        }
        if (x > 0 && y > 0) {
          area += triangle_area(s, at(x - 1, y - 1), at(x, y - 1));
          area += triangle_area(s, at(x - 1, y), at(x - 1, y - 1));
          triangles += 2.0f;
        }
        if (x < n - 1 && y > 0) {
          area += triangle_area(s, at(x, y - 1), at(x + 1, y));
          triangles += 1.0f;
        }
        const bool border = x == 0 || y == 0 || x == n - 1 || y == n - 1;
        const float valence = triangles + (border ? 1.0f : 0.0f);
        d = (valence + 1.0f) / std::max(area, 1e-20f);
      }
      density[std::size_t(y) * n + x] = d;
    }
}

struct CpuState {
  uint32_t status = 0, iterations = 0, checks = 0;
  float max_step = 3.0e38f;
  float mean_density = 0, mean_target = 0, mean_log = 0, error = 0, first_error = 0;
  float best_error = 0;
  uint32_t best_check = 0;
};

// Per-sample step control (RelaxOptions::step_shrink; shaders/sampling_relax.comp
// controlled_step): memory holds the sample's previous step (xy) and 1 - its step factor (z, so
// that a zeroed buffer starts every factor at 1). Returns the scaled step and remembers it.
glm::vec2 controlled_step(glm::vec4& memory, glm::vec2 step, const SamplingRelaxPush& p) {
  const glm::vec2 previous(memory);
  const float previous_scale = 1.0f - memory.z;
  // The cosine of the turn between the two steps: a reversal (-1) shrinks the factor by
  // step_shrink, a turn of 90 degrees or less grows it by step_grow, linearly in between (a
  // continuous rule: float rounding of the steps moves the factor by as little).
  const float lengths = glm::length(previous) * glm::length(step);
  const float cosine = lengths > 1e-30f ? glm::dot(previous, step) / lengths : 0.0f;
  const float factor = p.step_grow - (p.step_grow - p.step_shrink) * std::max(0.0f, -cosine);
  const float scale = std::min(1.0f, std::max(p.step_scale_min, previous_scale * factor));
  step *= scale;
  memory = glm::vec4(step, 1.0f - scale, 0.0f);
  return step;
}

// Mirrors shaders/sampling_relax.comp for sample i of the colour pass that holds it: its step
// from the grid as the previous passes left it (u, v, locations), applied in place, halved
// against folds; if it moved, re-located and its 3D point gathered (`iteration`: the level's
// iteration, 1-based, for RelaxOptions::step_control_after). Reads no sample of i's
// colour except i.
void relax_sample(std::vector<glm::vec2>& u, std::span<float> log_weight,
                  const std::vector<glm::vec2>& ratio_log, std::vector<glm::vec4>& v,
                  std::span<Location> locations, const SurfaceData& surface, const SamplingRelaxPush& p,
                  float mean_log, std::span<glm::vec4> step_memory, uint32_t iteration, uint32_t i,
                  float& max_step) {
  const uint32_t n = p.n;
  auto weight_of = [&](uint32_t j) {
    return ratio_log[j].x * std::exp(std::clamp(ratio_log[j].y - mean_log, -p.log_clip, p.log_clip));
  };
  const glm::vec2 rl_i = ratio_log[i];
  const float log_w = std::clamp(rl_i.y - mean_log, -p.log_clip, p.log_clip);
  log_weight[i] = log_w;
  const float w_i = rl_i.x * std::exp(log_w);
  const int x = int(i % n), y = int(i / n), last = int(n) - 1;
  const glm::vec2 u_i = u[i];
  const bool x_border = x == 0 || x == last, y_border = y == 0 || y == last;
  if (x_border && y_border) return;  // corners stay
  glm::vec3 ju(0.0f), jv(0.0f);
  bool jacobian = false;
  const Location l = locations[i];
  if (l.triangle != kNoTriangle) {
    const auto& tri = surface.index.triangles;
    const std::size_t t = 3 * std::size_t(l.triangle);
    const glm::vec2 p0 = surface.index.uv[tri[t]];
    const glm::vec2 e1 = surface.index.uv[tri[t + 1]] - p0, e2 = surface.index.uv[tri[t + 2]] - p0;
    const glm::vec3 q0 = glm::vec3(surface.vertex_values[tri[t]]);
    const glm::vec3 f1 = glm::vec3(surface.vertex_values[tri[t + 1]]) - q0;
    const glm::vec3 f2 = glm::vec3(surface.vertex_values[tri[t + 2]]) - q0;
    const float det = cross2(e1, e2);
    if (det > 0.0f) {
      ju = (f1 * e2.y - f2 * e1.y) / det;
      jv = (f2 * e1.x - f1 * e2.x) / det;
      jacobian = true;
    }
  }
  const glm::vec3 v_i = glm::vec3(v[i]);
  glm::vec2 delta(0.0f);
  if (!is_literal(p)) {
    glm::vec2 numerator(0.0f);
    float denominator = 0.0f;
    static constexpr int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& o : offsets) {
      const int xj = x + o[0], yj = y + o[1];
      if (xj < 0 || yj < 0 || xj > last || yj > last) continue;
      const uint32_t j = uint32_t(yj) * n + uint32_t(xj);
      const float c = w_i + weight_of(j);
      const glm::vec2 du = u[j] - u_i;
      float rho = 1.0f;
      if (p.rho_max > 0.0f && jacobian) {
        const float linear = glm::length(ju * du.x + jv * du.y);
        const float chord = glm::length(glm::vec3(v[j]) - v_i);
        if (linear > 1e-30f) rho = std::min(p.rho_max, chord / linear);
      }
      numerator += c * rho * du;
      denominator += c;
    }
    if (denominator > 0.0f) delta = numerator / denominator;
  } else if (jacobian) {
    glm::vec3 weighted(0.0f);
    float denominator = 0.0f;
    static constexpr int offsets[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}};
    for (const auto& o : offsets) {
      const int xj = x + o[0], yj = y + o[1];
      if (xj < 0 || yj < 0 || xj > last || yj > last) continue;
      const uint32_t j = uint32_t(yj) * n + uint32_t(xj);
      const float c = w_i + weight_of(j);
      weighted += c * glm::vec3(v[j]);
      denominator += c;
    }
    if (denominator > 0.0f) {
      const glm::vec3 g = weighted / denominator - v_i;
      const float a = glm::dot(ju, ju), b = glm::dot(ju, jv), d = glm::dot(jv, jv);
      const glm::vec2 rhs(glm::dot(ju, g), glm::dot(jv, g));
      const float det = a * d - b * b;
      if (det > 0.0f) delta = glm::vec2(d * rhs.x - b * rhs.y, a * rhs.y - b * rhs.x) / det;
    }
  }
  if (y_border) delta.y = 0.0f;
  if (x_border) delta.x = 0.0f;
  glm::vec2 step = p.lambda * delta;
  if (!step_memory.empty() && iteration > p.step_control_after)
    step = controlled_step(step_memory[i], step, p);
  const glm::vec2 accepted = guarded_position(u, n, i, step, p.max_halvings);
  max_step = std::max(max_step, glm::length(accepted - u_i));
  if (accepted == u_i) return;
  u[i] = accepted;
  // Re-locate (walk from its triangle) and gather its 3D point.
  locations[i] = locate_one(surface.index, accepted, l.triangle, true);
  gather_cpu(std::span(&v[i], 1), std::span<const Location>(&locations[i], 1), surface.index,
             surface.vertex_values);
}

// The area density of a patch-density level: the finest raster box-averaged onto
// SamplingRelaxPush::patch_side = 2k(n-1) texels.
AreaDensityRaster level_area_density(const SurfaceData& surface, const SamplingRelaxPush& p) {
  if (surface.finest_area_density.side == 0)
    throw InputError("relax: a patch-density level needs the surface's finest area density");
  return resample_area_density(surface.finest_area_density, p.patch_side);
}

}  // namespace

struct GpuSurface {
  GpuSurface(gpu::Context& context, const SurfaceData& surface)
      : context(&context),
        index(context, surface.index),
        vertex_values(context, surface.vertex_values.size() * sizeof(glm::vec4)),
        vertex_count(surface.vertex_values.size()) {
    vertex_values.upload(surface.vertex_values);
  }
  gpu::Context* context;
  GpuLocateIndex index;
  gpu::Buffer vertex_values;
  std::size_t vertex_count;
};

namespace {

const GpuSurface& gpu_surface(gpu::Context& context, const SurfaceData& surface) {
  const std::shared_ptr<const GpuSurface>& cached = surface.gpu_cache;
  if (!cached || cached->context != &context || cached->vertex_count != surface.vertex_values.size() ||
      cached->index.triangle_count != surface.index.triangle_count())
    surface.gpu_cache = std::make_shared<const GpuSurface>(context, surface);
  return *surface.gpu_cache;
}

}  // namespace

bool uses_patch_density(const RelaxOptions& options, const RelaxLevel& level) {
  return level.coarse && !level.literal && options.patch_density;
}

uint32_t level_iteration_cap(const RelaxOptions& options, const RelaxLevel& level) {
  const bool budgeted = level.coarse && !level.literal && options.coarse_iteration_cap > 0 &&
                        options.coarse_iteration_cap < options.iteration_cap;
  return budgeted ? options.coarse_iteration_cap : options.iteration_cap;
}

SamplingRelaxPush relax_push(const RelaxOptions& options, const RelaxLevel& level,
                             const SurfaceData& surface) {
  if (level.n < 2) throw InputError("relax: grid side " + std::to_string(level.n) + " is below 2");
  SamplingRelaxPush push{};
  push.n = level.n;
  push.mode = level.literal ? 1u : 0u;
  push.zhou_target = level.zhou_target ? 1u : 0u;
  push.lambda = float(options.lambda);
  push.beta = float(options.beta);
  push.p_relative = float(options.p_relative);
  push.epsilon = float(level.epsilon);
  push.log_clip = float(std::log(options.weight_clip));
  push.rho_max = float(options.rho_max);
  push.max_halvings = options.max_halvings;
  push.cap = level_iteration_cap(options, level);
  push.partial_count =
      static_cast<uint32_t>(gpu::group_count(std::size_t(level.n) * level.n, detail::kLocalSize));
  push.step_tolerance = float(options.literal_step_tolerance / double(level.n - 1));
  if (uses_patch_density(options, level)) {
    push.patch_side = 2 * options.patch_samples * (level.n - 1);
    push.patch_samples = options.patch_samples;
  }
  // The stall stop on coarse levels of the corrected modes only (0: never).
  if (level.coarse && !level.literal) {
    push.stall_window = options.coarse_stall_window;
    push.stall_improvement = float(options.coarse_stall_improvement);
  }
  // The relax passes re-locate what they move: the surface's bucket grid and walk length.
  const LocateIndex& index = surface.index;
  push.max_walk = index.max_walk;
  push.grid_size = index.grid_size;
  push.origin_x = index.origin.x;
  push.origin_y = index.origin.y;
  push.cell_w = index.cell.x;
  push.cell_h = index.cell.y;
  // Step control on the finest level of the corrected modes only: on every level it changed the
  // coarse grids that seed the finest (docs/SAMPLING.md "Step control"). step_shrink 0: off.
  if (!level.coarse && !level.literal && options.step_shrink > 0.0) {
    push.step_shrink = float(options.step_shrink);
    push.step_grow = float(options.step_grow);
    push.step_scale_min = float(options.step_scale_min);
    push.step_control_after = options.step_control_after;
  }
  return push;
}

RelaxResult relax_level_cpu(std::span<glm::vec2> u, std::span<float> log_weight,
                            std::span<Location> locations, const SurfaceData& surface,
                            const RelaxOptions& options, const RelaxLevel& level) {
  const SamplingRelaxPush p = relax_push(options, level, surface);
  check_sizes(u, log_weight, locations, surface, p);
  const bool literal = is_literal(p);
  const std::size_t count = std::size_t(p.n) * p.n;
  std::vector<glm::vec2> current(u.begin(), u.end());
  std::vector<glm::vec4> v(count);
  std::vector<float> density(count), cells;
  std::vector<glm::vec2> ratio_log(count);
  locate_cpu(locations, current, surface.index, true);
  gather_cpu(v, locations, surface.index, surface.vertex_values);
  AreaDensityRaster raster;
  if (p.patch_side) raster = level_area_density(surface, p);
  const AreaDensityRaster* patch = raster.side ? &raster : nullptr;
  CpuState s;
  // Per-sample step control: previous step and 1 - step factor (controlled_step).
  std::vector<glm::vec4> step_memory(p.step_shrink > 0.0f ? count : 0, glm::vec4(0.0f));
  while (true) {
    // density + finish stage 0
    density_cpu(density, cells, v, current, patch, p);
    double sum_density = 0, sum_target = 0;
    for (std::size_t i = 0; i < count; ++i) {
      sum_density += density[i];
      sum_target += v[i].w;
    }
    s.mean_density = float(sum_density / double(count));
    s.mean_target = float(sum_target / double(count));
    // weights + finish stage 1
    double sum_log = 0, sum_error = 0;
    for (std::size_t i = 0; i < count; ++i) {
      const float d = density[i] / s.mean_density;
      const float t = p.zhou_target ? v[i].w / s.mean_target : 1.0f;
      const float r = (t + p.p_relative) / (d + p.p_relative);
      const float l = !literal ? log_weight[i] + p.beta * std::log(r) : 0.0f;
      ratio_log[i] = glm::vec2(r, l);
      sum_log += l;
      sum_error += std::abs(d - t);
    }
    s.mean_log = float(sum_log / double(count));
    s.error = float(sum_error / double(count));
    if (s.checks == 0) s.first_error = s.error;
    if (s.checks == 0 || s.error < s.best_error * (1.0f - p.stall_improvement)) {
      s.best_error = s.error;
      s.best_check = s.checks;
    }
    s.checks += 1;
    uint32_t status = 0;
    if (!literal) {
      if (s.error < p.epsilon) status = 1;
    } else if (s.checks > 1 && s.max_step < p.step_tolerance) {
      status = 1;
    }
    if (status == 0 && s.iterations >= p.cap) status = 2;
    if (status == 0 && p.stall_window > 0 && s.checks - 1 - s.best_check >= p.stall_window) status = 3;
    s.status = status;
    if (status != 0) break;
    s.iterations += 1;
    s.max_step = 0.0f;
    // The step: Gauss-Seidel by colour; each pass moves one colour's samples and re-locates them.
    const uint32_t pass = uint32_t(detail::colour_sample_count(p.n));
    for (uint32_t colour = 0; colour < 3; ++colour)
      for (uint32_t k = 0; k < pass; ++k) {
        const uint32_t i = detail::colour_sample(k, p.n, colour);
        if (i != detail::kNoSample)
          relax_sample(current, log_weight, ratio_log, v, locations, surface, p, s.mean_log, step_memory,
                       s.iterations, i, s.max_step);
      }
  }
  std::copy(current.begin(), current.end(), u.begin());
  RelaxResult result;
  result.iterations = s.iterations;
  result.status = s.status;
  result.error = s.error;
  result.first_error = s.first_error;
  result.max_step = s.iterations > 0 ? s.max_step : 0.0f;
  return result;
}

RelaxResult relax_level_gpu(gpu::Context& context, std::span<glm::vec2> u, std::span<float> log_weight,
                            std::span<Location> locations, const SurfaceData& surface,
                            const RelaxOptions& options, const RelaxLevel& level) {
  const SamplingRelaxPush push = relax_push(options, level, surface);
  check_sizes(u, log_weight, locations, surface, push);
  const bool literal = is_literal(push);
  Stopwatch level_watch;
  double record_ms = 0, submit_ms = 0, setup_ms = 0;
  const std::size_t count = std::size_t(push.n) * push.n;
  const std::size_t groups = gpu::group_count(count, detail::kLocalSize);
  const GpuSurface& resident = gpu_surface(context, surface);
  const GpuLocateIndex& index = resident.index;
  const gpu::Buffer& vertex_values = resident.vertex_values;
  gpu::Buffer uv(context, count * sizeof(glm::vec2));  // relaxed in place, colour by colour
  uv.upload(u.data(), u.size_bytes());
  gpu::Buffer log_w(context, count * 4);
  log_w.upload(log_weight.data(), log_weight.size_bytes());
  gpu::Buffer location_buffer(context, count * sizeof(Location));
  location_buffer.upload(locations.data(), locations.size_bytes());
  gpu::Buffer v(context, count * sizeof(glm::vec4));
  gpu::Buffer density(context, count * 4);
  gpu::Buffer ratio_log(context, count * sizeof(glm::vec2));
  // One partial sum per subgroup of density and weights (at most one per sample).
  gpu::Buffer partials(context, count * sizeof(glm::vec2));
  // Per-sample step control (controlled_step): zeroed = every step factor 1; bound but unused when off.
  const bool step_control = push.step_shrink > 0.0f;
  gpu::Buffer step_memory(context, step_control ? count * sizeof(glm::vec4) : 16);
  gpu::Buffer state(context, sizeof(SamplingRelaxState));
  SamplingRelaxState initial{};
  initial.max_step_bits = std::bit_cast<uint32_t>(3.0e38f);
  state.upload(&initial, sizeof(initial));

  AreaDensityRaster raster;
  if (push.patch_side) raster = level_area_density(surface, push);
  // Small grids: the last subgroup of density / weights sums the partials and updates the state
  // (two dispatches less per iteration); large ones: sampling_finish.comp, one workgroup.
  const bool fused_finish = count <= options.fused_finish_max_samples;
  const bool inline_cells = count <= options.inline_cells_max_samples && !literal;
  const detail::Variant density_variant =
      (literal ? 1u : 0u) | (fused_finish ? 2u : 0u) | (inline_cells ? 4u : 0u) | (raster.side ? 8u : 0u);
  const detail::Variant weights_variant =
      (literal ? 1u : 0u) | (push.zhou_target ? 2u : 0u) | (fused_finish ? 4u : 0u);
  const gpu::ComputePipeline& density_kernel =
      detail::pipeline(context, detail::Kernel::density, density_variant);
  const gpu::ComputePipeline& weights_kernel =
      detail::pipeline(context, detail::Kernel::weights, weights_variant);
  const gpu::ComputePipeline& cell_area_kernel =
      detail::pipeline(context, detail::Kernel::cell_area, raster.side ? 1u : 0u);
  // Cell areas of sampling_cell_area.comp (unused, but bound, when inline or literal).
  gpu::Buffer cell_area(context, inline_cells || literal ? 16 : count * 4);
  const gpu::ComputePipeline& finish_kernel = detail::pipeline(context, detail::Kernel::finish);
  const gpu::ComputePipeline& relax_kernel =
      detail::pipeline(context, detail::Kernel::relax, literal ? 1u : 0u);
  // Workgroup counts (VkDispatchIndirectCommand x 2) of the per-sample kernels and of the colour
  // passes (one colour's samples, packed by colour_sample); the finish step zeroes them once the
  // level stops.
  const std::size_t pass = detail::colour_sample_count(push.n);
  const uint32_t indirect_init[8] = {
      uint32_t(groups), 1, 1, 0, uint32_t(gpu::group_count(pass, detail::kLocalSize)), 1, 1, 0};
  gpu::Buffer indirect(context, sizeof(indirect_init));
  indirect.upload(indirect_init, sizeof(indirect_init));
  constexpr std::size_t kGroups256 = 0, kPassGroups256 = 16;
  auto texels2 = [](const gpu::Buffer& b) { return gpu::Binding::texels(b, VK_FORMAT_R32G32_SFLOAT); };
  auto texels4 = [](const gpu::Buffer& b) { return gpu::Binding::texels(b, VK_FORMAT_R32G32B32A32_SFLOAT); };
  gpu::Buffer area_density(context, std::max<std::size_t>(16, raster.sigma.size() * 4));
  if (raster.side) area_density.upload(raster.sigma.data(), raster.sigma.size() * 4);
  const gpu::Binding area_texels = gpu::Binding::texels(area_density, VK_FORMAT_R32_SFLOAT);
  // The dispatch selectors: the finish step's stage, the relax pass's colour.
  SamplingRelaxPush push_stage1 = push;
  push_stage1.stage = 1;
  SamplingRelaxPush push_colour[3] = {push, push, push};
  for (uint32_t c = 0; c < 3; ++c) push_colour[c].colour = c;

  // MESHWAVE_SAMPLING_PROFILE=1: per-kernel times averaged over cycles 1..kProfiled of the first
  // submission (stderr); cycles past the stop time nothing and are left out.
  constexpr uint32_t kKernels = 4, kProfiled = 6;
  const bool profile = std::getenv("MESHWAVE_SAMPLING_PROFILE") != nullptr;
  gpu::CommandRecorder recorder(context, profile ? (kKernels + 1) * kProfiled + 4 : 0);
  setup_ms = level_watch.ms();
  std::vector<int> stamps;
  auto stamp = [&] {
    if (profile) stamps.push_back(recorder.timestamp());
  };
  if (step_control) recorder.fill(step_memory, 0);  // seen by the relax passes after the barriers below
  const int first_locate_begin = profile ? recorder.timestamp() : -1;
  detail::dispatch_locate(recorder, location_buffer, uv, count, index, true, nullptr, &v, &vertex_values,
                          nullptr, 0);
  recorder.barrier();
  const int first_locate_end = profile ? recorder.timestamp() : -1;
  int first_cycle_end = -1;
  RelaxResult result;
  SamplingRelaxState read{};
  const uint32_t per_submission = std::max<uint32_t>(1, options.check_every);
  while (true) {
    Stopwatch record_watch;
    for (uint32_t k = 0; k < per_submission; ++k) {
      const gpu::Buffer& from = uv;
      const bool timed = profile && result.submissions == 0 && k >= 1 && k <= kProfiled;
      if (profile && result.submissions == 0 && k == 1) first_cycle_end = recorder.timestamp();
      auto mark = [&] {
        if (timed) stamp();
      };
      mark();
      if (!literal && !inline_cells) {
        recorder.dispatch_indirect(cell_area_kernel,
                                   {cell_area, texels4(v), texels2(from), area_texels, state}, push, indirect,
                                   kGroups256);
        recorder.barrier();
      }
      // Densities and their means (finish stage 0).
      recorder.dispatch_indirect(
          density_kernel,
          {density, partials, texels4(v), state, gpu::Binding::texels(cell_area, VK_FORMAT_R32_SFLOAT),
           indirect, texels2(from), area_texels},
          push, indirect, kGroups256);
      recorder.barrier();
      if (!fused_finish) {
        recorder.dispatch(finish_kernel, {state, partials, indirect}, push, 1);
        recorder.barrier();
      }
      mark();
      // Weights, criterion and the stop decision (finish stage 1).
      recorder.dispatch_indirect(
          weights_kernel,
          {ratio_log, partials, gpu::Binding::texels(density, VK_FORMAT_R32_SFLOAT), texels4(v),
           gpu::Binding::texels(log_w, VK_FORMAT_R32_SFLOAT), state, indirect},
          push, indirect, kGroups256);
      recorder.barrier();
      if (!fused_finish) {
        recorder.dispatch(finish_kernel, {state, partials, indirect}, push_stage1, 1);
        recorder.barrier();
      }
      mark();
      // The step: three Gauss-Seidel passes, each moving one colour's samples and re-locating them
      // (walk from their triangle, gather their 3D point) before the next colour reads them.
      for (uint32_t c = 0; c < 3; ++c) {
        recorder.dispatch_indirect(
            relax_kernel,
            {uv, log_w, texels2(uv), texels2(ratio_log), texels4(v), location_buffer, texels2(index.uv),
             gpu::Binding::texels(index.triangles, VK_FORMAT_R32_UINT, 0, index.triangle_count * 12),
             texels4(vertex_values), state, v, gpu::Binding::texels(index.adjacency, VK_FORMAT_R32_SINT),
             gpu::Binding::texels(index.bucket_start, VK_FORMAT_R32_UINT),
             gpu::Binding::texels(index.bucket_triangles, VK_FORMAT_R32_UINT), step_memory},
            push_colour[c], indirect, kPassGroups256);
        recorder.barrier();
        if (c >= 1) mark();
      }
    }
    record_ms += record_watch.ms();
    Stopwatch submit_watch;
    recorder.submit();
    submit_ms += submit_watch.ms();
    if (profile && result.submissions == 0) {
      SamplingRelaxState first{};
      state.download(&first, sizeof(first));
      const std::size_t cycles = std::min<std::size_t>(stamps.size() / (kKernels + 1),
                                                       first.iterations > 1 ? first.iterations - 1 : 0);
      static const char* names[kKernels] = {"cell_area+density+means", "weights+stop", "relax colours 0, 1",
                                            "relax colour 2"};
      std::string line =
          "n=" + std::to_string(push.n) + ", mean of " + std::to_string(cycles) + " cycles" +
          (fused_finish ? (inline_cells ? " (finish fused, cells inline)" : " (finish fused)") : "") +
          ", ms:";
      double total = 0;
      for (uint32_t k = 0; k < kKernels && cycles > 0; ++k) {
        double sum = 0;
        for (std::size_t c = 0; c < cycles; ++c)
          sum += recorder.elapsed_ms(stamps[c * (kKernels + 1) + k], stamps[c * (kKernels + 1) + k + 1]);
        total += sum / double(cycles);
        line += std::string(" ") + names[k] + " " + std::to_string(sum / double(cycles));
      }
      line += " total " + std::to_string(total) + "; first locate (walk from the coarse level) " +
              std::to_string(recorder.elapsed_ms(first_locate_begin, first_locate_end)) + ", cycle 0 " +
              std::to_string(recorder.elapsed_ms(first_locate_end, first_cycle_end));
      std::fprintf(stderr, "meshwave: sampling profile: %s\n", line.c_str());
    }
    ++result.submissions;
    state.download(&read, sizeof(read));
    if (read.status != 0) break;
    recorder.reset();
  }
  const double loop_ms = level_watch.ms();
  uv.download(u.data(), u.size_bytes());
  log_w.download(log_weight.data(), log_weight.size_bytes());
  location_buffer.download(locations.data(), locations.size_bytes());
  result.iterations = read.iterations;
  result.status = read.status;
  result.error = read.error;
  result.first_error = read.first_error;
  result.max_step = read.iterations > 0 ? std::bit_cast<float>(read.max_step_bits) : 0.0f;
  if (profile)
    std::fprintf(stderr,
                 "meshwave: sampling profile: n=%u host ms: setup %.2f, recording %.2f, submit+wait %.2f "
                 "(%u submissions), read-back %.2f, level %.2f\n",
                 push.n, setup_ms, record_ms, submit_ms, result.submissions, level_watch.ms() - loop_ms,
                 level_watch.ms());
  return result;
}

}  // namespace meshwave::sampling
