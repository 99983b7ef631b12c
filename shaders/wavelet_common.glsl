// Shared by the wavelet shaders: the polyphase taps and boundary mode as
// specialization constants (meshwave::wavelet::PolyphaseTaps, host/wavelet/dwt.h),
// the index extension, and the push constants (meshwave::gpu::WaveletLevelPush).
//   forward y[p] = sum_m T[p % 2][m] x[ext(p + m)]   (y interleaved: y[2k] low, y[2k+1] high)
//   inverse x[q] = sum_m T[q % 2][m] y[ext(q + m)]
#define MAX_RADIUS 4

layout(constant_id = 0) const int RADIUS = 4;
layout(constant_id = 1) const float E0 = 0.0;
layout(constant_id = 2) const float E1 = 0.0;
layout(constant_id = 3) const float E2 = 0.0;
layout(constant_id = 4) const float E3 = 0.0;
layout(constant_id = 5) const float E4 = 0.0;
layout(constant_id = 6) const float E5 = 0.0;
layout(constant_id = 7) const float E6 = 0.0;
layout(constant_id = 8) const float E7 = 0.0;
layout(constant_id = 9) const float E8 = 0.0;
layout(constant_id = 10) const float O0 = 0.0;
layout(constant_id = 11) const float O1 = 0.0;
layout(constant_id = 12) const float O2 = 0.0;
layout(constant_id = 13) const float O3 = 0.0;
layout(constant_id = 14) const float O4 = 0.0;
layout(constant_id = 15) const float O5 = 0.0;
layout(constant_id = 16) const float O6 = 0.0;
layout(constant_id = 17) const float O7 = 0.0;
layout(constant_id = 18) const float O8 = 0.0;
layout(constant_id = 19) const int SYMMETRIC = 0;  // 0: periodization, 1: whole-sample mirror

layout(push_constant) uniform Push {
  uint n;                      // side of the plain band (even); the bands have side n/2
  uint plain_stride;           // row stride of `plain`, in floats
  uint plain_channel_stride;   // channel stride of `plain`
  uint low_stride;
  uint low_channel_stride;
  uint detail_stride;          // N, the side of the coefficient array
  uint detail_channel_stride;  // N * N
  uint pad;
} pc;

// Tap m + MAX_RADIUS of the even / odd phase; the loops calling these have
// constant bounds, so after unrolling every call folds to a constant.
float even_tap(int i) {
  switch (i) {
    case 0: return E0; case 1: return E1; case 2: return E2; case 3: return E3; case 4: return E4;
    case 5: return E5; case 6: return E6; case 7: return E7; default: return E8;
  }
}
float odd_tap(int i) {
  switch (i) {
    case 0: return O0; case 1: return O1; case 2: return O2; case 3: return O3; case 4: return O4;
    case 5: return O5; case 6: return O6; case 7: return O7; default: return O8;
  }
}

// The tap of phase `parity` at m + MAX_RADIUS (both constant after unrolling).
float tap(int parity, int i) { return parity == 0 ? even_tap(i) : odd_tap(i); }

// Index i of a band of side n extended by the boundary mode: periodic, or
// whole-sample mirror (x[-i] = x[i], x[n-1+i] = x[n-1-i]).
int extend(int i, int n) {
  if (SYMMETRIC == 0) return i & (n - 1);  // n is a power of two
  const int period = 2 * n - 2;
  int j = i % period;
  if (j < 0) j += period;
  return j < n ? j : period - j;
}


// Index k of the low / high band (side h) of an interleaved sequence of side
// n = 2h extended by the mode (one reflection: k in [-h, 2h)). Interleaved
// index 2k is low k, 2k + 1 is high k; the whole-sample mirror keeps parity.
int extend_low(int k, int h) {
  if (SYMMETRIC == 0) return k & (h - 1);
  return k < 0 ? -k : (k >= h ? 2 * h - 1 - k : k);
}
int extend_high(int k, int h) {
  if (SYMMETRIC == 0) return k & (h - 1);
  return k < 0 ? -k - 1 : (k >= h ? 2 * h - 2 - k : k);
}

// The 9-tap polyphase filter of phase `T` (even_tap or odd_tap) on w[o .. o+8],
// o a literal: every index and tap is a constant, so nothing is left in
// arrays (llvmpipe would otherwise keep dynamically indexed arrays in
// per-lane scratch memory); taps beyond the family's radius are zero and fold.
#define FIR(T, w, o)                                                                  \
  (T(0) * w[(o)] + T(1) * w[(o) + 1] + T(2) * w[(o) + 2] + T(3) * w[(o) + 3] +        \
   T(4) * w[(o) + 4] + T(5) * w[(o) + 5] + T(6) * w[(o) + 6] + T(7) * w[(o) + 7] +    \
   T(8) * w[(o) + 8])
#define UNROLL8(F) F(0) F(1) F(2) F(3) F(4) F(5) F(6) F(7)
#define UNROLL12(F) UNROLL8(F) F(8) F(9) F(10) F(11)
#define UNROLL24(F) UNROLL12(F) F(12) F(13) F(14) F(15) F(16) F(17) F(18) F(19) F(20) F(21) F(22) F(23)

// The row and column passes compute 16 outputs per invocation from a window
// of 24 inputs w[0..24) starting 4 before the first output; only
// w[4 - RADIUS .. 20 + RADIUS) are read (the rest meet zero taps).
#define OUTPUTS 16
#define WINDOW_USED(i) ((i) >= MAX_RADIUS - RADIUS && (i) < OUTPUTS + MAX_RADIUS + RADIUS)

// extend() for bands of side n >= 8 with a halo of at most 4 (one reflection,
// no integer division).
int extend_near(int i, int n) {
  if (SYMMETRIC == 0) return i & (n - 1);
  return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i);
}
