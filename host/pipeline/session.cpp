#include "host/pipeline/session.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <limits>
#include <numbers>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/mesh/vertex_rotations.h"
#include "host/pipeline/deformation_gather.h"
#include "host/pipeline/inverse_sampling.h"
#include "host/pipeline/mesh_session.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/prepare_cache.h"
#include "host/sampling/locate.h"
#include "host/synth/stationary.h"
#include "host/wavelet/dwt_gpu.h"

namespace meshwave::pipeline {

struct EditSession::Spectra {
  wavelet::SignalTransformOptions transform;  // family, mode, levels (resolved), boundary
  wavelet::WaveletSignal original;            // f_M (+ its Coons patch), double: the offset's input
  synth::SpectrumLayout layout;
  // GPU edits: the transform's resident state and the spectrum of the residual.
  std::unique_ptr<wavelet::Dwt2Gpu> dwt;
  gpu::Buffer coefficients;
};

// One synthesis slot on the GPU: the base plan (slot 0) or a separate region.
struct GpuSlot {
  std::string wavelet;
  std::unique_ptr<synth::GpuSynthesizer> synthesizer;
  gpu::Buffer synthesized;  // g_D (.) f
  gpu::Buffer inverse;      // IDWT of it
  gpu::Buffer mask;         // separate regions: the sample mask of the blend
};

struct EditSession::GpuState {
  gpu::Context* context = nullptr;
  gpu::Buffer gather_vertices, gather_weights;  // GatherTable of samples_in_proxy_ over P_i
  gpu::Buffer vertex_locations;                 // vertices_in_grid_
  gpu::Buffer proxy_delta;                      // D: one vec4 per proxy vertex
  gpu::Buffer delta;                            // gather(D) at the samples: planar 3 N^2
  gpu::Buffer residual;                         // planar 3 side^2: E(delta), or delta - C(delta)
  gpu::Buffer patch;                            // planar 3 N^2: B(delta) or C(delta) (gain 1)
  gpu::Buffer blended;                          // ping-pong partner of slot 0's inverse for the region blends
  gpu::Buffer vertex_displacement;              // 3 floats per original vertex
  std::vector<GpuSlot> slots;
  uint64_t filter_generation = ~0ull;  // the filter the slots and the offset were made for
  std::unique_ptr<gpu::CommandRecorder> recorder;
  std::vector<glm::vec4> staging_delta;
  std::vector<float> staging_displacement;
};

const char* to_string(EditFrames frames) {
  return name_of<EditFrames>(kEditFramesNames, frames);
}

const char* to_string(FilterTransform transform) {
  return name_of<FilterTransform>(kFilterTransformNames, transform);
}

struct EditSession::CpuState {
  std::vector<glm::dvec3> proxy_delta;
  std::vector<double> planar_delta;                         // planar 3 N^2
  std::vector<double> residual;                             // planar 3 side^2: what is transformed
  std::vector<double> patch;                                // planar 3 N^2: B or C (empty: none)
  std::map<std::string, std::vector<double>> coefficients;  // per wavelet: DWT of the residual
  std::vector<std::vector<double>> synthesized, inverse;    // per slot
  std::vector<double> vertex_displacement;                  // 3 per vertex
};

EditSession::EditSession(const Mesh& mesh, const SessionOptions& options) : mesh_(mesh), options_(options) {
  Stopwatch watch;
  param_ = param::parameterize(mesh_, options_.param);
  prepare_timings_.parameterize = watch.ms();
  progress("prepare", "parameterized " + std::to_string(mesh_.positions.size()) + " vertices");
  watch.reset();
  proxy_ = proxy::build_proxy(mesh_, param_, options_.proxy);
  prepare_timings_.proxy = watch.ms();
  progress("prepare", "proxy of " + std::to_string(proxy_.mesh.positions.size()) + " vertices");
  prepare();
  prepare_timings_.total += prepare_timings_.parameterize + prepare_timings_.proxy;
}

EditSession::EditSession(const Mesh& mesh, param::Parameterization param, proxy::Proxy proxy,
                         const SessionOptions& options)
    : mesh_(mesh), param_(std::move(param)), proxy_(std::move(proxy)), options_(options) {
  if (param_.uv.size() != mesh_.positions.size())
    throw InputError("edit session: the parameterization has " + std::to_string(param_.uv.size()) +
                     " uvs, the mesh " + std::to_string(mesh_.positions.size()) + " vertices");
  if (proxy_.uv.size() != proxy_.mesh.positions.size() || proxy_.mesh.triangles.empty())
    throw InputError("edit session: the proxy is inconsistent (" + std::to_string(proxy_.uv.size()) +
                     " uvs, " + std::to_string(proxy_.mesh.positions.size()) + " vertices)");
  prepare();
}

EditSession::~EditSession() = default;

wavelet::SignalTransformOptions EditSession::transform_options(const std::string& name) const {
  wavelet::SignalTransformOptions t;
  t.dwt.family = pipeline::parse_family(name);
  t.dwt.mode = wavelet::default_mode(t.dwt.family);
  t.dwt.levels = options_.levels;
  t.boundary = options_.boundary;
  t.backend = Backend::cpu;  // f_M in double: the offset IDWT((g_M - 1) f_M) is computed once per filter
  return t;
}

void EditSession::prepare() {
  Stopwatch total;
  options_.filter_transform = usable_filter_transform(options_);
  edit_backend_ = options_.backend;
  base_wavelet_ = options_.wavelet.empty() ? std::string(synth::kDefaultWavelet) : options_.wavelet;
  transform_options(base_wavelet_);  // reject an unknown family before the long work
  const Backend backend = options_.backend;
  Stopwatch watch;
  trace("session: copied the part");
  sampling::SampledSurface surface{param_.uv, mesh_.positions, mesh_.triangles};
  if (options_.grid && options_.grid->key == sampling::grid_key(options_.sampling, backend)) {
    grid_ = sampling::grid_from_samples(surface, *options_.grid, options_.sampling, backend);
    grid_reused_ = true;
  } else {
    grid_ = sampling::sample(surface, options_.sampling, backend);
  }
  prepare_timings_.sampling = watch.ms();
  trace("session: grid");
  for (const auto& w : grid_.warnings) progress("prepare", "sampling: " + w);
  progress("prepare", std::string(grid_reused_ ? "read the kept " : "sampled ") +
                          std::to_string(grid_.resolution) + "x" + std::to_string(grid_.resolution) +
                          " grid (" + sampling::to_string(grid_.mode) + ")");
  watch.reset();
  samples_in_proxy_ = sampling::locate(grid_.uv, proxy_.uv, proxy_.mesh.triangles, backend);
  trace("session: located the samples in the proxy");
  for (std::size_t i = 0; i < samples_in_proxy_.size(); ++i)
    if (samples_in_proxy_[i].triangle == sampling::kNoTriangle)
      throw Error("edit session: sample " + std::to_string(i) + " was not located in the proxy");
  const std::size_t grid_triangles = 2 * std::size_t(grid_.resolution - 1) * (grid_.resolution - 1);
  if (grid_reused_ && sampling::kept_locations_fit(options_.grid->vertices, param_.uv.size(), grid_triangles,
                                                   "vertex", false)) {
    // Kept with the grid (the prepare cache): checked, not located again.
    vertices_in_grid_ = options_.grid->vertices;
  } else {
    vertices_in_grid_ = sampling::locate(param_.uv, grid_.uv, grid_.triangles(), backend);
  }
  for (std::size_t i = 0; i < vertices_in_grid_.size(); ++i)
    if (vertices_in_grid_[i].triangle == sampling::kNoTriangle)
      throw Error("edit session: vertex " + std::to_string(i) + " was not located in the sampling grid");
  prepare_timings_.locate = watch.ms();
  trace("session: vertices in the grid");
  watch.reset();
  side_ = wavelet::transform_side(options_.boundary, static_cast<int>(grid_.resolution));
  side_uv_ = side_ == static_cast<int>(grid_.resolution)
                 ? grid_.uv
                 : wavelet::extend_evenly<glm::dvec2>(grid_.uv, static_cast<int>(grid_.resolution));
  spectra(base_wavelet_);
  prepare_timings_.analyse = watch.ms();
  trace("session: analysed");
  set_filter(synth::preset_filter(synth::kDefaultFilter));
  trace("session: filter set");
  prepare_timings_.total = total.ms();
}

EditSession::Spectra& EditSession::spectra(const std::string& name) {
  auto& slot = spectra_[name];
  if (!slot) {
    auto s = std::make_unique<Spectra>();
    s->transform = transform_options(name);
    s->original = wavelet::analyse(grid_.positions, static_cast<int>(grid_.resolution), s->transform);
    s->transform.dwt.levels = s->original.levels;
    s->layout = synth::SpectrumLayout::planar(static_cast<uint32_t>(side_),
                                              static_cast<uint32_t>(s->original.levels));
    slot = std::move(s);
  }
  return *slot;
}

const synth::SynthesisPlan& EditSession::slot_plan(std::size_t slot) const {
  return slot == 0 ? plan_ : separate_plans_.at(slot - 1);
}

void EditSession::set_filter(const synth::Filter& filter) {
  const Spectra& base = spectra(base_wavelet_);
  synth::SynthesisOptions options;
  options.wavelet = base_wavelet_;
  // Masks over the transformed grid: the band of the odd extension takes the
  // uv of the sample it mirrors.
  const synth::RegionGeometry geometry{static_cast<uint32_t>(side_), side_uv_, proxy_.uv,
                                       proxy_.mesh.triangles};
  synth::SynthesisPlan plan = synth::plan_synthesis(filter, base.layout, geometry, options);
  std::vector<synth::SynthesisPlan> separate;
  for (const auto& s : plan.separate) {
    const Spectra& other = spectra(s.wavelet);  // throws on an unknown family, naming the choices
    separate.push_back(synth::uniform_plan(s.gains, other.layout, s.wavelet));
  }
  filter_ = filter;
  plan_ = std::move(plan);
  separate_plans_ = std::move(separate);
  ++filter_generation_;
  compute_offset();
}

int EditSession::coarsest_changed_level(const synth::SynthesisPlan& plan) const {
  int coarsest = 0;
  for (const synth::BandGains& table : plan.tables)
    for (uint32_t level = 1; level <= table.levels; ++level)
      for (uint32_t band = 0; band < synth::kSubbandCount; ++band)
        for (uint32_t c = 0; c < synth::kChannelCount; ++c)
          if (table.original[synth::BandGains::index(level, static_cast<synth::Subband>(band), c)] != 1.0f)
            coarsest = std::max(coarsest, static_cast<int>(level));
  return coarsest;
}

int EditSession::filter_shift_count(const synth::SynthesisPlan& plan, int coarsest_level) const {
  // Only on the periodic odd extension, and only without per-coefficient
  // regions (their masks are laid on the unshifted coefficients).
  if (options_.boundary != wavelet::BoundaryHandling::odd_extension || plan.region_count() > 0) return 1;
  if (coarsest_level <= 0 || coarsest_level >= 31) return 1;
  return std::clamp(options_.filter_shifts, 1, 1 << coarsest_level);
}

void EditSession::compute_offset() {
  offset_.clear();
  vertex_offset_.clear();  // a filter that keeps f_M leaves no offset of the one before
  tangent_guarded_ = 0;
  bool changes = false;
  for (std::size_t slot = 0; slot < slot_count(); ++slot) changes |= synth::changes_original(slot_plan(slot));
  if (!changes) return;
  const std::size_t count = 3 * std::size_t(side_) * side_;
  const int n = static_cast<int>(grid_.resolution);
  if (options_.boundary == wavelet::BoundaryHandling::odd_extension && extended_original_.empty()) {
    std::vector<double> patch(3 * std::size_t(n) * n);
    extended_original_.resize(count);
    wavelet::odd_extension_cpu(extended_original_, patch, wavelet::to_planar(grid_.positions), n);
  }
  // change: the decimated path's coefficients; slot_offset: a separate region's result.
  std::vector<double> change, slot_offset, offset(count);
  auto slot_change = [&](std::size_t slot, std::vector<double>& out) {
    const synth::SynthesisPlan& plan = slot_plan(slot);
    if (!synth::changes_original(plan)) {
      std::fill(out.begin(), out.end(), 0.0);
      return;
    }
    // The stationary transform: the base slot (and its coefficient-domain
    // regions) on the periodic extension; a region in another family keeps
    // that family's DWT.
    if (slot == 0 && options_.filter_transform == FilterTransform::stationary &&
        !extended_original_.empty()) {
      synth::stationary_change_cpu(out, extended_original_, plan);
      return;
    }
    const Spectra& s = spectra(plan.wavelet);
    const synth::SynthesisPlan change_plan = synth::original_change_plan(plan);
    change.resize(count);
    const int coarsest = coarsest_changed_level(plan);
    const int shifts = filter_shift_count(plan, coarsest);
    const std::vector<double>& f = s.original.coefficients;  // DWT of the unshifted extension
    if (shifts <= 1) {
      synth::synthesize_spectrum_cpu<double>(change, f, f, f, change_plan);
      wavelet::dwt2_inverse_cpu(out, change, side_, s.transform.dwt);
      return;
    }
    // Cycle spinning (Coifman and Donoho 1995): the decimated transform is
    // not shift invariant, so a filter that zeroes the details of level K
    // rounds a crease differently wherever it crosses the 2^K blocks, and an
    // oblique crease comes out lumpy with period 2^K (mushroom.off's rim).
    // The extended signal is periodic, so it is filtered under `shifts` x
    // `shifts` circular shifts spread over one 2^K block and the results,
    // shifted back, are averaged.
    const int block = 1 << coarsest, stride = std::max(1, block / shifts);
    std::vector<double> rolled(count), spectrum(count), filtered(count);
    std::fill(out.begin(), out.end(), 0.0);
    const std::size_t m = std::size_t(side_);
    for (int sy = 0; sy < shifts; ++sy)
      for (int sx = 0; sx < shifts; ++sx) {
        const std::size_t dx = std::size_t(sx * stride) % m, dy = std::size_t(sy * stride) % m;
        if (dx == 0 && dy == 0) {
          spectrum = f;  // the unshifted spectrum is f_M itself
        } else {
          for (std::size_t c = 0; c < 3; ++c)
            for (std::size_t y = 0; y < m; ++y)
              for (std::size_t x = 0; x < m; ++x)
                rolled[c * m * m + ((y + dy) % m) * m + (x + dx) % m] =
                    extended_original_[c * m * m + y * m + x];
          wavelet::dwt2_forward_cpu(spectrum, rolled, side_, s.transform.dwt);
        }
        synth::synthesize_spectrum_cpu<double>(change, spectrum, spectrum, spectrum, change_plan);
        wavelet::dwt2_inverse_cpu(filtered, change, side_, s.transform.dwt);
        for (std::size_t c = 0; c < 3; ++c)
          for (std::size_t y = 0; y < m; ++y)
            for (std::size_t x = 0; x < m; ++x)
              out[c * m * m + y * m + x] += filtered[c * m * m + ((y + dy) % m) * m + (x + dx) % m];
      }
    const double scale = 1.0 / double(shifts * shifts);
    for (double& v : out) v *= scale;
  };
  slot_change(0, offset);
  if (!plan_.separate.empty()) slot_offset.resize(count);
  for (std::size_t k = 0; k < plan_.separate.size(); ++k) {
    slot_change(k + 1, slot_offset);
    synth::blend_signals_cpu<double>(offset, offset, slot_offset, plan_.separate[k].sample_mask,
                                     plan_.layout);
  }
  offset_.resize(3 * std::size_t(n) * n);
  wavelet::restrict_to_grid(offset_, offset, n, side_);
  compute_vertex_offset(offset);
}

// The filter's change of M, d = offset_, varies on the grid's scale (a
// smooth-details filter rounds every crease within 2^K samples). Reading d
// at each vertex alone aliases where the mesh is coarser than the grid: on
// mushroom.off (N = 256, mesh edges 4 grid cells long in uv), a crease
// vertex moved 0.018 while its neighbours moved 0.003, and smooth-details=3
// raised the roughness 5.8x. So each vertex takes d's lumped L2 projection
// onto the mesh's hat functions, sum_t int_t phi_v d dA / sum_t int_t phi_v
// dA over its incident triangles t.
//
// The integrals are a quadrature, not a sum over the grid samples that fall
// in the star: each triangle is cut into m x m equal sub-triangles (m its
// longest edge in grid cells, at least 1) and d is read at their centroids
// through its Catmull-Rom (bicubic, C1) interpolant in the grid's index
// space, on the extended signal so that the border has neighbours. Summing
// the samples that happen to fall in a star gave a weight that jumps with
// each sample entering or leaving it: on a cap whose rim rings are 5e-3
// apart and 2.5e-2 long, with samples 7e-3 apart (tools/make_test_surfaces.py
// graded_rim.off, smooth-details=3, N = 256), every other ring moved
// further, and the curvature energy rose x1.60 (docs/FILTERS.md). A constant
// d is kept exactly; a vertex whose triangles are all degenerate takes the
// point value, and so does a border vertex (below).
void EditSession::compute_vertex_offset(std::span<const double> extended) {
  vertex_offset_.clear();
  if (offset_.empty()) return;
  const std::size_t vertices = mesh_.positions.size(), n = grid_.resolution;
  const std::size_t side = std::size_t(side_), extended_plane = side * side, origin = (side - n) / 2;
  const std::vector<glm::dvec2> unit = vertex_grid_coordinates();
  std::vector<glm::dvec2> at(vertices);
  for (std::size_t v = 0; v < vertices; ++v) at[v] = unit[v] * double(n - 1) + glm::dvec2(double(origin));
  const long long last = static_cast<long long>(side) - 1;
  auto catmull_rom = [](double t, double w[4]) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
  };
  auto value_at = [&](glm::dvec2 p) {
    const double fx = std::floor(p.x), fy = std::floor(p.y);
    double wx[4], wy[4];
    catmull_rom(p.x - fx, wx);
    catmull_rom(p.y - fy, wy);
    glm::dvec3 value(0.0);
    for (int j = 0; j < 4; ++j) {
      const std::size_t row = std::size_t(std::clamp(static_cast<long long>(fy) - 1 + j, 0ll, last));
      for (int i = 0; i < 4; ++i) {
        const std::size_t column = std::size_t(std::clamp(static_cast<long long>(fx) - 1 + i, 0ll, last));
        const std::size_t k = row * side + column;
        value += wx[i] * wy[j] *
                 glm::dvec3(extended[k], extended[extended_plane + k], extended[2 * extended_plane + k]);
      }
    }
    return value;
  };
  // Per vertex, the weighted moments of the quadrature points of its star
  // about the vertex's own place g_v (weights phi_v dA, offsets in grid
  // cells): the value is the intercept of the weighted least-squares plane
  // d(g) ~ a + B (g - g_v), so that a star lopsided toward one side (a vertex
  // between rings 7x apart) reads d at the vertex and not at its star's
  // centroid. Computed per triangle in parallel over chunks, then summed per
  // vertex in triangle order (the same result for any thread count).
  struct Moments {
    double s = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    glm::dvec3 r{0.0}, rx{0.0}, ry{0.0};
    void add(double w, glm::dvec2 o, const glm::dvec3& d) {
      s += w, sx += w * o.x, sy += w * o.y, sxx += w * o.x * o.x, sxy += w * o.x * o.y, syy += w * o.y * o.y;
      r += w * d, rx += (w * o.x) * d, ry += (w * o.y) * d;
    }
    void add(const Moments& m) {
      s += m.s, sx += m.sx, sy += m.sy, sxx += m.sxx, sxy += m.sxy, syy += m.syy;
      r += m.r, rx += m.rx, ry += m.ry;
    }
  };
  const std::size_t triangles = mesh_.triangles.size(), chunk = 1 << 16;
  std::vector<Moments> per_vertex(vertices), corner(3 * std::min(chunk, triangles));
  double surface = 0;
  for (std::size_t first = 0; first < triangles; first += chunk) {
    const std::size_t count = std::min(chunk, triangles - first);
    std::fill(corner.begin(), corner.begin() + 3 * count, Moments{});
    parallel_for(
        count,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i) {
            const glm::uvec3 t = mesh_.triangles[first + i];
            const double area = 0.5 * glm::length(glm::cross(mesh_.positions[t.y] - mesh_.positions[t.x],
                                                             mesh_.positions[t.z] - mesh_.positions[t.x]));
            if (!(area > 0)) continue;
            const glm::dvec2 g0 = at[t.x], e1 = at[t.y] - g0, e2 = at[t.z] - g0;
            const double longest = std::max({glm::length(e1), glm::length(e2), glm::length(e2 - e1)});
            const int m = static_cast<int>(std::clamp(std::ceil(longest), 1.0, 64.0));
            const double w = area / double(m * m);
            auto add = [&](double u, double v) {  // a sub-triangle's centroid, at g0 + u e1 + v e2
              const glm::dvec2 g = g0 + u * e1 + v * e2;
              const glm::dvec3 d = value_at(g);
              const double b[3] = {1.0 - u - v, u, v};
              for (int k = 0; k < 3; ++k) corner[3 * i + k].add(w * b[k], g - at[t[k]], d);
            };
            for (int p = 0; p < m; ++p)
              for (int q = 0; p + q < m; ++q) {
                add((p + 1.0 / 3.0) / m, (q + 1.0 / 3.0) / m);
                if (p + q + 1 < m) add((p + 2.0 / 3.0) / m, (q + 2.0 / 3.0) / m);
              }
          }
        },
        256);
    // Each thread adds the corners of its own range of vertices, in triangle order.
    parallel_for(
        vertices,
        [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = 0; i < count; ++i)
            for (int k = 0; k < 3; ++k) {
              const uint32_t v = mesh_.triangles[first + i][k];
              if (v >= begin && v < end) per_vertex[v].add(corner[3 * i + k]);
            }
        },
        1 << 16);
    for (std::size_t i = 0; i < 3 * count; ++i) surface += corner[i].s;
  }
  // The vertex's own point value joins with the weight of one grid sample's
  // share of the surface (where the mesh is finer than the grid it leads;
  // where coarser, the star does).
  const double sample_share = surface / double((n - 1) * (n - 1));
  if (adjacency_.offsets.empty()) adjacency_ = vertex_adjacency(mesh_);
  vertex_offset_.resize(vertices);
  parallel_for(
      vertices,
      [&](std::size_t first_vertex, std::size_t end_vertex) {
        for (std::size_t v = first_vertex; v < end_vertex; ++v) {
          Moments m = per_vertex[v];
          m.add(sample_share, glm::dvec2(0.0), value_at(at[v]));
          // The first row of the inverse of the 3 x 3 normal matrix (a tiny ridge on
          // the slopes); a star too thin for a plane takes the weighted mean.
          const double ridge = 1e-9 * m.s;
          const double A = m.s, B = m.sx, C = m.sy, D = m.sxx + ridge, E = m.sxy, G = m.syy + ridge;
          const double c0 = D * G - E * E, c1 = -(B * G - C * E), c2 = B * E - C * D;
          const double det = A * c0 + B * c1 + C * c2;
          if (!adjacency_.on_boundary[v]) {
            vertex_offset_[v] =
                det > 1e-10 * A * D * G ? (c0 * m.r + c1 * m.rx + c2 * m.ry) / det : m.r / m.s;
            continue;
          }
          // A border vertex has half a star: a plane would extrapolate across the
          // border, so only the slope along its side of the square is fitted (the
          // mean at a corner).
          const double lo = double(origin), hi = double(origin + n - 1), tolerance = 1e-6;
          const bool on_x = std::abs(at[v].x - lo) < tolerance || std::abs(at[v].x - hi) < tolerance;
          const bool on_y = std::abs(at[v].y - lo) < tolerance || std::abs(at[v].y - hi) < tolerance;
          if (on_x != on_y) {
            const double st = on_x ? m.sy : m.sx, stt = (on_x ? m.syy : m.sxx) + ridge;
            const glm::dvec3 rt = on_x ? m.ry : m.rx;
            const double det1 = m.s * stt - st * st;
            vertex_offset_[v] = det1 > 1e-10 * m.s * stt ? (stt * m.r - st * rt) / det1 : m.r / m.s;
          } else {
            vertex_offset_[v] = m.r / m.s;
          }
        }
      },
      1 << 14);
  apply_tangent_guard(at, origin);
}

// The tangent guard. The filter's change d of a vertex has a part along the
// surface and a part along its normal. Where the mesh resolves what the grid
// carries, the tangential part belongs to the smoothing (rounding a crease
// spreads the vertices of its flanks apart: on mushroom.off's rim, keeping
// only the normal part everywhere raised smooth-details=3's roughness
// x0.971 -> x0.979). At the square's corners and sides it does not, and only
// the normal part is kept there: where the surface's border is smooth, the
// map turns a quarter in uv at a corner and half a turn on the surface, and a
// positive lowpass, which does not reproduce quadratics, slides the samples
// along the surface (a spherical cap of 1.2 rad, N = 256, smooth-details=3:
// 4.8e-3 along the surface against 5e-4 along the normal at a corner
// vertex); along the sides less (a hemisphere: 7e-4 x diagonal).
// Opt-in (fine_edge_cells > 0): also where the mesh is finer than the grid,
// whose tangential field shears the small triangles (mannequin-devil, K = 3:
// 0.093 % of the faces folded, 0.042 % with it) but where a cut closed mesh
// is squeezed it kicks single vertices out of their neighbours' plane
// (bunny00.off, K = 3: roughness x1.04 -> x1.18).
// The normal is that of the filtered surface M + d at the vertex (the
// input's normal turns with every wrinkle: on a wrinkled sheet it took part
// of the smoothing away). Each weight falls to the whole change over as far
// again (docs/FILTERS.md "The tangent guard").
void EditSession::apply_tangent_guard(std::span<const glm::dvec2> at, std::size_t origin) {
  tangent_guarded_ = 0;
  const TangentGuardOptions& guard = options_.tangent_guard;
  // The decimated transform reproduces quadratics; it keeps the filters as they
  // were (prepare() left the usable transform in options_).
  if (!guard.enabled || vertex_offset_.empty() || options_.filter_transform != FilterTransform::stationary)
    return;
  int coarsest = 0;
  for (std::size_t slot = 0; slot < slot_count(); ++slot)
    coarsest = std::max(coarsest, coarsest_changed_level(slot_plan(slot)));
  if (coarsest <= 0) return;
  // Each reach in grid samples, at most an eighth of the grid (at N = 64 and
  // K = 3, 3 x 2^K would reach past the square's centre).
  const double n = double(grid_.resolution), lo = double(origin), hi = double(origin) + n - 1;
  const double block = double(1 << std::min(coarsest, 20)), most = n / 8;
  const double corner_reach = std::min(guard.corner_reach * block, most);
  const double side_reach = std::min(guard.side_reach * block, most);
  const std::size_t vertices = vertex_offset_.size();
  // 1 up to `reach`, a cos^2 fall to 0 at twice it.
  auto falloff = [](double distance, double reach) {
    if (!(reach > 0)) return 0.0;
    const double r = distance / reach;
    if (r >= 2) return 0.0;
    const double c = r <= 1 ? 1.0 : std::cos(0.5 * std::numbers::pi * (r - 1));
    return c * c;
  };
  assert(adjacency_.offsets.size() == vertices + 1);  // built by compute_vertex_offset
  std::vector<double> weight(vertices, 0.0);
  parallel_for(
      vertices,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
          const double dx = std::min(std::abs(at[v].x - lo), std::abs(at[v].x - hi));
          const double dy = std::min(std::abs(at[v].y - lo), std::abs(at[v].y - hi));
          double w = std::max(falloff(std::sqrt(dx * dx + dy * dy), corner_reach),
                              falloff(std::min(dx, dy), side_reach));
          const uint32_t first = adjacency_.offsets[v], last = adjacency_.offsets[v + 1];
          if (guard.fine_edge_cells > 0 && last > first) {
            double length = 0;
            for (uint32_t k = first; k < last; ++k)
              length += glm::length(at[adjacency_.neighbours[k]] - at[v]);
            length /= double(last - first);
            w = std::max(w, falloff(length, guard.fine_edge_cells));
          }
          weight[v] = w;
        }
      },
      1 << 14);
  // Area-weighted normals of M + d, summed in triangle order (the same for
  // every thread count), only where a weight is set.
  std::vector<glm::dvec3> normal(vertices, glm::dvec3(0.0));
  for (const glm::uvec3& t : mesh_.triangles) {
    if (weight[t.x] == 0 && weight[t.y] == 0 && weight[t.z] == 0) continue;
    const glm::dvec3 p0 = mesh_.positions[t.x] + vertex_offset_[t.x];
    const glm::dvec3 a = glm::cross(mesh_.positions[t.y] + vertex_offset_[t.y] - p0,
                                    mesh_.positions[t.z] + vertex_offset_[t.z] - p0);
    normal[t.x] += a, normal[t.y] += a, normal[t.z] += a;
  }
  std::size_t guarded = 0;
  for (std::size_t v = 0; v < vertices; ++v) {
    const double length = glm::length(normal[v]);
    if (weight[v] == 0 || !(length > 0)) continue;
    const glm::dvec3 unit = normal[v] / length, d = vertex_offset_[v];
    vertex_offset_[v] = d - weight[v] * (d - glm::dot(d, unit) * unit);
    ++guarded;
  }
  tangent_guarded_ = guarded;
}

std::vector<glm::dvec3> EditSession::edit(std::span<const glm::dvec3> proxy_positions,
                                          const synth::Filter& filter) {
  set_filter(filter);
  return edit(proxy_positions);
}

std::vector<glm::dvec3> EditSession::edit(std::span<const glm::dvec3> proxy_positions) {
  if (proxy_positions.size() != proxy_.mesh.positions.size())
    throw InputError("edit: " + std::to_string(proxy_positions.size()) + " proxy positions for a proxy of " +
                     std::to_string(proxy_.mesh.positions.size()) + " vertices");
  for (std::size_t i = 0; i < proxy_positions.size(); ++i)
    if (!std::isfinite(proxy_positions[i].x) || !std::isfinite(proxy_positions[i].y) ||
        !std::isfinite(proxy_positions[i].z))
      throw InputError("edit: proxy vertex " + std::to_string(i) + " has a non-finite position");
  timings_ = {};
  Stopwatch total;
  if (!cpu_) cpu_ = std::make_unique<CpuState>();
  std::vector<glm::dvec3>& delta = cpu_->proxy_delta;
  delta.resize(proxy_positions.size());
  for (std::size_t i = 0; i < delta.size(); ++i) delta[i] = proxy_positions[i] - proxy_.mesh.positions[i];
  std::vector<glm::dvec3> positions(mesh_.positions.size());
  if (edit_backend_ == Backend::gpu)
    edit_gpu(delta, positions);
  else
    edit_cpu(delta, positions);
  // Local frames turn the details with the proxy; a proxy that did not move
  // turns nothing (the identity edit stays exact).
  bool framed = false;
  if (options_.frames == EditFrames::local)
    for (const glm::dvec3& d : delta) framed = framed || d != glm::dvec3(0.0);
  if (framed) {
    Stopwatch frames;
    carry_in_local_frames(positions);
    timings_.frames = frames.ms();
  }
  // The filter's own change of M (computed in double once per filter,
  // compute_offset), guarded against the deformation's result alone; in
  // local frames it turns with the details.
  Stopwatch repair;
  fold_repair_ = {};
  if (!vertex_offset_.empty()) {
    std::vector<glm::dvec3> deformed;
    if (options_.fold_repair.enabled) deformed = positions;
    if (framed)
      for (std::size_t i = 0; i < positions.size(); ++i) positions[i] += rotations_[i] * vertex_offset_[i];
    else
      for (std::size_t i = 0; i < positions.size(); ++i) positions[i] += vertex_offset_[i];
    if (options_.fold_repair.enabled) {
      if (adjacency_.offsets.empty()) adjacency_ = vertex_adjacency(mesh_);
      fold_repair_ = repair_folds(positions, deformed, mesh_, adjacency_, options_.fold_repair);
    }
  }
  timings_.repair = repair.ms();
  timings_.total = total.ms();
  if (edit_backend_ == Backend::gpu)
    timings_.host = std::max(
        0.0, timings_.total - (timings_.gather + timings_.boundary + timings_.analyse + timings_.synthesize +
                               timings_.inverse + timings_.displace + timings_.repair + timings_.frames));
  return positions;
}

std::vector<glm::dvec2> EditSession::vertex_grid_coordinates() const {
  const std::vector<glm::uvec3> triangles = grid_.triangles();
  const uint32_t n = grid_.resolution;
  auto index_point = [&](uint32_t sample) { return glm::dvec2(sample % n, sample / n) / double(n - 1); };
  std::vector<glm::dvec2> coordinates(vertices_in_grid_.size());
  for (std::size_t v = 0; v < coordinates.size(); ++v) {
    const sampling::Location& at = vertices_in_grid_[v];
    const glm::uvec3& t = triangles[at.triangle];
    coordinates[v] = double(at.b0) * index_point(t.x) + double(at.b1) * index_point(t.y) +
                     double(at.b2) * index_point(t.z);
  }
  return coordinates;
}

// The deformation operator d = T(proxy displacement) is linear, and it keeps
// constants (the boundary treatment reproduces them, g_D = 1 on the coarsest
// band). B = T(proxy positions) is therefore the lowpass proxy surface at each
// vertex, and a rigid motion p -> Q p + t of the proxy gives d = (Q - I) B + t,
// B' = B + d = Q B + t: the frames of B' are those of B turned by Q, R = Q at
// every vertex and B' + R (M - B) = Q M + t exactly. B is computed once per
// filter in double on the host (the CPU path, whatever the edit backend).
void EditSession::carry_in_local_frames(std::span<glm::dvec3> positions) {
  const std::size_t count = mesh_.positions.size();
  if (frame_base_generation_ != filter_generation_ || frame_base_.size() != count) {
    const EditTimings kept = timings_;
    frame_base_.assign(count, glm::dvec3(0.0));
    edit_cpu(proxy_.mesh.positions, frame_base_);  // M + B
    for (std::size_t v = 0; v < count; ++v) frame_base_[v] -= mesh_.positions[v];
    frame_base_generation_ = filter_generation_;
    timings_ = kept;
  }
  std::vector<glm::dvec3> moved(count);
  for (std::size_t v = 0; v < count; ++v) moved[v] = frame_base_[v] + (positions[v] - mesh_.positions[v]);
  rotations_.resize(count);
  if (triangles_around_.offsets.size() != count + 1)
    triangles_around_ = vertex_triangles(mesh_.triangles, count);
  vertex_rotations(rotations_, mesh_.triangles, triangles_around_, frame_base_, moved);
  for (std::size_t v = 0; v < count; ++v)
    positions[v] = moved[v] + rotations_[v] * (mesh_.positions[v] - frame_base_[v]);
}

void EditSession::edit_cpu(std::span<const glm::dvec3> proxy_delta, std::span<glm::dvec3> positions) {
  CpuState& cpu = *cpu_;
  const int n = static_cast<int>(grid_.resolution);
  const std::size_t count = 3 * std::size_t(side_) * side_;
  Stopwatch watch;
  const std::vector<glm::dvec3> delta =
      sampling::gather(samples_in_proxy_, proxy_.mesh.triangles, proxy_delta);
  timings_.gather = watch.ms();
  watch.reset();
  cpu.residual.resize(count);
  if (options_.boundary == wavelet::BoundaryHandling::coons_residual) {
    cpu.patch.resize(count);
    wavelet::coons_residual_cpu(cpu.residual, cpu.patch, delta, n);
  } else {
    cpu.planar_delta = wavelet::to_planar(delta);
    if (options_.boundary == wavelet::BoundaryHandling::odd_extension) {
      cpu.patch.resize(cpu.planar_delta.size());
      wavelet::odd_extension_cpu(cpu.residual, cpu.patch, cpu.planar_delta, n);
    } else {
      cpu.patch.clear();
      cpu.residual = cpu.planar_delta;
    }
  }
  timings_.boundary = watch.ms();
  watch.reset();
  const std::size_t slots = slot_count();
  for (std::size_t slot = 0; slot < slots; ++slot) {  // one forward transform per wavelet
    const std::string& name = slot_plan(slot).wavelet;
    bool done = false;
    for (std::size_t earlier = 0; earlier < slot; ++earlier) done |= slot_plan(earlier).wavelet == name;
    if (done) continue;
    std::vector<double>& coefficients = cpu.coefficients[name];
    coefficients.resize(count);
    wavelet::dwt2_forward_cpu(coefficients, cpu.residual, side_, spectra(name).transform.dwt);
  }
  timings_.analyse = watch.ms();
  watch.reset();
  cpu.synthesized.resize(slots);
  cpu.inverse.resize(slots);
  for (std::size_t slot = 0; slot < slots; ++slot) {
    const synth::SynthesisPlan& plan = slot_plan(slot);
    std::vector<double>& coefficients = cpu.coefficients[plan.wavelet];
    // The only slot of its wavelet (the usual case): synthesize in place.
    bool shared = false;
    for (std::size_t other = 0; other < slots; ++other)
      shared |= other != slot && slot_plan(other).wavelet == plan.wavelet;
    std::vector<double>* synthesized = &coefficients;
    if (shared) {
      cpu.synthesized[slot].resize(count);
      synthesized = &cpu.synthesized[slot];
    }
    synth::synthesize_deformation_cpu<double>(*synthesized, coefficients, plan);
    cpu.inverse[slot].resize(count);
    timings_.synthesize += watch.ms();
    watch.reset();
    wavelet::dwt2_inverse_cpu(cpu.inverse[slot], *synthesized, side_, spectra(plan.wavelet).transform.dwt);
    timings_.inverse += watch.ms();
    watch.reset();
  }
  for (std::size_t k = 0; k < plan_.separate.size(); ++k)
    synth::blend_signals_cpu<double>(cpu.inverse[0], cpu.inverse[0], cpu.inverse[k + 1],
                                     plan_.separate[k].sample_mask, plan_.layout);
  timings_.synthesize += watch.ms();
  watch.reset();
  cpu.vertex_displacement.resize(3 * positions.size());
  DisplaceOptions displace;
  displace.resolution = grid_.resolution;
  displace.inverse_side = static_cast<uint32_t>(side_);
  displace_at_vertices_cpu<double>(cpu.vertex_displacement, vertices_in_grid_, cpu.inverse[0], cpu.patch, {},
                                   displace);
  const double* d = cpu.vertex_displacement.data();
  for (std::size_t i = 0; i < positions.size(); ++i)
    positions[i] = mesh_.positions[i] + glm::dvec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  timings_.displace = watch.ms();
}

EditSession::GpuState& EditSession::gpu_state() {
  if (!gpu_) {
    auto g = std::make_unique<GpuState>();
    gpu::Context& context = gpu::Context::shared();
    g->context = &context;
    const std::size_t samples = std::size_t(grid_.resolution) * grid_.resolution;
    const GatherTable table =
        gather_table(samples_in_proxy_, proxy_.mesh.triangles, proxy_.mesh.positions.size());
    g->gather_vertices = gpu::Buffer(context, table.size() * sizeof(glm::uvec4));
    g->gather_vertices.upload(std::span<const glm::uvec4>(table.vertices));
    g->gather_weights = gpu::Buffer(context, table.size() * sizeof(glm::vec4));
    g->gather_weights.upload(std::span<const glm::vec4>(table.weights));
    g->vertex_locations = gpu::Buffer(context, vertices_in_grid_.size() * sizeof(sampling::Location));
    g->vertex_locations.upload(std::span<const sampling::Location>(vertices_in_grid_));
    g->proxy_delta = gpu::Buffer(context, proxy_.mesh.positions.size() * sizeof(glm::vec4));
    g->delta = gpu::Buffer(context, 3 * samples * sizeof(float));
    g->residual = gpu::Buffer(context, 3 * std::size_t(side_) * side_ * sizeof(float));
    g->patch = gpu::Buffer(context, 3 * samples * sizeof(float));
    g->vertex_displacement = gpu::Buffer(context, 3 * mesh_.positions.size() * sizeof(float));
    g->recorder = std::make_unique<gpu::CommandRecorder>(context, 16);
    g->staging_delta.resize(proxy_.mesh.positions.size(), glm::vec4(0.0f));
    g->staging_displacement.resize(3 * mesh_.positions.size());
    gpu_ = std::move(g);
  }
  GpuState& g = *gpu_;
  if (g.filter_generation != filter_generation_) {
    gpu::Context& context = *g.context;
    const std::size_t bytes = 3 * std::size_t(side_) * side_ * sizeof(float);
    g.slots.clear();
    g.slots.resize(slot_count());
    for (std::size_t slot = 0; slot < g.slots.size(); ++slot) {
      const synth::SynthesisPlan& plan = slot_plan(slot);
      GpuSlot& s = g.slots[slot];
      s.wavelet = plan.wavelet;
      s.synthesizer = std::make_unique<synth::GpuSynthesizer>(context, plan);
      s.synthesized = gpu::Buffer(context, bytes);
      s.inverse = gpu::Buffer(context, bytes);
      if (slot > 0) {
        const std::vector<float>& mask = plan_.separate[slot - 1].sample_mask;
        s.mask = gpu::Buffer(context, mask.size() * sizeof(float));
        s.mask.upload(mask);
      }
      Spectra& spectrum = spectra(plan.wavelet);
      if (!spectrum.dwt) {
        spectrum.dwt = std::make_unique<wavelet::Dwt2Gpu>(context, side_, 3, spectrum.transform.dwt);
        spectrum.coefficients = gpu::Buffer(context, spectrum.dwt->buffer_bytes());
      }
    }
    if (slot_count() > 1 && !g.blended) g.blended = gpu::Buffer(context, bytes);
    g.filter_generation = filter_generation_;
  }
  return g;
}

void EditSession::edit_gpu(std::span<const glm::dvec3> proxy_delta, std::span<glm::dvec3> positions) {
  GpuState& g = gpu_state();
  const int n = static_cast<int>(grid_.resolution);
  for (std::size_t i = 0; i < proxy_delta.size(); ++i)
    g.staging_delta[i] = glm::vec4(glm::vec3(proxy_delta[i]), 0.0f);
  g.proxy_delta.upload(g.staging_delta);
  gpu::CommandRecorder& recorder = *g.recorder;
  recorder.reset();
  const int t_begin = recorder.timestamp();
  record_gather_planar(recorder, g.delta, g.gather_vertices, g.gather_weights, samples_in_proxy_.size(),
                       g.proxy_delta, proxy_delta.size());
  recorder.barrier();
  const int t_gather = recorder.timestamp();
  const bool has_patch = options_.boundary != wavelet::BoundaryHandling::none;
  if (options_.boundary == wavelet::BoundaryHandling::coons_residual)
    wavelet::record_coons_residual(recorder, g.residual, g.patch, g.delta, n);
  else if (options_.boundary == wavelet::BoundaryHandling::odd_extension)
    wavelet::record_odd_extension(recorder, g.residual, g.patch, g.delta, n);
  else
    recorder.copy(g.delta, g.residual, 3 * std::size_t(n) * n * sizeof(float));
  recorder.barrier();
  const int t_boundary = recorder.timestamp();
  for (std::size_t slot = 0; slot < g.slots.size(); ++slot) {  // one forward transform per wavelet
    bool done = false;
    for (std::size_t earlier = 0; earlier < slot; ++earlier)
      done |= g.slots[earlier].wavelet == g.slots[slot].wavelet;
    if (done) continue;
    Spectra& s = spectra(g.slots[slot].wavelet);
    s.dwt->record_forward(recorder, s.coefficients, g.residual);
  }
  const int t_analyse = recorder.timestamp();
  for (GpuSlot& slot : g.slots)
    slot.synthesizer->record_deformation(recorder, slot.synthesized, spectra(slot.wavelet).coefficients);
  recorder.barrier();
  const int t_synthesize = recorder.timestamp();
  for (GpuSlot& slot : g.slots)
    spectra(slot.wavelet).dwt->record_inverse(recorder, slot.inverse, slot.synthesized);
  const int t_inverse = recorder.timestamp();
  const gpu::Buffer* displacement = &g.slots[0].inverse;
  for (std::size_t k = 1; k < g.slots.size(); ++k) {  // ping-pong between slot 0's inverse and `blended`
    const gpu::Buffer* target = displacement == &g.blended ? &g.slots[0].inverse : &g.blended;
    g.slots[0].synthesizer->record_blend(recorder, *target, *displacement, g.slots[k].inverse,
                                         g.slots[k].mask);
    recorder.barrier();
    displacement = target;
  }
  const int t_blend = recorder.timestamp();
  DisplaceOptions displace;
  displace.resolution = grid_.resolution;
  displace.inverse_side = static_cast<uint32_t>(side_);
  record_displace_at_vertices(recorder, g.vertex_displacement, g.vertex_locations, vertices_in_grid_.size(),
                              *displacement, has_patch ? &g.patch : nullptr, nullptr, displace);
  const int t_displace = recorder.timestamp();
  recorder.submit();
  g.vertex_displacement.download(std::span<float>(g.staging_displacement));
  const float* d = g.staging_displacement.data();
  for (std::size_t i = 0; i < positions.size(); ++i)
    positions[i] = mesh_.positions[i] + glm::dvec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  timings_.gather = recorder.elapsed_ms(t_begin, t_gather);
  timings_.boundary = recorder.elapsed_ms(t_gather, t_boundary);
  timings_.analyse = recorder.elapsed_ms(t_boundary, t_analyse);
  timings_.synthesize =
      recorder.elapsed_ms(t_analyse, t_synthesize) + recorder.elapsed_ms(t_inverse, t_blend);
  timings_.inverse = recorder.elapsed_ms(t_synthesize, t_inverse);
  timings_.displace = recorder.elapsed_ms(t_blend, t_displace);
}

std::unique_ptr<EditSession> open_session(const io::Asset& asset, const io::LoadedMesh& loaded,
                                          const std::filesystem::path* prep_dir,
                                          const SessionOptions& options) {
  if (!prep_dir) return std::make_unique<EditSession>(loaded.mesh, options);
  // `meshwave prepare` writes one entry per prepared part (host/pipeline/mesh_session.h); a
  // disc mesh is its own part 0, vertex for vertex.
  const std::filesystem::path file = *prep_dir / kPrepareCacheFile;
  const std::vector<PreparedEntry> entries =
      read_prepare_cache_entries(file, prepare_cache_key(asset, options.param, options.proxy, {}));
  const auto it = std::find_if(entries.begin(), entries.end(), [&](const PreparedEntry& e) {
    return e.mesh_index == loaded.index && e.part == 0;
  });
  if (it == entries.end())
    throw InputError(file.string() + " has no preparation of mesh " + std::to_string(loaded.index) +
                     " (re-run meshwave prepare for it)");
  PreparedData prepared = decode_prepared(*it, loaded.mesh, file.string());
  progress("prepare", "read " + file.string());
  return std::make_unique<EditSession>(loaded.mesh, std::move(prepared.param), std::move(prepared.proxy),
                                       options);
}

double max_displacement(std::span<const glm::dvec3> before, std::span<const glm::dvec3> after) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(before.size(), after.size()); ++i)
    m = std::max(m, glm::length(after[i] - before[i]));
  return m;
}

double bounding_box_diagonal(std::span<const glm::dvec3> points) {
  if (points.empty()) return 0;
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const auto& p : points) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return glm::length(hi - lo);
}

}  // namespace meshwave::pipeline
