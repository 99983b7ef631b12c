// The cached edit session (DESIGN.md "The pipeline": "Only 4-7 depend on the
// edit; 1, 2, the sampling grid, the point locations and f_M, f_Mi are
// computed once per asset and cached"; paper §2 steps 1-7).
//
// prepare (once): parameterization P (step 1), proxy M_i (step 2), the
// sampling grid R over P (step 4), the samples located in the proxy's uv
// triangulation, every original vertex located in R's triangulation, s_M and
// its spectrum f_M (step 5; f_Mi is not needed in the linear form below).
// edit (per frame), in the linear form of steps 4-7. Everything from the
// proxy positions to the displacement is linear: with D = M'_i - M_i per
// proxy vertex, s_M'i - s_Mi = gather(D) =: delta and
//   d = s' - s_M = R IDWT(f_M' - f_M)
//     = R IDWT((g_M - 1) DWT(E s_M))  +  R IDWT(g_D DWT(E delta))
// (E the 2N x 2N odd extension of host/wavelet/signal.h, R its middle N x N;
// with the Coons residual instead, E is s - C(s) and C(delta) is added with
// gain 1). The first term depends on the filter only and is computed once
// per filter in double (the offset); per edit the session gathers delta at
// the samples, extends it, transforms it, applies g_D (host/synth), inverts,
// and interpolates inverse + patch at every original vertex
// (host/pipeline/inverse_sampling.h: interpolating the displacement, not
// positions, keeps every detail finer than the grid, so an identity edit is
// exact); the offset, averaged over each vertex's footprint once per filter
// and kept to its normal part where the tangent guard says so
// (TangentGuardOptions), is added on the host and guarded against folds
// (host/pipeline/fold_repair.h). Working on delta keeps float precision on the small
// differences, and needs neither f_Mi nor IDWT(f_M) at edit time. A region
// in another wavelet (paper Fig. 5f-h) adds one transform, synthesis and
// inverse in that wavelet, blended by its mask; the patch is common to both
// and the offsets are blended once per filter.
//
// GPU backend: one command buffer per edit, data resident on the device:
// upload D (16 bytes per proxy vertex) -> gather -> odd extension -> forward
// DWT per wavelet -> g_D -> inverse DWT -> blends -> displacement at the
// vertices -> one download of 3 floats per vertex, added to the double
// positions on the host. CPU backend: the same stages in double on the host.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "host/common/backend.h"
#include "host/common/enum_names.h"
#include "host/mesh/mesh.h"
#include "host/mesh/vertex_rotations.h"
#include "host/param/parameterize.h"
#include "host/pipeline/fold_repair.h"
#include "host/proxy/proxy.h"
#include "host/sampling/sample.h"
#include "host/synth/filter.h"
#include "host/synth/synthesize.h"
#include "host/wavelet/signal.h"

namespace meshwave::pipeline {

// How the mesh's details move with the proxy (steps 6-7; issue "Rotations").
enum class EditFrames {
  world,  // the paper's synthesis: the deformation is added in xyz, details move without turning
  local,  // details carried in the local frames of the lowpass proxy surface: a rigid motion of
          // the proxy is the same rigid motion of the mesh (docs/FILTERS.md "Frames")
};
inline constexpr EnumName<EditFrames> kEditFramesNames[] = {{EditFrames::world, "world"},
                                                            {EditFrames::local, "local"}};
const char* to_string(EditFrames frames);  // its name in kEditFramesNames (option_names.h parses them)

// The transform a filter's gains on the mesh's own spectrum (g_M) act on
// (step 6; docs/FILTERS.md "A lowpass that does not ring").
enum class FilterTransform {
  stationary,  // the stationary Haar transform (host/synth/stationary.h): translation invariant, a
               // positive lowpass that does not ring at creases
  decimated,   // the DWT of the base wavelet family, averaged over filter_shifts^2 circular shifts
};
inline constexpr EnumName<FilterTransform> kFilterTransformNames[] = {
    {FilterTransform::stationary, "stationary"}, {FilterTransform::decimated, "decimated"}};
const char* to_string(FilterTransform transform);  // its name in kFilterTransformNames

// Where a filter's change of a vertex (g_M's part, not the proxy's edits)
// keeps only its part along the normal of the filtered surface (step 7;
// docs/FILTERS.md "The tangent guard"). K is the coarsest level the filter
// changes; each reach is the distance where the guard is whole, falling to
// nothing at twice it, and is at most N / 8 grid samples. It acts with the
// stationary filter transform only (the decimated one reproduces
// quadratics), and MeshSession turns it off on parts cut to a disc (their
// square's sides are the seam).
struct TangentGuardOptions {
  bool enabled = true;        // off: the whole change everywhere (as before 2026-12-25)
  double corner_reach = 3.0;  // x 2^K grid samples from a corner of the square
  double side_reach = 1.0;    // x 2^K grid samples from a side of the square
  // Also where the vertex's mean edge spans at most this many grid cells (a
  // mesh finer than the grid); 0: not there (the default: it helps
  // mannequin-devil and hurts the cut bunny, docs/FILTERS.md).
  double fine_edge_cells = 0.0;
};

struct SessionOptions {
  param::ParameterizeOptions param{};            // step 1 (when the session parameterizes itself)
  proxy::Options proxy{};                        // step 2 (when the session builds the proxy itself)
  sampling::SamplingOptions sampling{};          // step 4: mode (adaptive) and resolution N (256)
  std::string wavelet = synth::kDefaultWavelet;  // step 5: family of the base synthesis
  int levels = 0;                                // step 5: DWT depth, 0 = down to an 8x8 LL band (of N)
  // Step 5: how the transform treats the square's border (odd extension:
  // local, the default; Coons residual: kept for comparison).
  wavelet::BoundaryHandling boundary = wavelet::BoundaryHandling::odd_extension;
  Backend backend = Backend::gpu;         // where sampling, transforms and synthesis run
  FoldRepairOptions fold_repair{};        // step 7: the fold guard on the vertex displacements
  EditFrames frames = EditFrames::world;  // steps 6-7: details in xyz or in the proxy's local frames
  // Step 6: the transform the filter's change of M itself (g_M) is computed
  // on, once per filter. Stationary needs the odd extension (the default
  // boundary); with the Coons residual the session takes decimated (and its
  // options() say so). Region
  // wavelets other than the base family are always decimated. Edits (g_D)
  // always use the base family's DWT.
  FilterTransform filter_transform = FilterTransform::stationary;
  // Step 6, decimated filter transform: circular shifts per axis over which
  // the filter's change of M is averaged (cycle spinning; 1: none). Costs
  // shifts^2 transforms per filter, once.
  int filter_shifts = 2;
  // Step 7: where the tangential part of a filter's change of a vertex is
  // an artefact, only its normal part is kept (TangentGuardOptions).
  TangentGuardOptions tangent_guard{};
  // Step 4: a grid kept from an earlier relaxation (the prepare cache); used
  // instead of relaxing when its key is grid_key(sampling, backend).
  std::shared_ptr<const sampling::GridSamples> grid;
};

// The filter transform a session with `options` uses: decimated where the
// boundary is not the odd extension (the stationary path reads it).
inline FilterTransform usable_filter_transform(const SessionOptions& options) {
  return options.boundary == wavelet::BoundaryHandling::odd_extension ? options.filter_transform
                                                                      : FilterTransform::decimated;
}

// Milliseconds of the last edit, per stage. GPU backend: the stages' kernel
// times from GPU timestamps, `host` the rest of the wall time; CPU backend:
// host wall time per stage.
struct EditTimings {
  double gather = 0;      // delta = s_M'i - s_Mi at the samples
  double boundary = 0;    // its odd extension (or Coons patch and residual)
  double analyse = 0;     // forward DWT of the residual (every wavelet the filter needs)
  double synthesize = 0;  // g_D applied (and region blends)
  double inverse = 0;     // inverse DWT (every wavelet)
  double displace = 0;    // d at every original vertex, added to the positions (CPU backend)
  double repair = 0;      // the fold guard (host/pipeline/fold_repair.h), on the host
  double frames = 0;      // EditFrames::local: the vertex frames and the turned details, on the host
  double host = 0;        // GPU backend: upload, recording, submission, download, adding d
  double total = 0;       // wall time of edit()
};

struct PrepareTimings {
  double parameterize = 0, proxy = 0, sampling = 0, locate = 0, analyse = 0, total = 0;
};

class EditSession {
 public:
  // Prepares everything from the mesh (a manifold disc).
  EditSession(const Mesh& mesh, const SessionOptions& options);
  // Prepares from a parameterization and proxy made before (the prepare cache).
  EditSession(const Mesh& mesh, param::Parameterization param, proxy::Proxy proxy,
              const SessionOptions& options);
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
  // How later edits move the details (SessionOptions::frames).
  void set_frames(EditFrames frames) { options_.frames = frames; }
  Backend edit_backend() const { return edit_backend_; }

  const Mesh& mesh() const { return mesh_; }
  const param::Parameterization& parameterization() const { return param_; }
  const proxy::Proxy& proxy() const { return proxy_; }
  const sampling::SamplingGrid& grid() const { return grid_; }
  // Each vertex of the mesh in the grid's triangulation (inverse sampling's locations).
  const std::vector<sampling::Location>& vertices_in_grid() const { return vertices_in_grid_; }
  // Each original vertex in the sampling grid's index space, (column, row) /
  // (N - 1) in [0, 1]^2: where the transform sees it, the space its filters'
  // reach (2^K samples) is measured in. The uv themselves for regular
  // sampling; under adaptive sampling, uniform on the surface.
  std::vector<glm::dvec2> vertex_grid_coordinates() const;
  const SessionOptions& options() const { return options_; }
  const std::string& wavelet() const { return base_wavelet_; }
  const EditTimings& last_timings() const { return timings_; }
  // What the fold guard did in the last edit.
  const FoldRepairReport& last_fold_repair() const { return fold_repair_; }
  // Vertices whose filter change the tangent guard turned (wholly or in part) to its normal part, for
  // the current filter.
  std::size_t tangent_guarded_vertices() const { return tangent_guarded_; }
  const PrepareTimings& prepare_timings() const { return prepare_timings_; }
  // True when the grid came from SessionOptions::grid (no relaxation ran).
  bool grid_reused() const { return grid_reused_; }
  const synth::SynthesisPlan& plan() const { return plan_; }

 private:
  struct Spectra;   // per wavelet family: f_M and the DWT's resident state
  struct GpuState;  // buffers of GPU edits, made on the first GPU edit
  struct CpuState;  // scratch of CPU edits
  void prepare();
  Spectra& spectra(const std::string& wavelet);
  wavelet::SignalTransformOptions transform_options(const std::string& wavelet) const;
  // The plan of synthesis slot `slot` (0 the base, k + 1 separate region k).
  const synth::SynthesisPlan& slot_plan(std::size_t slot) const;
  std::size_t slot_count() const { return 1 + separate_plans_.size(); }
  // IDWT((g_M - 1) f_M) of every slot, blended by the regions' masks; empty
  // when the filter keeps f_M (every g_M = 1).
  void compute_offset();
  // vertex_offset_ from offset_: each vertex's footprint average, then the
  // tangent guard.
  void compute_vertex_offset(std::span<const double> extended);
  // The tangent guard on vertex_offset_ (TangentGuardOptions); `at` is each
  // vertex's place in the extended grid's index space, whose real samples
  // start at `origin`. Sets tangent_guarded_.
  void apply_tangent_guard(std::span<const glm::dvec2> at, std::size_t origin);
  // EditFrames::local: `positions` (M + d on entry) become B' + R (M - B), B the
  // deformation operator applied to the proxy itself, B' = B + d, R each
  // vertex's rotation from B to B'; rotations_ keeps R for the filter's offset.
  void carry_in_local_frames(std::span<glm::dvec3> positions);
  // The coarsest level whose g_M differs from 1 (0: none), and the shifts per
  // axis of the cycle spinning for a plan.
  int coarsest_changed_level(const synth::SynthesisPlan& plan) const;
  int filter_shift_count(const synth::SynthesisPlan& plan, int coarsest_level) const;
  void edit_cpu(std::span<const glm::dvec3> proxy_delta, std::span<glm::dvec3> positions);
  void edit_gpu(std::span<const glm::dvec3> proxy_delta, std::span<glm::dvec3> positions);
  GpuState& gpu_state();

  Mesh mesh_;
  param::Parameterization param_;
  proxy::Proxy proxy_;
  SessionOptions options_;
  std::string base_wavelet_;
  Backend edit_backend_ = Backend::gpu;
  sampling::SamplingGrid grid_;
  std::vector<sampling::Location> samples_in_proxy_;  // each sample of R in P_i's triangulation
  std::vector<sampling::Location> vertices_in_grid_;  // each original vertex in R's triangulation
  int side_ = 0;                                      // side of the transformed grid (2N: odd extension)
  std::vector<glm::dvec2> side_uv_;                   // uv over the transformed grid (masks)
  std::map<std::string, std::unique_ptr<Spectra>> spectra_;
  synth::Filter filter_;
  synth::SynthesisPlan plan_;
  std::vector<synth::SynthesisPlan> separate_plans_;
  std::vector<double> offset_;              // 3 N^2 (planar) or empty: R IDWT((g_M - 1) f_M), regions blended
  std::vector<glm::dvec3> vertex_offset_;   // offset_ averaged over each vertex's footprint (or empty)
  std::vector<double> extended_original_;   // 3 side^2: the odd extension of s_M (cycle spinning)
  uint64_t filter_generation_ = 0;          // bumped by set_filter (GPU resources follow it)
  std::vector<glm::dvec3> frame_base_;      // EditFrames::local: B at every vertex (double, CPU)
  uint64_t frame_base_generation_ = ~0ull;  // the filter generation frame_base_ was made for
  std::vector<glm::dmat3> rotations_;       // EditFrames::local: R per vertex of the last edit
  VertexTriangles triangles_around_;        // EditFrames::local: of mesh_ (built on the first edit)
  std::unique_ptr<GpuState> gpu_;
  std::unique_ptr<CpuState> cpu_;
  EditTimings timings_;
  PrepareTimings prepare_timings_;
  VertexAdjacency adjacency_;  // of mesh_: vertex offsets, tangent and fold guards (built when first needed)
  FoldRepairReport fold_repair_;
  std::size_t tangent_guarded_ = 0;
  bool grid_reused_ = false;
};

// A session for mesh `loaded` of `asset`. With `prep_dir`, the
// parameterization and proxy come from prep_dir/prepare.cache (written by
// `meshwave prepare` with the same param/proxy options; InputError naming the
// difference when it was made from another input or with other options);
// otherwise they are computed.
std::unique_ptr<EditSession> open_session(const io::Asset& asset, const io::LoadedMesh& loaded,
                                          const std::filesystem::path* prep_dir,
                                          const SessionOptions& options);

// The largest distance between corresponding points, for reports.
double max_displacement(std::span<const glm::dvec3> before, std::span<const glm::dvec3> after);
// Length of the bounding-box diagonal of `points`.
double bounding_box_diagonal(std::span<const glm::dvec3> points);

}  // namespace meshwave::pipeline
