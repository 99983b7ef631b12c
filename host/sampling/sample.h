// Paper step 4 (§3 "Adaptive sampling with spectrum preservation"): the
// sampling grid R over the parameterization, and its relaxation.
//
// R is N x N samples u_i in [0,1]^2 (N a power of two, 64..4096), index
// y*N + x, fixed connectivity: each cell split along its diagonal
// (x,y)-(x+1,y+1). Modes (DESIGN.md §4):
//   regular           uniform uv, no relaxation;
//   zhou              target density follows the original vertex density (Zhou 2002);
//   adaptive          uniform density on the surface: DESIGN.md's corrected
//                     formulation (quad density, integrating weights W, 4 axis
//                     neighbours, stretch ratio rho, fold rejection) — default;
//   adaptive-literal  the paper's Eq. 2 (triangle-ring density), Eq. 5 (weights
//                     recomputed each step), Eq. 9 (tangent-plane step) and its
//                     step-size stop, kept for comparison.
// The relaxed modes run coarse to fine from a 16 x 16 grid (16, 32, ..., N),
// carrying u and log W by bilinear interpolation in index space; the coarse
// levels measure the density over each cell's surface patch (see
// RelaxOptions::patch_density and docs/SAMPLING.md "Convergence"). Each level stops on the paper's
// Eq. 3 on the quad density (|R|^-1 sum |D - T| / mean D < epsilon) or on its cap.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/common/enum_names.h"
#include "host/common/timings.h"
#include "host/sampling/equalize.h"
#include "host/sampling/locate.h"
#include "host/sampling/relax.h"

namespace meshwave::sampling {

enum class SamplingMode { regular, zhou, adaptive, adaptive_literal };

// The names a user types for the modes (host/pipeline/option_names.h parses them).
inline constexpr EnumName<SamplingMode> kSamplingModeNames[] = {
    {SamplingMode::regular, "regular"},
    {SamplingMode::zhou, "zhou"},
    {SamplingMode::adaptive, "adaptive"},
    {SamplingMode::adaptive_literal, "adaptive-literal"}};
const char* to_string(SamplingMode mode);

// The surface to sample: a planar parameterization (uv per vertex in
// [0,1]^2, bijective: no triangle with negative uv area) and the 3D position
// of each vertex, over one triangle list.
struct SampledSurface {
  std::vector<glm::dvec2> uv;
  std::vector<glm::dvec3> positions;
  std::vector<glm::uvec3> triangles;
};

struct SamplingOptions {
  // Which sampling (see above).
  SamplingMode mode = SamplingMode::adaptive;
  // Grid side N: a power of two in [64, 4096].
  uint32_t resolution = 256;
  // Stop threshold epsilon of the criterion |R|^-1 sum |D - T| / mean D, of the flow (it
  // replaces flow_options.epsilon) and of every relaxation level.
  double epsilon = 0.005;
  // adaptive: equalize the density by the flow of host/sampling/equalize.h (the default: it
  // reaches the criterion at N = 128..512 where the relaxation ended on its cap,
  // docs/SAMPLING.md "The flow"); false: the relaxation, coarse to fine.
  bool flow = true;
  // The flow's options (its epsilon is `epsilon` above).
  EqualizeOptions flow_options;
  // The relaxation's options (relax.h): zhou, adaptive-literal, and adaptive without the flow
  // or where the flow does not reach epsilon.
  RelaxOptions relax;
};

// How a level moved its grid.
enum class LevelMethod { relaxation, flow };
const char* to_string(LevelMethod method);

// What one level did.
struct LevelReport {
  LevelMethod method = LevelMethod::relaxation;
  uint32_t resolution = 0;         // grid side (flow: the map's nodes per side)
  uint32_t iterations = 0;         // relaxation steps taken (flow: rounds kept)
  uint32_t retries = 0;            // flow: rounds retried because their grid folded
  bool converged = true;           // stopped on its criterion, stall or budget (false: on the cap)
  bool stalled = false;            // a coarse level that stopped on its stall criterion (converged too)
  bool budget = false;             // a coarse level that stopped on coarse_iteration_cap (converged too)
  double first_error = 0;          // stop criterion before the first step
  double error = 0;                // stop criterion at the end
  double max_step = 0;             // largest step of the last step (uv units)
  uint32_t submissions = 0;        // GPU submissions
  Backend backend = Backend::cpu;  // where this level ran (RelaxOptions::gpu_min_resolution)
};

struct SamplingGrid {
  uint32_t resolution = 0;
  SamplingMode mode = SamplingMode::adaptive;
  Backend backend = Backend::cpu;
  std::vector<glm::dvec2> uv;         // N*N samples, index y*N + x
  std::vector<Location> locations;    // each sample in the surface's triangulation
  std::vector<glm::dvec3> positions;  // v_i = S(u_i): M's positions gathered at the samples
  std::vector<LevelReport> levels;    // empty for regular
  bool converged = true;              // no level stopped on its cap (LevelReport::converged)
  std::vector<std::string> warnings;  // e.g. a level that stopped on its cap, with its figures

  // Total relaxation steps over all levels.
  uint32_t iterations() const;
  // The largest step of the finest level's last step.
  double max_step() const;
  // R's triangulation (2 (N-1)^2 counter-clockwise triangles, the fixed connectivity).
  std::vector<glm::uvec3> triangles() const;
};

// Validates the surface (sizes, indices, finite uv in [0,1]^2, no flipped
// triangle) and the options (N a power of two in [64, 4096], ...); throws
// InputError naming the problem.
void validate(const SampledSurface& surface, const SamplingOptions& options);

// The number of levels `options` asks for at its resolution (resolves levels = 0).
uint32_t level_count(const SamplingOptions& options);

// Samples `surface` with R. Runs on `backend` (GPU: one submission per
// RelaxOptions::check_every iterations). A level that reaches its cap adds a warning.
// With `times`, adds the wall time of sample() to stage "sample" and that of level k
// (SamplingGrid::levels[k]) to stage indexed_stage("level", k).
SamplingGrid sample(const SampledSurface& surface, const SamplingOptions& options, Backend backend,
                    StageTimes* times = nullptr);

// A relaxed grid kept for later (the prepare cache, host/pipeline/prepare_cache.h): the
// samples as the relaxation left them (float, exactly SamplingGrid::uv), what each level
// did, and the key of every option and the backend that made it.
struct GridSamples {
  std::string key;                  // grid_key() of the options and backend
  uint32_t resolution = 0;          // N
  std::vector<glm::vec2> uv;        // N*N samples
  std::vector<LevelReport> levels;  // the relaxation's levels
  // N*N: each sample's triangle of the surface and barycentrics, as the grid had them (so a
  // grid rebuilt from these samples needs no point location); empty: located again.
  std::vector<Location> locations;
  // Per vertex of the surface: its triangle of the grid (SamplingGrid::triangles()) and
  // barycentrics, for inverse sampling; empty: located again by the edit session.
  std::vector<Location> vertices;
};

// Canonical text of everything that changes a grid: the mode, N and every
// relaxation option (not check_every, which only paces GPU submissions), and the
// backend (the GPU grid agrees with the CPU one to a tolerance, not bit for bit).
std::string grid_key(const SamplingOptions& options, Backend backend);

// The kept form of a grid (made with `options` on `backend`).
GridSamples keep_grid(const SamplingGrid& grid, const SamplingOptions& options, Backend backend);

// Whether kept locations (GridSamples::locations or ::vertices) are there for `points`
// points: true when there is one per point, each naming one of `triangles` triangles (or
// kNoTriangle, where `may_miss`) with finite barycentrics; false when none are kept. Throws
// InputError naming `what` ("sample", "vertex") and the index otherwise.
bool kept_locations_fit(std::span<const Location> kept, std::size_t points, std::size_t triangles,
                        const char* what, bool may_miss);

// A grid rebuilt from kept samples without relaxing: the kept locations (or, when
// there are none, the samples located in `surface`) and M's positions gathered at
// them. Throws InputError when the samples do not fit (another N, not finite,
// outside [0,1]^2, a location naming no triangle of `surface`).
// With `times`, adds its wall time to stage "sample".
SamplingGrid grid_from_samples(const SampledSurface& surface, const GridSamples& samples,
                               const SamplingOptions& options, Backend backend, StageTimes* times = nullptr);

// The surface prepared for the relaxation (normalized positions + D_M).
SurfaceData prepare_surface(const SampledSurface& surface);

// Original vertex density of paper Eq. 2 on the mesh: (n(i) + 1) / (|M| A(T(i)) / A(M)).
std::vector<double> vertex_density(const std::vector<glm::dvec3>& positions,
                                   const std::vector<glm::uvec3>& triangles);

// Gathers a per-vertex attribute of the surface's triangulation at located
// points (double precision, CPU): the edit pipeline evaluates M's, the
// proxy's and the edited proxy's positions at the samples with this.
std::vector<glm::dvec3> gather(std::span<const Location> locations, std::span<const glm::uvec3> triangles,
                               std::span<const glm::dvec3> vertex_values);

// Locates arbitrary uv points in any triangulation (CPU or GPU).
std::vector<Location> locate(std::span<const glm::dvec2> points, std::span<const glm::dvec2> uv,
                             std::span<const glm::uvec3> triangles, Backend backend);

}  // namespace meshwave::sampling
