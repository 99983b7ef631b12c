// Shared declarations of the sampling kernels (host mirrors in
// host/gpu/shader_structs.h, sampling section). Grid sample (x, y) of an n x n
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
  float pad[5];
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
    uint pad0;                     \
    uint pad1;                     \
  } pc;

#ifdef SAMPLING_WORKGROUP_SUM
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require

// Workgroup sum of a vec2 (256 invocations): subgroupAdd within each subgroup
// (llvmpipe: 8 lanes), then the first subgroup adds the subgroup partials —
// one barrier instead of a 256-wide shared tree with 8.
shared vec2 subgroup_sums[256];
vec2 workgroup_sum(vec2 value) {
  const vec2 sub = subgroupAdd(value);
  if (subgroupElect()) subgroup_sums[gl_SubgroupID] = sub;
  barrier();
  vec2 total = vec2(0.0);
  if (gl_SubgroupID == 0u) {
    vec2 mine = vec2(0.0);
    for (uint k = gl_SubgroupInvocationID; k < gl_NumSubgroups; k += gl_SubgroupSize) mine += subgroup_sums[k];
    total = subgroupAdd(mine);
  }
  return total;  // valid in subgroup 0
}
#endif

// 2D cross product (twice the signed area of (0, a, b)).
float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }
