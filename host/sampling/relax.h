// One level of the sampling-grid relaxation (DESIGN.md §4; paper §3 Eq. 3-9,
// corrected): the schedule that both backends run, cycle by cycle:
//   cell areas, density -> means (shaders/sampling_cell_area.comp, sampling_density.comp,
//                                 sampling_finish.comp stage 0 or the last subgroup, sampling_finish.glsl)
//   weights  -> stop criterion   (shaders/sampling_weights.comp, finish stage 1)
//   for colour c = (x + y) mod 3 = 0, 1, 2 (Gauss-Seidel by colour; DESIGN.md's update is
//   Jacobi, see docs/SAMPLING.md "Colour passes"):
//     the step of c's samples from the grid as the previous colours left it (scaled by each
//     sample's step factor where RelaxParameters::step_shrink > 0); the samples that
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
  // reused by the next levels (on lavapipe each upload allocates and zeroes
  // ~4 MB for SheenCloth). Filled on first use; rebuilt when the context or
  // the sizes differ, so change index or vertex_values only with a reset.
  mutable std::shared_ptr<const GpuSurface> gpu_cache;
};

// Parameters of one level (SamplingOptions in sample.h documents each).
struct RelaxParameters {
  uint32_t n = 64;           // grid side
  bool literal = false;      // paper Eq. 2/5/9 as printed
  bool zhou_target = false;  // target density follows D_M
  float lambda = 1.0f;
  float beta = 0.1f;
  float p_relative = 0.1f;
  float epsilon = 0.005f;
  float log_clip = 4.60517019f;  // log(100)
  float rho_max = 4.0f;
  uint32_t max_halvings = 4;
  uint32_t cap = 1500;
  float step_tolerance = 1e-4f;  // literal mode stop on the largest step (uv units)
  uint32_t check_every = 25;     // GPU: cycles per submission
  // GPU, small grids (the same function, fewer dispatches; a dispatch costs ~0.05-0.1 ms on
  // lavapipe, docs/BENCHMARKS.md "Sampling"). Grids of at most fused_finish_max_samples samples:
  // the last subgroup of the density / weights dispatch sums the per-subgroup partials (an
  // atomic per subgroup) instead of a one-workgroup finish dispatch. At most
  // inline_cells_max_samples: each sample computes its cells' areas itself (4x the area work)
  // instead of a cell-area dispatch. Both measured on SheenCloth (lavapipe, 2 cores).
  uint32_t fused_finish_max_samples = 64 * 64;
  uint32_t inline_cells_max_samples = 32 * 32;
  // Corrected modes: the quad area is the cell's surface-patch area (uv area x
  // the area density sampled at the cell centre, host/sampling/area_density.h)
  // instead of the chord quad over its 4 corners (the coarse levels).
  bool patch_density = false;
  // Patch density: k x k area-density samples per cell (raster of 2k texels per cell side).
  uint32_t patch_samples = 2;
  // Stall stop (status 3) after stall_window iterations in which the criterion
  // never fell below (1 - stall_improvement) x its best; 0: never.
  uint32_t stall_window = 0;
  float stall_improvement = 0.02f;
  // Per-sample step control (corrected modes; SamplingOptions::step_shrink): each sample's
  // step is scaled by its own factor s in [step_scale_min, 1], which starts at 1 and after each
  // step is multiplied by step_grow - (step_grow - step_shrink) max(0, -cos t), t the turn
  // from the sample's previous step. 0: off (every s = 1).
  float step_shrink = 0.0f;
  float step_grow = 1.1f;
  float step_scale_min = 0.2f;
  // The control starts after this many iterations of the level (s = 1 before).
  uint32_t step_control_after = 10;
};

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
                            const RelaxParameters& parameters);
// GPU, same function and signature plus the context.
RelaxResult relax_level_gpu(gpu::Context& context, std::span<glm::vec2> u, std::span<float> log_weight,
                            std::span<Location> locations, const SurfaceData& surface,
                            const RelaxParameters& parameters);

}  // namespace meshwave::sampling
