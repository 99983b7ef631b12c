// Host mirrors of the push-constant and buffer structs the GLSL compute
// shaders declare, one section per stage, each with static_asserts on size
// and layout so a change on one side that is not made on the other fails the
// build. std430 rules: vec2 aligns to 8, vec3/vec4 to 16; structs here use
// only 4-byte scalars and explicit padding.
#pragma once

#include <cstddef>
#include <cstdint>

namespace meshwave::gpu {

// ---- gpu: reduce (shaders/gpu_reduce_sum.comp) -------------------------------
struct ReduceSumPush {
  uint32_t count;       // number of input values
  uint32_t per_thread;  // values each invocation sums before the tree
};
static_assert(sizeof(ReduceSumPush) == 8);

// Mirrors shaders/gpu_texel_gather.comp.
struct TexelGatherPush {
  uint32_t count;  // number of gathered values
};
static_assert(sizeof(TexelGatherPush) == 4);

// ---- sampling (shaders/sampling_*.comp) --------------------------------------
// Mirrors shaders/sampling_common.glsl.
// A located point: triangle index (UINT32_MAX = none) and its barycentric
// coordinates with respect to the triangle's vertices 0, 1, 2.
struct SamplingLocation {
  uint32_t triangle;
  float b0, b1, b2;
};
static_assert(sizeof(SamplingLocation) == 16);

// Push constants of sampling_locate.comp.
struct SamplingLocatePush {
  uint32_t count;            // number of points
  uint32_t grid_size;        // bucket grid is grid_size x grid_size cells
  float origin_x, origin_y;  // lower-left corner of the bucket grid in uv
  float cell_w, cell_h;      // size of one bucket cell in uv
  uint32_t use_hint;         // 1: walk from the triangle already in the location
  uint32_t max_walk;         // walk steps before falling back to the buckets
  uint32_t check_state;      // 1: do nothing when the relaxation state says stopped
  uint32_t pad0, pad1, pad2;
};
static_assert(sizeof(SamplingLocatePush) == 48);

// Push constants of sampling_gather.comp.
struct SamplingGatherPush {
  uint32_t count;        // number of located points
  uint32_t check_state;  // 1: do nothing when the relaxation state says stopped
};
static_assert(sizeof(SamplingGatherPush) == 8);

// State of one relaxation level on the GPU (shaders/sampling_common.glsl
// RelaxState); read back between chunks of iterations.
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

// Push constants shared by sampling_density/weights/finish/relax.comp.
struct SamplingRelaxPush {
  uint32_t n;               // grid is n x n samples
  uint32_t mode;            // 0 corrected (adaptive, zhou), 1 literal (paper Eq. 2/5/9)
  uint32_t zhou_target;     // 1: target follows D_M (zhou), 0: uniform
  uint32_t stage;           // sampling_finish.comp: 0 density means, 1 weights + stop
  float lambda;             // step length factor
  float beta;               // exponent of the integrating weight update
  float p_relative;         // p / mean density
  float epsilon;            // stop threshold of the criterion
  float log_clip;           // |log W| bound (log 100)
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
  // sampling_relax.comp: per-sample step control (RelaxParameters::step_shrink; 0: off).
  float step_shrink;
  float step_grow;
  float step_scale_min;
  uint32_t step_control_after;  // ... in the level's iterations after this many (state.iterations > it)
  uint32_t pad1;
};
static_assert(sizeof(SamplingRelaxPush) == 120);
static_assert(offsetof(SamplingRelaxPush, step_shrink) == 100);

// ---- wavelet (shaders/wavelet_*.comp) ----------------------------------------
// Every wavelet level pass (shaders/wavelet_common.glsl: the fused passes and the small-level
// tile): where the bands of one level lie. Offsets and strides in floats (multiples of 4 for the
// fused passes, which address vec4 texels).
struct WaveletLevelPush {
  uint32_t n;                      // side of the plain band; the subbands have side n/2
  uint32_t block_shift;            // fused passes (n >= 16): log2(n / 16), column blocks per strip row
  uint32_t plain_offset;           // first float of the plain band (forward: input; inverse: output)
  uint32_t plain_stride;           // its row stride
  uint32_t plain_channel_stride;   // its channel stride
  uint32_t low_offset;             // first float of the LL band (forward: output; inverse: input)
  uint32_t low_stride;             // its row stride
  uint32_t low_channel_stride;     // its channel stride
  uint32_t detail_stride;          // row stride of the Mallat coefficient array (N)
  uint32_t detail_channel_stride;  // its channel stride (N * N)
  uint32_t pad[2];
};
static_assert(sizeof(WaveletLevelPush) == 48);
static_assert(offsetof(WaveletLevelPush, detail_channel_stride) == 36);

// ---- wavelet signal (shaders/wavelet_signal_*.comp; host/wavelet/signal.*) ---
// shaders/wavelet_signal_coons.comp
struct WaveletCoonsPush {
  uint32_t resolution;  // N
};
static_assert(sizeof(WaveletCoonsPush) == 4);
// shaders/wavelet_signal_extend.comp
struct WaveletExtendPush {
  uint32_t resolution;  // N (the extended grid is 2N x 2N)
};
static_assert(sizeof(WaveletExtendPush) == 4);

// ---- synth (shaders/synth_*.comp) --------------------------------------------
// shaders/synth_spectrum.comp and shaders/synth_deformation.comp
struct SynthSpectrumPush {
  uint32_t resolution;      // N
  uint32_t levels;          // L
  uint32_t region_count;    // regions blended per coefficient (gain tables 1..region_count)
  uint32_t pyramid_size;    // floats of one region's mask pyramid
  uint32_t channel_stride;  // element index = channel*channel_stride + row*row_stride + col*column_stride
  uint32_t row_stride;
  uint32_t column_stride;
  uint32_t unused;
};
static_assert(sizeof(SynthSpectrumPush) == 32);
static_assert(offsetof(SynthSpectrumPush, channel_stride) == 16);
// shaders/synth_blend.comp
struct SynthBlendPush {
  uint32_t resolution;
  uint32_t channel_stride;
  uint32_t row_stride;
  uint32_t column_stride;
};
static_assert(sizeof(SynthBlendPush) == 16);

// ---- pipeline (shaders/pipeline_*.comp) --------------------------------------
// shaders/pipeline_gather.comp (host/pipeline/deformation_gather.h)
struct PipelineGatherPush {
  uint32_t count;  // samples
};
static_assert(sizeof(PipelineGatherPush) == 4);
// shaders/pipeline_displace.comp (host/pipeline/inverse_sampling.h)
struct PipelineDisplacePush {
  uint32_t count;       // vertices
  uint32_t resolution;  // N of the sampling grid
  uint32_t flags;         // bit 0: add the filter's offset signal; bit 1: add the patch signal
  uint32_t inverse_side;  // side of the inverse signal's grid (N, or 2N with the odd extension)
};
static_assert(sizeof(PipelineDisplacePush) == 16);

// ---- fourier (shaders/fourier_*.comp; host/fourier/fft.h) ------------------
// shaders/fourier_stockham.comp: one radix-2 pass over every line.
struct FourierPassPush {
  uint32_t n;               // line length (a power of two)
  uint32_t ns;              // sub-transform size of this pass: 1, 2, ..., n/2
  uint32_t element_stride;  // between neighbours along a line (1: rows, n: columns)
  uint32_t line_stride;     // between lines (n: rows, 1: columns)
  uint32_t lines;           // lines per channel
  uint32_t channel_stride;  // n * n
  float scale;              // factor on the output (1/n^2 on the inverse's last pass)
  uint32_t pad;
};
static_assert(sizeof(FourierPassPush) == 32);

// ---- render (shaders/render_*) -----------------------------------------------
// Push constants of render_mesh.vert/.frag: an orthographic camera and the
// shading switches (host/render/rasterize.h documents every field).
struct RenderPush {
  float center[4];      // world point at the viewport centre (xyz), w unused
  float right[4];       // camera right axis scaled to NDC: x_ndc = dot(p - center, right)
  float up[4];          // camera up axis scaled to NDC: y_ndc = -dot(p - center, up)
  float forward[4];     // view direction scaled to depth (xyz); w: depth offset
  float light[4];       // unit direction towards the light (world), w unused
  float wire_color[4];  // rgb of the wireframe overlay, a unused
  uint32_t flags;       // bit 0: smooth shading, bit 1: wireframe overlay
  float wire_width;     // wireframe line width in (supersampled) pixels
  uint32_t pad0, pad1;
};
static_assert(sizeof(RenderPush) == 112);
static_assert(offsetof(RenderPush, flags) == 96);

}  // namespace meshwave::gpu
