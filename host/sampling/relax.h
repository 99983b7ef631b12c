// One level of the sampling-grid relaxation (DESIGN.md §4; paper §3 Eq. 3-9,
// corrected): the schedule that both backends run, cycle by cycle:
//   cell areas, density -> means (shaders/sampling_cell_area.comp, sampling_density.comp,
//                                 sampling_finish.comp stage 0 or the last subgroup, sampling_finish.glsl)
//   weights  -> stop criterion   (shaders/sampling_weights.comp, finish stage 1)
//   for colour c = (x + y) mod 3 = 0, 1, 2 (Gauss-Seidel by colour; DESIGN.md's update is
//   Jacobi, see docs/SAMPLING.md "Colour passes"):
//     the step of c's samples from the grid as the previous colours left it (scaled by each
//     sample's step factor where RelaxOptions::step_shrink > 0); the samples that
//     moved are re-located and their 3D points gathered (sampling_relax.comp,
//     sampling_locate.glsl)
// The GPU records check_every cycles per submission; the state on the GPU
// stops every kernel once the criterion or the cap is reached, so nothing
// runs past the stop and the host only reads 64 bytes between submissions.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <span>
#include <vector>

#include "host/gpu/context.h"
#include "host/sampling/area_density.h"
#include "host/sampling/locate.h"
#include "host/sampling/relax_gpu_structs.h"

namespace meshwave::sampling {

// The surface the grid samples: P's triangulation prepared for location, and
// per vertex (x, y, z, D_M) in float, positions normalized to a unit
// bounding-box diagonal, D_M the original vertex density (paper Eq. 2).
struct GpuSurface;  // relax.cpp
struct SurfaceData {
  LocateIndex index;
  std::vector<glm::vec4> vertex_values;
  // sigma as the finest regular grid sees it (area_density.h); needed by
  // levels with patch_density, empty otherwise.
  AreaDensityRaster finest_area_density;
  // GPU: `index` and `vertex_values` as uploaded by the first relax_level_gpu,
  // reused by the next levels (each upload allocates and zeroes the buffers;
  // docs/BENCHMARKS.md "Sampling"). Filled on first use; rebuilt when the context or
  // the sizes differ, so change index or vertex_values only with a reset.
  mutable std::shared_ptr<const GpuSurface> gpu_cache;
};

// The relaxation's options: the coarse-to-fine levels of sample() (zhou, adaptive-literal, and
// adaptive without the flow or where the flow does not reach its criterion) and one level run
// directly (relax_level_cpu / relax_level_gpu). relax_push() turns them and a level into the
// kernels' parameters, the only place that does.
struct RelaxOptions {
  // Number of coarse-to-fine levels (N / 2^(levels-1) ... N); 0: automatic,
  // from a 16 x 16 grid up (levels = log2(N / 16) + 1: 3 at N = 64, 6 at N = 512).
  uint32_t levels = 0;
  // Coarse levels relax on the patch density (the cell's surface area as the
  // finest regular grid sees it, host/sampling/area_density.h) instead of the
  // chord quad over 4 far-apart corners; the finest level always uses the
  // quad density of the stop criterion. false: every level on chord quads.
  bool patch_density = true;
  // Patch density: k x k area-density samples per coarse cell (raster of 2k texels per cell side).
  uint32_t patch_samples = 2;
  // Coarse levels (all but the finest) also stop when their criterion has not
  // fallen below (1 - coarse_stall_improvement) x its best for
  // coarse_stall_window iterations: they only seed the next level, and some
  // surfaces cannot be made uniform to epsilon at 16^2 (0: no stall stop).
  uint32_t coarse_stall_window = 50;
  double coarse_stall_improvement = 0.02;
  // Coarse levels of the corrected modes also stop after this many iterations,
  // a stop like the stall (no warning). Run longer, the integrating weights
  // wind up where a coarse grid cannot meet the target (docs/SAMPLING.md "Colour passes
  // (Gauss-Seidel) and the coarse budget").
  // 0, or not below iteration_cap: coarse levels have iteration_cap too.
  uint32_t coarse_iteration_cap = 200;
  // Step factor lambda of u <- u + lambda du (0.5 is a safe fallback, slower: docs/SAMPLING.md).
  double lambda = 1.0;
  // Exponent beta of the integrating weight update W <- W r^beta / geomean.
  double beta = 0.1;
  // p of Eq. 5 relative to the mean density (p = 0.1 mean D).
  double p_relative = 0.1;
  // W is clipped to [1/weight_clip, weight_clip].
  double weight_clip = 100.0;
  // Bound of the stretch ratio rho_ij = |v_j - v_i| / |J (u_j - u_i)|; 0 uses rho = 1.
  double rho_max = 4.0;
  // Halvings of a step that would fold a grid triangle before it is dropped (also of the
  // untangling of an upsampled grid that folds).
  uint32_t max_halvings = 4;
  // Per-sample step control on the finest level of the corrected modes (docs/SAMPLING.md
  // "Step control"): each sample scales its step by its own factor s in [step_scale_min, 1];
  // after each step s is multiplied by step_grow - (step_grow - step_shrink) max(0, -cos t),
  // t the turn from the sample's previous step: a reversal multiplies it by step_shrink, a turn
  // of 90 degrees or less by step_grow. It damps the period-2 oscillation of samples in strongly
  // anisotropic triangles. 0: off.
  double step_shrink = 0.2;
  // The factor's growth after a step that turns by 90 degrees or less.
  double step_grow = 1.1;
  // Lower bound of a sample's step factor.
  double step_scale_min = 0.2;
  // The control starts after this many iterations of the finest level (every factor 1 before):
  // a level that converges in a few steps runs as without it.
  uint32_t step_control_after = 10;
  // Iteration cap per level.
  uint32_t iteration_cap = 1500;
  // adaptive-literal: stop when the largest step is below this fraction of a cell.
  double literal_step_tolerance = 0.01;
  // GPU: relaxation cycles recorded per submission between state read-backs.
  uint32_t check_every = 25;
  // GPU backend (sample()): levels with a grid side below this run on the CPU reference (the
  // same function): small levels are latency-bound (docs/BENCHMARKS.md "Sampling"). 0: every
  // level on the GPU.
  uint32_t gpu_min_resolution = 64;
  // GPU, small grids (the same function, fewer dispatches; docs/BENCHMARKS.md "Sampling").
  // Grids of at most fused_finish_max_samples samples: the last subgroup of the density /
  // weights dispatch sums the per-subgroup partials (an atomic per subgroup) instead of a
  // one-workgroup finish dispatch. At most inline_cells_max_samples: each sample computes its
  // cells' areas itself (4x the area work) instead of a cell-area dispatch.
  uint32_t fused_finish_max_samples = 64 * 64;
  uint32_t inline_cells_max_samples = 32 * 32;
};

// One level as sample() runs it: which grid, which mode, and its place in the schedule. Every
// field is the caller's to set (sample(): from SamplingOptions and the level's index).
struct RelaxLevel {
  uint32_t n = 0;            // grid side (at least 2)
  bool literal = false;      // adaptive-literal: the paper's Eq. 2/5/9 as printed (else corrected)
  bool zhou_target = false;  // zhou: the target density follows D_M (else uniform)
  // A coarse level, which only seeds the next: in the corrected modes it relaxes on the patch
  // density, may stop on the stall and has coarse_iteration_cap (RelaxOptions). false: the
  // finest level (quad density, step control).
  bool coarse = false;
  double epsilon = 0.0;  // stop threshold of the criterion (SamplingOptions::epsilon); 0: to the cap
};

// Whether `level` relaxes on the patch density (it then needs SurfaceData::finest_area_density):
// a coarse level of a corrected mode with RelaxOptions::patch_density.
bool uses_patch_density(const RelaxOptions& options, const RelaxLevel& level);

// The iteration cap of `level`: coarse_iteration_cap on a coarse level of a corrected mode when
// it is set and below iteration_cap (a budget: reaching it is a stop, not a failure), else
// iteration_cap.
uint32_t level_iteration_cap(const RelaxOptions& options, const RelaxLevel& level);

// The kernels' parameters of `level` on `surface` (every field but the dispatch selectors stage
// and colour, which the GPU sets per dispatch): what the GPU pushes and what the CPU reference
// reads, so both compute with the same float values.
SamplingRelaxPush relax_push(const RelaxOptions& options, const RelaxLevel& level,
                             const SurfaceData& surface);

struct RelaxResult {
  uint32_t iterations = 0;   // relaxation steps taken
  uint32_t status = 0;       // 1 stopped on its criterion, 2 stopped on the cap, 3 stalled
  float error = 0;           // stop criterion at the final grid
  float first_error = 0;     // stop criterion at the starting grid
  float max_step = 0;        // largest step of the last step taken (uv units)
  uint32_t submissions = 0;  // GPU submissions used
};

// CPU reference (single thread). `u` (n*n, index y*n + x) and `log_weight`
// are in/out; `locations` is in/out: in, where the first locate's walk of
// each sample starts (kNoTriangle: the bucket search); out, the final
// locations of u.
RelaxResult relax_level_cpu(std::span<glm::vec2> u, std::span<float> log_weight,
                            std::span<Location> locations, const SurfaceData& surface,
                            const RelaxOptions& options, const RelaxLevel& level);
// GPU, same function and signature plus the context.
RelaxResult relax_level_gpu(gpu::Context& context, std::span<glm::vec2> u, std::span<float> log_weight,
                            std::span<Location> locations, const SurfaceData& surface,
                            const RelaxOptions& options, const RelaxLevel& level);

}  // namespace meshwave::sampling
