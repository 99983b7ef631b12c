#version 450
// One colour pass of a relaxation step (DESIGN.md §4; paper Eq. 4-7
// corrected). Corrected mode: w = r W (W = exp(clip(L - mean L))),
// c_ij = w_i + w_j over the 4 axis neighbours, rho_ij = min(rho_max,
// |v_j - v_i| / |J_T (u_j - u_i)|), du = sum c rho (u_j - u_i) / sum c.
// Literal mode (paper Eq. 9): tangent-plane step du = (J^T J)^-1 J^T
// (vbar - v_i), vbar the c-weighted mean of the 6 one-ring neighbours.
// Both: border samples slide along their side, corners stay. Corrected mode
// with pc.step_shrink > 0: each sample's step is scaled by its own factor
// (controlled_step, docs/SAMPLING.md "Step control").
// Gauss-Seidel by colour: a step is three passes, colour (x + y) mod 3 = 0, 1,
// 2 (pc.colour; this dispatch covers that colour's samples only, packed by
// colour_sample). No axis neighbour and no grid triangle has two vertices of
// one colour, so a pass reads only samples it does not write: each sample's
// step sees the uv, 3D points and locations that the previous colours' passes
// left, and its fold check sees its 6 grid triangles exactly as they will be —
// a step that would fold one is halved (max_halvings times) or not taken, so
// no step ever folds the grid. A sample that moved is re-located at once
// (sampling_locate.glsl, walking from its triangle) and its 3D point gathered.
// In place: writes the sample's uv, location, 3D point and log W, and the
// largest applied step length (atomic max on the float bits). The weights
// c_ij are the step's, computed once before the first pass
// (sampling_weights.comp).
// CPU reference: relax_sample in host/sampling/relax.cpp.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "sampling_common.glsl"

layout(local_size_x = 256) in;

// Literal mode (paper Eq. 9), a specialization constant (see sampling_density.comp).
layout(constant_id = 0) const bool kLiteral = false;

layout(std430, binding = 0) writeonly buffer UvOut { vec2 u_out[]; };  // the grid's uv, in place
layout(std430, binding = 1) writeonly buffer LogWeight { float log_weight[]; };
// Texel views (on llvmpipe a texelFetch at a per-invocation address is a
// vector gather, an SSBO load a per-lane loop): RG32F, RG32F, RGBA32F,
// RGBA32UI (Location), RG32F, R32UI, RGBA32F.
layout(binding = 2) uniform samplerBuffer u_in_texels;  // a view of binding 0's buffer
layout(binding = 3) uniform samplerBuffer ratio_log_texels;
layout(binding = 4) uniform samplerBuffer v_texels;  // a view of binding 10's buffer
layout(std430, binding = 5) buffer Locations { Location locations[]; };
layout(binding = 6) uniform samplerBuffer mesh_uv_texels;
layout(binding = 7) uniform usamplerBuffer mesh_triangle_texels;
layout(binding = 8) uniform samplerBuffer mesh_position_texels;
vec2 u_in(uint k) { return texelFetch(u_in_texels, int(k)).xy; }
vec2 ratio_log(uint k) { return texelFetch(ratio_log_texels, int(k)).xy; }
vec4 v(uint k) { return texelFetch(v_texels, int(k)); }
vec2 mesh_uv(uint k) { return texelFetch(mesh_uv_texels, int(k)).xy; }
uint mesh_triangles(uint k) { return texelFetch(mesh_triangle_texels, int(k)).x; }
vec4 mesh_positions(uint k) { return texelFetch(mesh_position_texels, int(k)); }
vec4 vertex_value(uint k) { return mesh_positions(k); }  // what sampling_locate.glsl gathers
layout(std430, binding = 9) buffer State { RelaxState state; };
layout(std430, binding = 10) writeonly buffer VOut { vec4 v_out[]; };  // the grid's 3D points
// The surface's locate index (sampling_locate.glsl): R32I, R32UI, R32UI.
layout(binding = 11) uniform isamplerBuffer adjacency_texels;
layout(binding = 12) uniform usamplerBuffer bucket_start_texels;
layout(binding = 13) uniform usamplerBuffer bucket_triangle_texels;
// Per-sample step control (pc.step_shrink > 0): the sample's previous step (xy) and 1 - its step
// factor (z; a zeroed buffer starts every factor at 1).
layout(std430, binding = 14) buffer StepMemory { vec4 step_memory[]; };

SAMPLING_PUSH_RELAX

// The step scaled by the sample's step factor, which shrinks when the step reverses the
// previous one and grows back otherwise (linearly in the cosine of the turn); mirrors
// controlled_step in host/sampling/relax.cpp.
vec2 controlled_step(uint i, vec2 step) {
  const vec4 memory = step_memory[i];
  const float previous_scale = 1.0 - memory.z;
  const float lengths = length(memory.xy) * length(step);
  const float cosine = lengths > 1e-30 ? dot(memory.xy, step) / lengths : 0.0;
  const float factor = pc.step_grow - (pc.step_grow - pc.step_shrink) * max(0.0, -cosine);
  const float scale = min(1.0, max(pc.step_scale_min, previous_scale * factor));
  const vec2 scaled = step * scale;
  step_memory[i] = vec4(scaled, 1.0 - scale, 0.0);
  return scaled;
}

float weight_of(uint j, float mean_log) {
  const vec2 rl = ratio_log(j);
  return rl.x * exp(clamp(rl.y - mean_log, -pc.log_clip, pc.log_clip));
}

vec2 guard_uv(int k) { return u_in(uint(k)); }
#include "sampling_fold_guard.glsl"
#include "sampling_locate.glsl"

void main() {
  const uint n = pc.n;
  const uint i = colour_sample(gl_GlobalInvocationID.x, n, pc.colour);
  if (i == 0xffffffffu) return;
  if (state.status != 0u) return;
  const float mean_log = state.mean_log_weight;
  const vec2 rl_i = ratio_log(i);
  const float log_w = clamp(rl_i.y - mean_log, -pc.log_clip, pc.log_clip);
  log_weight[i] = log_w;
  const float w_i = rl_i.x * exp(log_w);
  const int x = int(i % n), y = int(i / n), last = int(n) - 1;
  const vec2 u_i = u_in(i);
  const bool x_border = x == 0 || x == last, y_border = y == 0 || y == last;
  if (x_border && y_border) return;  // corners stay
  // Jacobian of S on the triangle that contains u_i (paper Eq. 7).
  vec3 ju = vec3(0.0), jv = vec3(0.0);
  bool jacobian = false;
  const uint l_triangle = locations[i].triangle;
  if (l_triangle != 0xffffffffu) {
    const uint t = 3u * l_triangle;
    const uint k0 = mesh_triangles(t), k1 = mesh_triangles(t + 1u), k2 = mesh_triangles(t + 2u);
    const vec2 p0 = mesh_uv(k0);
    const vec2 e1 = mesh_uv(k1) - p0, e2 = mesh_uv(k2) - p0;
    const vec3 q0 = mesh_positions(k0).xyz;
    const vec3 f1 = mesh_positions(k1).xyz - q0;
    const vec3 f2 = mesh_positions(k2).xyz - q0;
    const float det = cross2(e1, e2);
    if (det > 0.0) {
      ju = (f1 * e2.y - f2 * e1.y) / det;
      jv = (f2 * e1.x - f1 * e2.x) / det;
      jacobian = true;
    }
  }
  const vec3 v_i = v(i).xyz;
  vec2 delta = vec2(0.0);
  if (!kLiteral) {
    vec2 numerator = vec2(0.0);
    float denominator = 0.0;
    const ivec2 offsets[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
    for (int k = 0; k < 4; ++k) {
      const int xj = x + offsets[k].x, yj = y + offsets[k].y;
      if (xj < 0 || yj < 0 || xj > last || yj > last) continue;
      const uint j = uint(yj) * n + uint(xj);
      const float c = w_i + weight_of(j, mean_log);
      const vec2 du = u_in(j) - u_i;
      float rho = 1.0;
      if (pc.rho_max > 0.0 && jacobian) {
        const float linear = length(ju * du.x + jv * du.y);
        const float chord = length(v(j).xyz - v_i);
        if (linear > 1e-30) rho = min(pc.rho_max, chord / linear);
      }
      numerator += c * rho * du;
      denominator += c;
    }
    if (denominator > 0.0) delta = numerator / denominator;
  } else if (jacobian) {
    vec3 weighted = vec3(0.0);
    float denominator = 0.0;
    const ivec2 offsets[6] =
        ivec2[6](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1), ivec2(1, 1), ivec2(-1, -1));
    for (int k = 0; k < 6; ++k) {
      const int xj = x + offsets[k].x, yj = y + offsets[k].y;
      if (xj < 0 || yj < 0 || xj > last || yj > last) continue;
      const uint j = uint(yj) * n + uint(xj);
      const float c = w_i + weight_of(j, mean_log);
      weighted += c * v(j).xyz;
      denominator += c;
    }
    if (denominator > 0.0) {
      const vec3 g = weighted / denominator - v_i;
      const float a = dot(ju, ju), b = dot(ju, jv), d = dot(jv, jv);
      const vec2 rhs = vec2(dot(ju, g), dot(jv, g));
      const float det = a * d - b * b;
      if (det > 0.0) delta = vec2(d * rhs.x - b * rhs.y, a * rhs.y - b * rhs.x) / det;
    }
  }
  if (y_border) delta.y = 0.0;
  if (x_border) delta.x = 0.0;
  vec2 step = pc.lambda * delta;
  if (!kLiteral && pc.step_shrink > 0.0 && state.iterations > pc.step_control_after)
    step = controlled_step(i, step);
  const vec2 accepted = guarded_position(x, y, u_i, step);
  if (accepted != u_i) {
    u_out[i] = accepted;
    // Re-locate (walk from its triangle) and gather its 3D point; mirrors locate_one + gather_cpu.
    const Location l = locate_point(accepted, l_triangle, true);
    locations[i] = l;
    v_out[i] = gather_at(l);
  }
  // One atomic per subgroup (steps are >= 0: their float bits order as uints).
  const uint step_bits = subgroupMax(floatBitsToUint(length(accepted - u_i)));
  if (subgroupElect()) atomicMax(state.max_step_bits, step_bits);
}
