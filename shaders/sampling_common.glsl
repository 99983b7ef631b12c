// Shared declarations of the sampling kernels (host mirrors in
// host/sampling/locate_gpu_structs.h and relax_gpu_structs.h). Grid sample (x, y) of an n x n
// grid has index y*n + x; cell (x, y) is split along its diagonal
// (x,y)-(x+1,y+1) into the counter-clockwise triangles (a,b,c) and (a,c,d),
// a=(x,y), b=(x+1,y), c=(x+1,y+1), d=(x,y+1).

struct Location {
  uint triangle;  // 0xffffffff: none
  float b0;
  float b1;
  float b2;
};

struct RelaxState {
  uint status;         // 0 running, 1 stopped on criterion, 2 stopped on cap
  uint iterations;
  uint max_step_bits;
  uint checks;
  float mean_density;
  float mean_target;
  float mean_log_weight;
  float error;
  float first_error;
  float best_error;    // coarse-level stall detection: the best criterion that improved enough
  uint best_check;     // the check at which it was reached
  uint arrived;        // subgroups that stored their partial (sampling_finish.glsl)
  float pad[4];
};

#define SAMPLING_PUSH_RELAX        \
  layout(push_constant) uniform Push { \
    uint n;                        \
    uint mode;                     \
    uint zhou_target;              \
    uint stage;                    \
    float lambda;                  \
    float beta;                    \
    float p_relative;              \
    float epsilon;                 \
    float log_clip;                \
    float rho_max;                 \
    uint max_halvings;             \
    uint cap;                      \
    uint partial_count;            \
    float step_tolerance;          \
    uint patch_side;               \
    uint patch_samples;            \
    uint stall_window;             \
    float stall_improvement;       \
    uint colour;                   \
    uint max_walk;                 \
    uint grid_size;                \
    float origin_x;                \
    float origin_y;                \
    float cell_w;                  \
    float cell_h;                  \
    float step_shrink;             \
    float step_grow;               \
    float step_scale_min;          \
    uint step_control_after;       \
    uint pad1;                     \
  } pc;

#ifdef SAMPLING_SUBGROUP_PARTIALS
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require

// The partial sum of a vec2 over each subgroup (llvmpipe: 8 lanes), stored
// at partials[workgroup * gl_NumSubgroups + subgroup] by its elected lane.
// No shared memory and no barrier: on llvmpipe every barrier() of a
// 256-invocation workgroup switches its 32 coroutines (8 lanes each); a
// version with two more barriers per workgroup doubled the 512^2 density and
// weights kernels (docs/BENCHMARKS.md "Sampling"), far more than the partials
// cost to sum.
// The partials buffer is declared by the including shader.
uint subgroup_partial_index() { return gl_WorkGroupID.x * gl_NumSubgroups + gl_SubgroupID; }
#endif

// 2D cross product (twice the signed area of (0, a, b)).
float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// The relaxation's Gauss-Seidel passes run over one colour (x + y) mod 3 of an
// n x n grid at a time, the colour's samples packed into consecutive
// invocations (so that llvmpipe's 8-lane groups hold no idle lanes of other
// colours): ceil(n / 3) invocations per row, invocation k is row k / per_row,
// the (k % per_row)-th sample of that row whose x has (x + y) mod 3 == colour.
// Returns the sample index, or 0xffffffff past the row's end or the grid.
// Host mirror: colour_sample in host/sampling/kernels.h.
uint colour_sample(uint k, uint n, uint colour) {
  const uint per_row = (n + 2u) / 3u;
  const uint y = k / per_row;
  const uint x = (colour + 3u - y % 3u) % 3u + 3u * (k % per_row);
  if (y >= n || x >= n) return 0xffffffffu;
  return y * n + x;
}
