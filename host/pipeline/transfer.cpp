#include "host/pipeline/transfer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/fourier/fourier_edit.h"
#include "host/mesh/topology.h"
#include "host/pipeline/option_names.h"
#include "host/synth/synthesize.h"
#include "host/wavelet/dwt.h"
#include "host/wavelet/signal.h"

namespace meshwave::pipeline {
namespace {

double diagonal(const std::vector<glm::dvec3>& points) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const glm::dvec3& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return points.empty() ? 0.0 : glm::length(hi - lo);
}

// h = IDWT of the `detail_levels` finest levels of the boundary-safe analysis
// of `samples` (every other coefficient and the boundary interpolant zeroed);
// with `plan`, also h' = the same with the plan's g_D on each coefficient
// (the transferred detail, paper §4: g_D (f_A - f_lowpass(A))), and with
// `change` the plan's own change of the signal, IDWT((g_M - 1) f).
struct HighParts {
  std::vector<glm::dvec3> high, filtered, change;
};
HighParts high_part(const std::vector<glm::dvec3>& samples, int n,
                    const wavelet::SignalTransformOptions& transform, int detail_levels, Backend backend,
                    const synth::SynthesisPlan* plan = nullptr, bool change = false) {
  wavelet::WaveletSignal signal = wavelet::analyse(samples, n, transform);
  HighParts out;
  if (change && plan && synth::changes_original(*plan)) {
    wavelet::WaveletSignal changed = signal;
    synth::synthesize_spectrum_cpu<double>(changed.coefficients, signal.coefficients, signal.coefficients,
                                           signal.coefficients, synth::original_change_plan(*plan));
    std::fill(changed.boundary_interpolant.begin(), changed.boundary_interpolant.end(), 0.0);
    out.change.resize(samples.size());
    wavelet::synthesise(out.change, changed, backend);
  }
  const int side = signal.side;              // the transformed grid (2N with the odd extension)
  const int coarse = side >> detail_levels;  // side of the block the finer levels surround
  const std::size_t plane = std::size_t(side) * side;
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < coarse; ++y)
      for (int x = 0; x < coarse; ++x) signal.coefficients[c * plane + std::size_t(y) * side + x] = 0.0;
  std::fill(signal.boundary_interpolant.begin(), signal.boundary_interpolant.end(), 0.0);
  out.high.resize(samples.size());
  wavelet::synthesise(out.high, signal, backend);
  if (plan && !plan->is_identity()) {
    synth::synthesize_deformation_cpu<double>(signal.coefficients, signal.coefficients, *plan);
    out.filtered.resize(samples.size());
    wavelet::synthesise(out.filtered, signal, backend);
  } else {
    out.filtered = out.high;
  }
  return out;
}

// Orthonormal frame (tangent along u, tangent along v, normal) of the grid
// surface `low` at sample (x, y), from central differences (one-sided at the
// border). False where the surface is degenerate there.
bool frame_at(const std::vector<glm::dvec3>& low, int n, int x, int y, glm::dvec3 frame[3]) {
  const auto at = [&](int i, int j) { return low[std::size_t(j) * n + i]; };
  const glm::dvec3 du = at(std::min(x + 1, n - 1), y) - at(std::max(x - 1, 0), y);
  const glm::dvec3 dv = at(x, std::min(y + 1, n - 1)) - at(x, std::max(y - 1, 0));
  const glm::dvec3 normal = glm::cross(du, dv);
  const double lu = glm::length(du), lv = glm::length(dv), ln = glm::length(normal);
  if (!(ln > 1e-12 * lu * lv) || !(lu > 0)) return false;
  frame[0] = du / lu;
  frame[2] = normal / ln;
  frame[1] = glm::cross(frame[2], frame[0]);
  return true;
}

}  // namespace

const char* to_string(DetailFrames frames) {
  return name_of<DetailFrames>(kDetailFramesNames, frames);
}

const char* to_string(DetailTransform transform) {
  return name_of<DetailTransform>(kDetailTransformNames, transform);
}

TransferResult transfer_details(const Mesh& base, const Mesh& detail, const TransferOptions& options,
                                StageTimes* times) {
  Stopwatch total, watch;
  TransferResult result;
  const int n = static_cast<int>(options.sampling.resolution);
  wavelet::SignalTransformOptions transform;
  transform.dwt.family = pipeline::parse_family(options.wavelet);
  transform.dwt.mode = wavelet::default_mode(transform.dwt.family);
  transform.dwt.levels = options.levels;
  transform.boundary = wavelet::BoundaryHandling::odd_extension;
  transform.backend = options.backend;
  if (n < 64 || n > 4096 || (n & (n - 1)) != 0)
    throw InputError("transfer: resolution " + std::to_string(n) + " is not a power of two in 64..4096");
  result.levels = wavelet::resolve_levels(n, transform.dwt);
  if (options.detail_levels < 1 || options.detail_levels > result.levels)
    throw InputError("transfer: detail_levels " + std::to_string(options.detail_levels) + " is outside 1.." +
                     std::to_string(result.levels) + " (the levels of an " + std::to_string(n) + "x" +
                     std::to_string(n) + " grid)");
  if (!std::isfinite(options.gain)) throw InputError("transfer: the gain must be a finite number");
  require_disc(topology(base), "the base mesh");
  require_disc(topology(detail), "the detail mesh");

  progress("transfer", "parameterizing the base (" + std::to_string(base.positions.size()) +
                           " vertices) and the detail (" + std::to_string(detail.positions.size()) +
                           " vertices)");
  result.base_param = param::parameterize(base, options.base);
  result.detail_param = param::parameterize(detail, options.detail);
  if (!options.landmarks.empty()) {
    std::vector<uint32_t> vertices;
    std::vector<glm::dvec2> targets;
    for (std::size_t k = 0; k < options.landmarks.size(); ++k) {
      const LandmarkPair& pair = options.landmarks[k];
      if (pair.detail_vertex >= detail.positions.size())
        throw InputError("landmark " + std::to_string(k) + ": detail vertex " +
                         std::to_string(pair.detail_vertex) + " of " +
                         std::to_string(detail.positions.size()));
      vertices.push_back(pair.base_vertex);
      targets.push_back(result.detail_param.uv[pair.detail_vertex]);
    }
    result.landmarks =
        warp_to_landmarks(result.base_param.uv, base, vertices, targets, options.landmark_warp);
    progress("transfer", "warped the base's map onto " + std::to_string(vertices.size()) +
                             " landmarks (largest move " + std::to_string(result.landmarks.largest_offset) +
                             " in uv)");
  }
  add_time(times, "parameterize", watch.ms());
  watch.reset();

  progress("transfer", std::string("sampling the base: ") + sampling::to_string(options.sampling.mode) +
                           ", N = " + std::to_string(n));
  const sampling::SamplingGrid grid =
      sampling::sample(sampling::SampledSurface{result.base_param.uv, base.positions, base.triangles},
                       options.sampling, options.backend);
  result.resolution = grid.resolution;
  result.sampling_mode = grid.mode;
  for (const std::string& w : grid.warnings) progress("transfer", "warning: " + w);
  add_time(times, "sample", watch.ms());
  watch.reset();

  // s_A: the detail mesh at R's uv, located in A's uv triangulation.
  const std::vector<sampling::Location> in_detail =
      sampling::locate(grid.uv, result.detail_param.uv, detail.triangles, options.backend);
  for (std::size_t i = 0; i < in_detail.size(); ++i)
    if (in_detail[i].triangle == UINT32_MAX)
      throw InputError("transfer: sample " + std::to_string(i) + " at uv (" + std::to_string(grid.uv[i].x) +
                       ", " + std::to_string(grid.uv[i].y) +
                       ") lies in no triangle of the detail mesh's parameterization");
  const std::vector<glm::dvec3> detail_samples =
      sampling::gather(in_detail, detail.triangles, detail.positions);
  const std::vector<glm::uvec3> grid_triangles = grid.triangles();
  const std::vector<sampling::Location> vertices_in_grid =
      sampling::locate(result.base_param.uv, grid.uv, grid_triangles, options.backend);
  for (std::size_t v = 0; v < vertices_in_grid.size(); ++v)
    if (vertices_in_grid[v].triangle == UINT32_MAX)
      throw InputError("transfer: base vertex " + std::to_string(v) + " lies in no triangle of the grid");
  add_time(times, "locate", watch.ms());
  watch.reset();

  progress("transfer", "analysing both (" + options.wavelet + ", " + std::to_string(options.detail_levels) +
                           " of " + std::to_string(result.levels) + " levels are detail)");
  // The filter over the transformed grid (paper §4: the edit's synthesizer,
  // g_M on BASE, g_D on DETAIL's detail); region masks take the uv of the
  // sample they mirror in the odd extension's band.
  const int side = wavelet::transform_side(transform.boundary, n);
  const std::vector<glm::dvec2> side_uv =
      side == n ? grid.uv : wavelet::extend_evenly<glm::dvec2>(grid.uv, n);
  const synth::RegionGeometry geometry{static_cast<uint32_t>(side), side_uv, {}, {}};
  synth::SynthesisOptions synthesis;
  synthesis.wavelet = options.wavelet;
  const synth::SynthesisPlan plan = synth::plan_synthesis(
      options.filter, synth::SpectrumLayout::planar(uint32_t(side), uint32_t(result.levels)), geometry,
      synthesis);
  if (!plan.separate.empty())
    throw InputError("transfer: " + plan.separate.front().label + " names the wavelet " +
                     plan.separate.front().wavelet +
                     "; a region in another wavelet is not supported by transfer (use --wavelet)");
  const bool fourier_bands = options.transform == DetailTransform::fourier;
  if (fourier_bands && plan.region_count() > 0)
    throw InputError(
        "transfer: a filter with regions has no Fourier counterpart (a DFT bin has no position)");
  fourier::FourierEditOptions fourier_options;
  fourier_options.backend = options.backend;
  fourier_options.boundary = transform.boundary;
  const synth::BandGains ones = synth::BandGains::ones(uint32_t(result.levels));
  HighParts detail_parts;
  if (fourier_bands) {
    detail_parts.high =
        fourier::fourier_detail(detail_samples, n, ones, options.detail_levels, fourier_options);
    detail_parts.filtered = plan.is_identity()
                                ? detail_parts.high
                                : fourier::fourier_detail(detail_samples, n, plan.tables.at(0),
                                                          options.detail_levels, fourier_options);
  } else {
    detail_parts = high_part(detail_samples, n, transform, options.detail_levels, options.backend, &plan);
  }
  const std::vector<glm::dvec3>& detail_high = detail_parts.high;
  const std::vector<glm::dvec3>& detail_transferred = detail_parts.filtered;
  const bool framed = options.frames != DetailFrames::world;
  HighParts base_parts;
  if (options.replace || framed || synth::changes_original(plan)) {
    if (fourier_bands) {  // B's change by g_M stays a wavelet one (docs/TRANSFER.md)
      if (synth::changes_original(plan))
        base_parts.change =
            high_part(grid.positions, n, transform, options.detail_levels, options.backend, &plan, true)
                .change;
      base_parts.high =
          fourier::fourier_detail(grid.positions, n, ones, options.detail_levels, fourier_options);
    } else {
      base_parts =
          high_part(grid.positions, n, transform, options.detail_levels, options.backend, &plan, true);
    }
  }
  const std::vector<glm::dvec3>& base_high = base_parts.high;
  add_time(times, "analyse", watch.ms());
  watch.reset();

  result.scale = 1.0;
  if (options.match_scale) {
    const double from = diagonal(detail.positions), to = diagonal(base.positions);
    if (from > 0 && to > 0) result.scale = to / from;
  }
  const double factor = options.gain * result.scale;
  std::vector<glm::dvec3> displacement(grid.positions.size());
  std::vector<glm::dvec3> base_low, detail_low;
  if (framed) {
    base_low.resize(displacement.size());
    detail_low.resize(displacement.size());
    for (std::size_t i = 0; i < displacement.size(); ++i) {
      base_low[i] = grid.positions[i] - base_high[i];
      detail_low[i] = detail_samples[i] - detail_high[i];
    }
  }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = std::size_t(y) * n + x;
      glm::dvec3 moved = detail_transferred[i];
      glm::dvec3 from[3], to[3];
      if (framed && frame_at(detail_low, n, x, y, from) && frame_at(base_low, n, x, y, to)) {
        const glm::dvec3 in_frame(glm::dot(moved, from[0]), glm::dot(moved, from[1]),
                                  glm::dot(moved, from[2]));
        moved = options.frames == DetailFrames::normal
                    ? in_frame.z * to[2]
                    : in_frame.x * to[0] + in_frame.y * to[1] + in_frame.z * to[2];
      } else if (options.frames == DetailFrames::normal) {
        moved = glm::dvec3(0.0);  // a degenerate lowpass: no normal to carry the detail along
      }
      glm::dvec3 removed(0.0);  // replace: B's own detail, the part the frames carry
      if (options.replace) {
        removed = base_high[i];
        if (options.frames == DetailFrames::normal)
          removed = frame_at(base_low, n, x, y, to) ? glm::dot(removed, to[2]) * to[2] : glm::dvec3(0.0);
      }
      displacement[i] = factor * moved - removed;
      if (!base_parts.change.empty()) displacement[i] += base_parts.change[i];  // (g_M - 1) f_B
    }
  add_time(times, "combine", watch.ms());
  watch.reset();

  const std::vector<glm::dvec3> vertex_displacement =
      sampling::gather(vertices_in_grid, grid_triangles, displacement);
  result.positions.resize(base.positions.size());
  for (std::size_t v = 0; v < base.positions.size(); ++v)
    result.positions[v] = base.positions[v] + vertex_displacement[v];
  if (options.fold_repair.enabled)
    result.fold_repair =
        repair_folds(result.positions, base.positions, base, vertex_adjacency(base), options.fold_repair);
  for (std::size_t v = 0; v < base.positions.size(); ++v)
    result.max_displacement =
        std::max(result.max_displacement, glm::length(result.positions[v] - base.positions[v]));
  add_time(times, "displace", watch.ms());
  add_time(times, "total", total.ms());
  return result;
}

}  // namespace meshwave::pipeline
