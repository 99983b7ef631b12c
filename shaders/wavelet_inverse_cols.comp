#version 450
// Inverse DWT, column pass of one level (n >= 16): each invocation rebuilds
// 16 consecutive rows of 4 adjacent columns (vec4) from the window of
// interleaved coefficient rows (low rows ky from LL | HL, high rows h + ky
// from LH | HH of the Mallat array `source`), into `rows` (columns still
// split into low [0, n/2) and high halves). Then wavelet_inverse_rows.comp.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 32, local_size_y = 8) in;
#include "wavelet_common.glsl"

layout(std430, binding = 0) writeonly buffer Rows4 { vec4 rows4[]; };  // n x n, compact
layout(std430, binding = 1) readonly buffer Source4 { vec4 source4[]; };

void main() {
  const int n = int(pc.n), h = n >> 1;
  const int col = 4 * int(gl_GlobalInvocationID.x), k = int(gl_GlobalInvocationID.y);
  const uint c = gl_GlobalInvocationID.z;
  if (col >= n || OUTPUTS * k >= n) return;
  const uint d = c * pc.detail_channel_stride + uint(col);
  // w[i] = interleaved row 16k - 4 + i: even i -> low row 8k - 2 + i/2, odd i -> high row.
  vec4 w[24];
#define PAIR_LOAD(j)                                                                                        \
  w[2 * (j)] = WINDOW_USED(2 * (j))                                                                         \
      ? source4[(d + uint(extend_low(8 * k - 2 + (j), h)) * pc.detail_stride) >> 2] : vec4(0.0);            \
  w[2 * (j) + 1] = WINDOW_USED(2 * (j) + 1)                                                                 \
      ? source4[(d + uint(h + extend_high(8 * k - 2 + (j), h)) * pc.detail_stride) >> 2] : vec4(0.0);
  UNROLL12(PAIR_LOAD)
  const uint dst = (c * uint(n * n) + uint(OUTPUTS * k * n + col)) >> 2;
  const uint step = uint(n) >> 2;
#define STORE_ROWS(t)                                        \
  rows4[dst + (2 * (t)) * step] = FIR(even_tap, w, 2 * (t)); \
  rows4[dst + (2 * (t) + 1) * step] = FIR(odd_tap, w, 2 * (t) + 1);
  UNROLL8(STORE_ROWS)
}
