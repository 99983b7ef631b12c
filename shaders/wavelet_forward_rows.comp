#version 450
// Forward DWT, row pass of one level (n >= 16): each invocation filters 16
// consecutive samples of one row into 8 low and 8 high values, stored as two
// vec4 each into the row's low half [0, n/2) and high half [n/2, n) of
// `rows`. The window is read with scalar loads of exactly the samples the
// family's taps reach (llvmpipe's cost is per loaded component). Then
// wavelet_forward_cols.comp.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x = 16, local_size_y = 16) in;
#include "wavelet_common.glsl"

layout(std430, binding = 0) readonly buffer Plain { float plain[]; };
layout(std430, binding = 1) writeonly buffer Rows4 { vec4 rows4[]; };  // n x n, compact

void main() {
  const int n = int(pc.n), h = n >> 1;
  const int k = int(gl_GlobalInvocationID.x), row = int(gl_GlobalInvocationID.y);
  const uint c = gl_GlobalInvocationID.z;
  if (OUTPUTS * k >= n || row >= n) return;
  const uint base = c * pc.plain_channel_stride + uint(row) * pc.plain_stride;
  const int x0 = OUTPUTS * k - MAX_RADIUS;  // w[i] = x[x0 + i]
  float w[24];
#define LOAD(i) w[i] = WINDOW_USED(i) ? plain[base + uint(extend_near(x0 + (i), n))] : 0.0;
  UNROLL24(LOAD)
  const uint lo = (c * uint(n * n) + uint(row * n + 8 * k)) >> 2, hi = lo + uint(h >> 2);
  rows4[lo] = vec4(FIR(even_tap, w, 0), FIR(even_tap, w, 2), FIR(even_tap, w, 4), FIR(even_tap, w, 6));
  rows4[lo + 1] = vec4(FIR(even_tap, w, 8), FIR(even_tap, w, 10), FIR(even_tap, w, 12), FIR(even_tap, w, 14));
  rows4[hi] = vec4(FIR(odd_tap, w, 1), FIR(odd_tap, w, 3), FIR(odd_tap, w, 5), FIR(odd_tap, w, 7));
  rows4[hi + 1] = vec4(FIR(odd_tap, w, 9), FIR(odd_tap, w, 11), FIR(odd_tap, w, 13), FIR(odd_tap, w, 15));
}
