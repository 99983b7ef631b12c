#include "host/pipeline/session.h"

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>

#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "host/pipeline/prepare_cache.h"

namespace meshwave::pipeline {

struct EditSession::Spectra {
  wavelet::WaveletSignal original;             // f_M (+ its Coons patch)
  wavelet::WaveletSignal proxy;                // f_Mi
  std::vector<glm::dvec3> original_synthesis;  // IDWT2(f_M): d = s' - this, so identity gives d = 0
  synth::SpectrumLayout layout;
  // GPU edits: f_M and f_Mi resident in float, and the per-edit buffers.
  std::unique_ptr<gpu::Buffer> original_gpu, proxy_gpu, edited_gpu, out_gpu;
};

namespace {

std::vector<float> to_float(std::span<const double> v) {
  return std::vector<float>(v.begin(), v.end());
}

}  // namespace

EditSession::EditSession(const Mesh& mesh, const SessionOptions& options) : mesh_(mesh), options_(options) {
  Stopwatch watch;
  param_ = parameterize(mesh_, options_.param);
  prepare_timings_.parameterize = watch.ms();
  progress("prepare", "parameterized " + std::to_string(mesh_.positions.size()) + " vertices");
  watch.reset();
  proxy_ = build_proxy(mesh_, param_, options_.proxy);
  prepare_timings_.proxy = watch.ms();
  progress("prepare", "proxy of " + std::to_string(proxy_.mesh.positions.size()) + " vertices");
  prepare();
  prepare_timings_.total += prepare_timings_.parameterize + prepare_timings_.proxy;
}

EditSession::EditSession(const Mesh& mesh, Parameterization param, Proxy proxy, const SessionOptions& options)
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
  t.dwt.family = wavelet::parse_family(name);
  t.dwt.mode = wavelet::default_mode(t.dwt.family);
  t.dwt.levels = options_.levels;
  t.boundary = wavelet::BoundaryHandling::coons_residual;
  t.backend = options_.backend;
  return t;
}

void EditSession::prepare() {
  Stopwatch total;
  edit_backend_ = options_.backend;
  base_wavelet_ = options_.wavelet.empty() ? std::string(synth::kDefaultWavelet) : options_.wavelet;
  transform_options(base_wavelet_);  // reject an unknown family before the long work
  const Backend backend = options_.backend;
  Stopwatch watch;
  sampling::SampledSurface surface{param_.uv, mesh_.positions, mesh_.triangles};
  grid_ = sampling::sample(surface, options_.sampling, backend);
  prepare_timings_.sampling = watch.ms();
  for (const auto& w : grid_.warnings) progress("prepare", "sampling: " + w);
  progress("prepare", "sampled " + std::to_string(grid_.resolution) + "x" + std::to_string(grid_.resolution) +
                          " (" + sampling::to_string(grid_.mode) + ")");
  watch.reset();
  samples_in_proxy_ = sampling::locate(grid_.uv, proxy_.uv, proxy_.mesh.triangles, backend);
  grid_triangles_ = grid_.triangles();
  vertices_in_grid_ = sampling::locate(param_.uv, grid_.uv, grid_triangles_, backend);
  for (std::size_t i = 0; i < vertices_in_grid_.size(); ++i)
    if (vertices_in_grid_[i].triangle == sampling::kNoTriangle)
      throw Error("edit session: vertex " + std::to_string(i) + " was not located in the sampling grid");
  proxy_samples_ = sampling::gather(samples_in_proxy_, proxy_.mesh.triangles, proxy_.mesh.positions);
  prepare_timings_.locate = watch.ms();
  watch.reset();
  spectra(base_wavelet_);
  prepare_timings_.analyse = watch.ms();
  set_filter(synth::preset_filter(synth::kDefaultFilter));
  prepare_timings_.total = total.ms();
}

EditSession::Spectra& EditSession::spectra(const std::string& name) {
  auto& slot = spectra_[name];
  if (!slot) {
    auto s = std::make_unique<Spectra>();
    const auto t = transform_options(name);
    const int n = static_cast<int>(grid_.resolution);
    s->original = wavelet::analyse(grid_.positions, n, t);
    s->proxy = wavelet::analyse(proxy_samples_, n, t);
    s->original_synthesis.resize(grid_.positions.size());
    wavelet::synthesise(s->original_synthesis, s->original, options_.backend);
    s->layout = synth::SpectrumLayout::planar(grid_.resolution, static_cast<uint32_t>(s->original.levels));
    slot = std::move(s);
  }
  return *slot;
}

void EditSession::set_filter(const synth::Filter& filter) {
  const Spectra& base = spectra(base_wavelet_);
  synth::SynthesisOptions options;
  options.wavelet = base_wavelet_;
  const synth::RegionGeometry geometry{grid_.resolution, grid_.uv, proxy_.uv, proxy_.mesh.triangles};
  synth::SynthesisPlan plan = synth::plan_synthesis(filter, base.layout, geometry, options);
  std::vector<synth::SynthesisPlan> separate;
  for (const auto& s : plan.separate) {
    const Spectra& other = spectra(s.wavelet);  // throws on an unknown family, naming the choices
    separate.push_back(synth::uniform_plan(s.gains, other.layout, s.wavelet));
  }
  filter_ = filter;
  plan_ = std::move(plan);
  separate_plans_ = std::move(separate);
  gpu_synthesizers_.clear();
  gpu_synthesizers_.resize(1 + separate_plans_.size());
}

std::vector<glm::dvec3> EditSession::displacement(Spectra& spectra,
                                                  std::span<const glm::dvec3> edited_samples,
                                                  const synth::SynthesisPlan& plan, std::size_t slot) {
  Stopwatch watch;
  const int n = static_cast<int>(grid_.resolution);
  auto t = transform_options(plan.wavelet);
  t.backend = edit_backend_;
  const wavelet::WaveletSignal edited = wavelet::analyse(edited_samples, n, t);
  timings_.analyse += watch.ms();
  watch.reset();
  wavelet::WaveletSignal result = spectra.original;
  if (edit_backend_ == Backend::gpu) {
    gpu::Context& context = gpu::Context::shared();
    const std::size_t bytes = spectra.original.coefficients.size() * sizeof(float);
    if (!spectra.original_gpu) {
      spectra.original_gpu = std::make_unique<gpu::Buffer>(context, bytes);
      spectra.proxy_gpu = std::make_unique<gpu::Buffer>(context, bytes);
      spectra.edited_gpu = std::make_unique<gpu::Buffer>(context, bytes);
      spectra.out_gpu = std::make_unique<gpu::Buffer>(context, bytes);
      spectra.original_gpu->upload(to_float(spectra.original.coefficients));
      spectra.proxy_gpu->upload(to_float(spectra.proxy.coefficients));
    }
    auto& synthesizer = gpu_synthesizers_.at(slot);
    if (!synthesizer) synthesizer = std::make_unique<synth::GpuSynthesizer>(context, plan);
    spectra.edited_gpu->upload(to_float(edited.coefficients));
    gpu::CommandRecorder recorder(context, 0);
    synthesizer->record(recorder, *spectra.out_gpu, *spectra.original_gpu, *spectra.proxy_gpu,
                        *spectra.edited_gpu);
    recorder.submit();
    const auto out = spectra.out_gpu->download_vector<float>(spectra.original.coefficients.size());
    std::copy(out.begin(), out.end(), result.coefficients.begin());
  } else {
    synth::synthesize_spectrum_cpu<double>(result.coefficients, spectra.original.coefficients,
                                           spectra.proxy.coefficients, edited.coefficients, plan);
  }
  // The boundary interpolant is linear in the signal: C_M + (C_M'i - C_Mi), gain 1.
  for (std::size_t i = 0; i < result.boundary_interpolant.size(); ++i)
    result.boundary_interpolant[i] += edited.boundary_interpolant[i] - spectra.proxy.boundary_interpolant[i];
  timings_.synthesize += watch.ms();
  watch.reset();
  std::vector<glm::dvec3> d(edited_samples.size());
  wavelet::synthesise(d, result, edit_backend_);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] -= spectra.original_synthesis[i];
  timings_.inverse += watch.ms();
  return d;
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
  Stopwatch total, watch;
  const std::vector<glm::dvec3> edited_samples =
      sampling::gather(samples_in_proxy_, proxy_.mesh.triangles, proxy_positions);
  timings_.gather = watch.ms();
  std::vector<glm::dvec3> d = displacement(spectra(base_wavelet_), edited_samples, plan_, 0);
  for (std::size_t k = 0; k < plan_.separate.size(); ++k) {
    const synth::SeparateSynthesis& region = plan_.separate[k];
    const std::vector<glm::dvec3> d_region =
        displacement(spectra(region.wavelet), edited_samples, separate_plans_[k], k + 1);
    watch.reset();
    const std::vector<double> base = wavelet::to_planar(d), other = wavelet::to_planar(d_region);
    std::vector<double> blended(base.size());
    synth::blend_signals_cpu<double>(blended, base, other, region.sample_mask, plan_.layout);
    wavelet::from_planar(d, blended);
    timings_.synthesize += watch.ms();
  }
  watch.reset();
  const std::vector<glm::dvec3> vertex_d = sampling::gather(vertices_in_grid_, grid_triangles_, d);
  std::vector<glm::dvec3> positions(mesh_.positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) positions[i] = mesh_.positions[i] + vertex_d[i];
  timings_.displace = watch.ms();
  timings_.total = total.ms();
  return positions;
}

std::unique_ptr<EditSession> open_session(const Asset& asset, const LoadedMesh& loaded,
                                          const std::filesystem::path* prep_dir,
                                          const SessionOptions& options) {
  if (!prep_dir) return std::make_unique<EditSession>(loaded.mesh, options);
  const PrepareCacheKey key{hash_input(asset, loaded.index),
                            prepare_options_text(options.param, options.proxy)};
  PreparedData prepared = read_prepare_cache(*prep_dir / kPrepareCacheFile, key, loaded.mesh);
  progress("prepare", "read " + (*prep_dir / kPrepareCacheFile).string());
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
