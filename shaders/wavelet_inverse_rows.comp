#version 450
// Inverse DWT, row pass of one level (n >= 16): each invocation rebuilds 16
// consecutive samples of one row from the interleaved window of
// coefficients (low half [0, n/2) and high half of the row, scalar loads of
// exactly what the taps reach, the mode's extension at the edges) and
// stores four vec4 into `plain`.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 16, local_size_y = 16) in;
#include "wavelet_common.glsl"

layout(std430, binding = 0) writeonly buffer Plain4 { vec4 plain4[]; };
layout(std430, binding = 1) readonly buffer Rows { float rows[]; };  // n x n, compact

void main() {
  const int n = int(pc.n), h = n >> 1;
  const int k = int(gl_GlobalInvocationID.x), row = int(gl_GlobalInvocationID.y);
  const uint c = gl_GlobalInvocationID.z;
  if (OUTPUTS * k >= n || row >= n) return;
  const uint base = c * uint(n * n) + uint(row * n);
  // w[i] = interleaved coefficient 16k - 4 + i: even i -> low[8k - 2 + i/2], odd -> high[8k - 2 + i/2].
  float w[24];
#define PAIR_LOAD(j)                                                                                  \
  w[2 * (j)] = WINDOW_USED(2 * (j)) ? rows[base + uint(extend_low(8 * k - 2 + (j), h))] : 0.0;        \
  w[2 * (j) + 1] = WINDOW_USED(2 * (j) + 1) ? rows[base + uint(h + extend_high(8 * k - 2 + (j), h))] : 0.0;
  UNROLL12(PAIR_LOAD)
  const uint dst = (c * pc.plain_channel_stride + uint(row) * pc.plain_stride + uint(OUTPUTS * k)) >> 2;
#define STORE4(q)                                                                            \
  plain4[dst + (q)] = vec4(FIR(even_tap, w, 4 * (q)), FIR(odd_tap, w, 4 * (q) + 1),            \
                           FIR(even_tap, w, 4 * (q) + 2), FIR(odd_tap, w, 4 * (q) + 3));
  STORE4(0) STORE4(1) STORE4(2) STORE4(3)
}
