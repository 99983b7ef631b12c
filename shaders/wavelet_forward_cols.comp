#version 450
// Forward DWT, column pass of one level (n >= 16): each invocation filters 4
// adjacent columns (vec4) over 16 consecutive rows of the row pass's output
// into 8 low and 8 high rows, written straight to the Mallat layout in
// `coefficients` (row ky: LL | HL, row h + ky: LH | HH; the LL band stays in
// place for the next level).
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 32, local_size_y = 8) in;
#include "wavelet_common.glsl"

layout(std430, binding = 0) readonly buffer Rows4 { vec4 rows4[]; };  // n x n, compact
layout(std430, binding = 1) writeonly buffer Coefficients4 { vec4 coefficients4[]; };

void main() {
  const int n = int(pc.n), h = n >> 1;
  const int col = 4 * int(gl_GlobalInvocationID.x), k = int(gl_GlobalInvocationID.y);
  const uint c = gl_GlobalInvocationID.z;
  if (col >= n || OUTPUTS * k >= n) return;
  const uint in_base = c * uint(n * n) + uint(col);
  const int y0 = OUTPUTS * k - MAX_RADIUS;
  vec4 w[24];  // w[i] = row y0 + i (extended)
#define ROW_LOAD(i) w[i] = WINDOW_USED(i) ? rows4[(in_base + uint(extend_near(y0 + (i), n) * n)) >> 2] : vec4(0.0);
  UNROLL24(ROW_LOAD)
  const uint d = c * pc.detail_channel_stride;
  const uint top = (d + uint(8 * k) * pc.detail_stride + uint(col)) >> 2;         // row ky = 8k: LL | HL
  const uint bottom = (d + uint(h + 8 * k) * pc.detail_stride + uint(col)) >> 2;  // row h + ky: LH | HH
  const uint step = pc.detail_stride >> 2;
#define STORE_PAIR(t)                                          \
  coefficients4[top + (t) * step] = FIR(even_tap, w, 2 * (t)); \
  coefficients4[bottom + (t) * step] = FIR(odd_tap, w, 2 * (t) + 1);
  UNROLL8(STORE_PAIR)
}
