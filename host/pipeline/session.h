// The cached edit session (DESIGN.md "The pipeline": "Only 4-7 depend on the
// edit; 1, 2, the sampling grid, the point locations and f_M, f_Mi are
// computed once per asset and cached"; paper §2 steps 1-7).
//
// prepare (once): parameterization P (step 1), proxy M_i (step 2), the
// sampling grid R over P (step 4), the samples located in the proxy's uv
// triangulation, every original vertex located in R's triangulation, s_M and
// s_Mi and their spectra f_M, f_Mi (step 5).
// edit (per frame): s_M'i = gather of the edited proxy positions at the
// samples; f_M'i = DWT2(s_M'i); f_M' = g_M f_M + g_D (f_M'i - f_Mi) (step 6,
// host/synth); s' = IDWT2(f_M'), d = s' - IDWT2(f_M) (step 7), and every
// original vertex moves by d interpolated at its uv in R (inverse sampling:
// interpolating the displacement, not positions, keeps every detail finer
// than the grid, so an identity edit is exact).
//
// The wavelet transform is the boundary-safe one of host/wavelet/signal.h
// (the signal minus its Coons patch, the patch carried with gain 1).
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/mesh/io.h"
#include "host/mesh/mesh.h"
#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"
#include "host/sampling/sample.h"
#include "host/synth/filter.h"
#include "host/synth/synthesize.h"
#include "host/wavelet/signal.h"

namespace meshwave::pipeline {

struct SessionOptions {
  ParameterizeOptions param{};                   // step 1 (when the session parameterizes itself)
  ProxyOptions proxy{};                          // step 2 (when the session builds the proxy itself)
  sampling::SamplingOptions sampling{};          // step 4: mode (adaptive) and resolution N (256)
  std::string wavelet = synth::kDefaultWavelet;  // step 5: family of the base synthesis
  int levels = 0;                                // step 5: DWT depth, 0 = down to an 8x8 LL band
  Backend backend = Backend::gpu;                // where sampling, transforms and synthesis run
};

// Milliseconds of the last edit, per stage.
struct EditTimings {
  double gather = 0;      // s_M'i at the samples
  double analyse = 0;     // f_M'i (every wavelet the filter needs)
  double synthesize = 0;  // the synthesizer (and region blends)
  double inverse = 0;     // s' and d
  double displace = 0;    // d at every original vertex
  double total = 0;
};

struct PrepareTimings {
  double parameterize = 0, proxy = 0, sampling = 0, locate = 0, analyse = 0, total = 0;
};

class EditSession {
 public:
  // Prepares everything from the mesh (a manifold disc).
  EditSession(const Mesh& mesh, const SessionOptions& options);
  // Prepares from a parameterization and proxy made before (the prepare cache).
  EditSession(const Mesh& mesh, Parameterization param, Proxy proxy, const SessionOptions& options);
  ~EditSession();
  EditSession(const EditSession&) = delete;
  EditSession& operator=(const EditSession&) = delete;

  // Resolves a filter for this grid (masks, region wavelets); the next edits use it.
  void set_filter(const synth::Filter& filter);
  // New positions of every vertex of the mesh for proxy positions M'_i (one per
  // proxy vertex, same order as proxy().mesh.positions), with the current filter.
  // Throws InputError on a wrong count or non-finite positions.
  std::vector<glm::dvec3> edit(std::span<const glm::dvec3> proxy_positions);
  std::vector<glm::dvec3> edit(std::span<const glm::dvec3> proxy_positions, const synth::Filter& filter);

  // Where later edits run (transforms and synthesis); prepare used options().backend.
  void set_edit_backend(Backend backend) { edit_backend_ = backend; }
  Backend edit_backend() const { return edit_backend_; }

  const Mesh& mesh() const { return mesh_; }
  const Parameterization& parameterization() const { return param_; }
  const Proxy& proxy() const { return proxy_; }
  const sampling::SamplingGrid& grid() const { return grid_; }
  const SessionOptions& options() const { return options_; }
  const std::string& wavelet() const { return base_wavelet_; }
  const EditTimings& last_timings() const { return timings_; }
  const PrepareTimings& prepare_timings() const { return prepare_timings_; }
  const synth::SynthesisPlan& plan() const { return plan_; }

 private:
  struct Spectra;  // f_M, f_Mi and IDWT(f_M) in one wavelet
  void prepare();
  Spectra& spectra(const std::string& wavelet);
  wavelet::SignalTransformOptions transform_options(const std::string& wavelet) const;
  // Base (or separate) synthesis of s' - IDWT(f_M) in `wavelet` with `plan`.
  // `slot`: 0 the base plan, k + 1 separate plan k (its resident GPU synthesizer).
  std::vector<glm::dvec3> displacement(Spectra& spectra, std::span<const glm::dvec3> edited_samples,
                                       const synth::SynthesisPlan& plan, std::size_t slot);

  Mesh mesh_;
  Parameterization param_;
  Proxy proxy_;
  SessionOptions options_;
  std::string base_wavelet_;
  Backend edit_backend_ = Backend::gpu;
  sampling::SamplingGrid grid_;
  std::vector<sampling::Location> samples_in_proxy_;  // each sample of R in P_i's triangulation
  std::vector<sampling::Location> vertices_in_grid_;  // each original vertex in R's triangulation
  std::vector<glm::uvec3> grid_triangles_;
  std::vector<glm::dvec3> proxy_samples_;  // s_Mi
  std::map<std::string, std::unique_ptr<Spectra>> spectra_;
  synth::Filter filter_;
  synth::SynthesisPlan plan_;
  std::vector<synth::SynthesisPlan> separate_plans_;
  std::vector<std::unique_ptr<synth::GpuSynthesizer>>
      gpu_synthesizers_;  // per plan slot, made on first GPU edit
  EditTimings timings_;
  PrepareTimings prepare_timings_;
};

// A session for mesh `loaded` of `asset`. With `prep_dir`, the
// parameterization and proxy come from prep_dir/prepare.cache (written by
// `meshwave prepare` with the same param/proxy options; InputError naming the
// difference when it was made from another input or with other options);
// otherwise they are computed.
std::unique_ptr<EditSession> open_session(const Asset& asset, const LoadedMesh& loaded,
                                          const std::filesystem::path* prep_dir,
                                          const SessionOptions& options);

// The largest distance between corresponding points, for reports.
double max_displacement(std::span<const glm::dvec3> before, std::span<const glm::dvec3> after);
// Length of the bounding-box diagonal of `points`.
double bounding_box_diagonal(std::span<const glm::dvec3> points);

}  // namespace meshwave::pipeline
