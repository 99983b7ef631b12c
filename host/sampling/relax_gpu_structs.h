// Host mirrors of the relaxation kernels' state and push constants (shaders/sampling_common.glsl
// RelaxState and SAMPLING_PUSH_RELAX; relax.h). std430: only 4-byte scalars and explicit
// padding; the static_asserts fail the build when one side changes and the other does not.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshwave::sampling {

// State of one relaxation level on the GPU; read back between chunks of iterations.
struct SamplingRelaxState {
  uint32_t status;         // 0 running, 1 stopped on the criterion, 2 on the cap, 3 stalled
  uint32_t iterations;     // relaxation steps taken
  uint32_t max_step_bits;  // float bits of the largest |step| of the last step (uv units)
  uint32_t checks;         // stop-criterion evaluations so far
  float mean_density;      // mean of the unnormalized sample density q/A_q
  float mean_target;       // mean of the original vertex density D_M at the samples (zhou)
  float mean_log_weight;   // mean of log(W r^beta) (geometric-mean normalization)
  float error;             // stop criterion at the last check
  float first_error;       // stop criterion at the first check
  float best_error;        // stall detection: the last criterion that improved by stall_improvement
  uint32_t best_check;     // the check at which it was reached
  uint32_t arrived;        // subgroups done with their partial (shaders/sampling_finish.glsl)
  float pad[4];
};
static_assert(sizeof(SamplingRelaxState) == 64);

// Push constants shared by sampling_cell_area/density/weights/finish/relax.comp: the parameters
// of one relaxation level, which the CPU reference reads as well. relax_push() (relax.h) fills
// every field from RelaxOptions and the level except the two that select a dispatch (stage,
// colour).
struct SamplingRelaxPush {
  uint32_t n;               // grid is n x n samples
  uint32_t mode;            // 0 corrected (adaptive, zhou), 1 literal (paper Eq. 2/5/9)
  uint32_t zhou_target;     // 1: target follows D_M (zhou), 0: uniform
  uint32_t stage;           // sampling_finish.comp: 0 density means, 1 weights + stop
  float lambda;             // step length factor
  float beta;               // exponent of the integrating weight update
  float p_relative;         // p / mean density
  float epsilon;            // stop threshold of the criterion
  float log_clip;           // |log W| bound
  float rho_max;            // bound of the stretch ratio rho (0: rho = 1)
  uint32_t max_halvings;    // step halvings tried against a fold
  uint32_t cap;             // iteration cap of this level
  uint32_t partial_count;   // finish: workgroups of the density/weights dispatch (x subgroups = partials)
  float step_tolerance;     // literal mode: stop when the max step is below this (uv)
  uint32_t patch_side;      // density: patch density on patch_side^2 area texels (0: chord quads)
  uint32_t patch_samples;   // density: k x k area-density samples per cell
  uint32_t stall_window;    // finish: stop (status 3) after this many checks without improvement (0: never)
  float stall_improvement;  // finish: an improvement is a criterion below best * (1 - this)
  uint32_t colour;          // sampling_relax.comp: the colour (x + y) mod 3 of this pass
  // sampling_relax.comp re-locates the samples it moves (sampling_locate.glsl): the bucket
  // grid and walk length of the surface's LocateIndex, as in SamplingLocatePush.
  uint32_t max_walk;
  uint32_t grid_size;
  float origin_x, origin_y;
  float cell_w, cell_h;
  // sampling_relax.comp: per-sample step control (RelaxOptions::step_shrink; 0: off).
  float step_shrink;
  float step_grow;
  float step_scale_min;
  uint32_t step_control_after;  // ... in the level's iterations after this many (state.iterations > it)
  uint32_t pad1;
};
static_assert(sizeof(SamplingRelaxPush) == 120);
static_assert(offsetof(SamplingRelaxPush, step_shrink) == 100);

}  // namespace meshwave::sampling
