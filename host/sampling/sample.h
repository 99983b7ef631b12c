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
// SamplingOptions::patch_density and docs/SAMPLING.md "Convergence"). Each level stops on the paper's
// Eq. 3 on the quad density (|R|^-1 sum |D - T| / mean D < epsilon) or on its cap.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/sampling/equalize.h"
#include "host/sampling/locate.h"
#include "host/sampling/relax.h"

namespace meshwave::sampling {

enum class SamplingMode { regular, zhou, adaptive, adaptive_literal };

// The name a user types for the mode (host/pipeline/option_names.h parses it).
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
  // adaptive: equalize the density by the flow of host/sampling/equalize.h (the default: it
  // reaches the criterion at N = 128..512 where the relaxation ended on its cap,
  // docs/SAMPLING.md "The flow"); false: the relaxation below, coarse to fine.
  bool flow = true;
  // The flow's options (its epsilon is `epsilon` below).
  EqualizeOptions flow_options;
  // Number of coarse-to-fine levels (N / 2^(levels-1) ... N); 0: automatic,
  // from a 16 x 16 grid up (levels = log2(N / 16) + 1: 3 at N = 64, 6 at N = 512).
  uint32_t levels = 0;
  // Coarse levels relax on the patch density (the cell's surface area as the
  // finest regular grid sees it, host/sampling/area_density.h) instead of the
  // chord quad over 4 far-apart corners; the finest level always uses the
  // quad density of the stop criterion. false: every level on chord quads.
  bool patch_density = true;
  // Patch density: k x k area-density samples per coarse cell.
  uint32_t patch_samples = 2;
  // Coarse levels (all but the finest) also stop when their criterion has not
  // fallen below (1 - coarse_stall_improvement) x its best for
  // coarse_stall_window iterations: they only seed the next level, and some
  // surfaces cannot be made uniform to epsilon at 16^2 (0: no stall stop).
  uint32_t coarse_stall_window = 50;
  double coarse_stall_improvement = 0.02;
  // Coarse levels of the corrected modes also stop after this many iterations,
  // a stop like the stall (no warning). Run longer, the integrating weights
  // wind up where a coarse grid cannot meet the target: on SheenCloth the 16^2
  // level had log W at its clip after ~400 iterations and the 32^2 level's
  // first two steps tripled its criterion (docs/SAMPLING.md "Convergence").
  // 0, or not below iteration_cap: coarse levels have iteration_cap too.
  uint32_t coarse_iteration_cap = 200;
  // Step factor lambda of u <- u + lambda du (0.5 is a safe fallback, ~1.5x slower).
  double lambda = 1.0;
  // Exponent beta of the integrating weight update W <- W r^beta / geomean.
  double beta = 0.1;
  // p of Eq. 5 relative to the mean density (p = 0.1 mean D).
  double p_relative = 0.1;
  // Stop threshold epsilon of the criterion |R|^-1 sum |D - T| / mean D.
  double epsilon = 0.005;
  // W is clipped to [1/weight_clip, weight_clip].
  double weight_clip = 100.0;
  // Bound of the stretch ratio rho_ij = |v_j - v_i| / |J (u_j - u_i)|; 0 uses rho = 1.
  double rho_max = 4.0;
  // Halvings of a step that would fold a grid triangle before it is dropped.
  uint32_t max_halvings = 4;
  // Per-sample step control on the finest level of the corrected modes (docs/SAMPLING.md
  // "Step control"): each sample scales its step by its own factor s in [step_scale_min, 1];
  // after each step s is multiplied by step_grow - (step_grow - step_shrink) max(0, -cos t),
  // t the turn from the sample's previous step: a reversal multiplies it by step_shrink, a turn
  // of 90 degrees or less by step_grow. It damps the period-2 oscillation of samples in strongly
  // anisotropic triangles, with which SimpleSparseAccessor's 64^2 level never stopped (0.0088 on
  // the cap). 0: off.
  double step_shrink = 0.2;
  // The factor's growth after a step that turns by 90 degrees or less.
  double step_grow = 1.1;
  // Lower bound of a sample's step factor.
  double step_scale_min = 0.2;
  // The control starts after this many iterations of the finest level (every factor 1 before):
  // a level that converges in a few steps runs as without it (SheenCloth's 512^2 level: 3
  // iterations, 4 with the control from the first step).
  uint32_t step_control_after = 10;
  // Iteration cap per level.
  uint32_t iteration_cap = 1500;
  // adaptive-literal: stop when the largest step is below this fraction of a cell.
  double literal_step_tolerance = 0.01;
  // GPU: relaxation cycles recorded per submission between state read-backs.
  uint32_t check_every = 25;
  // GPU backend: levels with a grid side below this run on the CPU reference
  // (the same function): small levels are latency-bound on lavapipe (a 32^2
  // iteration, 8 dispatches, took 1.28 ms against 0.15-0.6 ms for the whole
  // CPU iteration; docs/BENCHMARKS.md "Sampling"). 0: every level on the GPU.
  uint32_t gpu_min_resolution = 64;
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
  Backend backend = Backend::cpu;  // where this level ran (SamplingOptions::gpu_min_resolution)
  double ms = 0;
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
  double ms = 0;                      // wall time of sample()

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
// check_every iterations). A level that reaches its cap adds a warning.
SamplingGrid sample(const SampledSurface& surface, const SamplingOptions& options, Backend backend);

// A relaxed grid kept for later (the prepare cache, host/pipeline/prepare_cache.h): the
// samples as the relaxation left them (float, exactly SamplingGrid::uv), what each level
// did, and the key of every option and the backend that made it.
struct GridSamples {
  std::string key;                  // grid_key() of the options and backend
  uint32_t resolution = 0;          // N
  std::vector<glm::vec2> uv;        // N*N samples
  std::vector<LevelReport> levels;  // the relaxation's levels
};

// Canonical text of everything that changes a grid: the mode, N and every
// relaxation option (not check_every, which only paces GPU submissions), and the
// backend (the GPU grid agrees with the CPU one to a tolerance, not bit for bit).
std::string grid_key(const SamplingOptions& options, Backend backend);

// The kept form of a grid (made with `options` on `backend`).
GridSamples keep_grid(const SamplingGrid& grid, const SamplingOptions& options, Backend backend);

// A grid rebuilt from kept samples without relaxing: the samples located in
// `surface` and M's positions gathered at them. Throws InputError when the
// samples do not fit (another N, not finite, outside [0,1]^2).
SamplingGrid grid_from_samples(const SampledSurface& surface, const GridSamples& samples,
                               const SamplingOptions& options, Backend backend);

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
