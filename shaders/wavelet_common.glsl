// Shared by the wavelet shaders: the polyphase taps and boundary mode as
// specialization constants (meshwave::wavelet::PolyphaseTaps, host/wavelet/dwt.h),
// the index extension, and the push constants (meshwave::wavelet::WaveletLevelPush,
// host/wavelet/dwt_gpu_structs.h).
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

// Where the bands of one level lie (meshwave::wavelet::WaveletLevelPush), in floats.
layout(push_constant) uniform Push {
  uint n;                      // side of the plain band; the subbands have side n/2
  uint block_shift;            // log2(n / 16) (fused passes)
  uint plain_offset;           // the plain band (forward: input; inverse: output)
  uint plain_stride;
  uint plain_channel_stride;
  uint low_offset;             // the LL band (forward: output; inverse: input)
  uint low_stride;
  uint low_channel_stride;
  uint detail_stride;          // N, the side of the Mallat coefficient array
  uint detail_channel_stride;  // N * N
  uint pad0;
  uint pad1;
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

// ---- the fused one-level passes (wavelet_{forward,inverse}_fused.comp) ----
// An invocation computes a strip of 16 columns x STRIP_ROWS rows of its
// level's output, walking down the strip two output rows (one pair) per
// step. Output pair i (rows 2i, 2i + 1 of the strip) needs input rows
// 2i - 4 .. 2i + 5 (taps m in [-4, 4]; the family's zero taps fold away).
// The invocation keeps the last WINDOW_ROWS input rows, each filtered along x
// into four vec4, in registers: a step shifts the window by two rows,
// fetches and filters the two new rows, and filters the window along y.
// Every index and tap is a constant in the loop body (nothing in scratch
// arrays); all data-dependent reads are vec4 texel fetches, all writes vec4 (or 64-bit)
// stores; each input row is read once per strip (plus an 8-row halo).
// (Unrolling a whole turn of a ring buffer instead of shifting saves ~5 % of
// the instructions but triples the SPIR-V, and the validation layer then
// takes over a second per pipeline.)
#define STRIP_ROWS 64
#define WINDOW_ROWS 10

// The strip of a fused pass's invocation: n the side of the plain band (h the subbands'),
// column block k of blocks_x (16 plain columns each), rows y0 .. y0 + STRIP_ROWS of strip b
// (the invocation returns past the last strip), `pairs` output row pairs per strip, channel
// c; left/right: the first/last column block (whose windows wrap around).
#define FUSED_STRIP_COORDINATES()                                       \
  const int n = int(pc.n), h = n >> 1;                                  \
  const int blocks_x = n >> 4;                                          \
  const int block = int(gl_GlobalInvocationID.x);                       \
  const int k = block & (blocks_x - 1), b = block >> pc.block_shift;   \
  const int y0 = STRIP_ROWS * b;                                        \
  if (y0 >= n) return;                                                  \
  const int pairs = min(STRIP_ROWS, n) >> 1;                            \
  const uint c = gl_GlobalInvocationID.z;                               \
  const bool left = k == 0, right = k == blocks_x - 1;

// The column filter of output row parity T (even_tap: window rows 0..8; odd_tap:
// rows 1..9) on component vec4 q of the window W.
#define COLUMN(T, W, o, q)                                                                          \
  (T(0) * W[(o)][q] + T(1) * W[(o) + 1][q] + T(2) * W[(o) + 2][q] + T(3) * W[(o) + 3][q] +           \
   T(4) * W[(o) + 4][q] + T(5) * W[(o) + 5][q] + T(6) * W[(o) + 6][q] + T(7) * W[(o) + 7][q] +       \
   T(8) * W[(o) + 8][q])
#define SHIFT_ROW(r) W[r][0] = W[(r) + 2][0]; W[r][1] = W[(r) + 2][1]; W[r][2] = W[(r) + 2][2]; W[r][3] = W[(r) + 2][3];
#define SHIFT_WINDOW SHIFT_ROW(0) SHIFT_ROW(1) SHIFT_ROW(2) SHIFT_ROW(3) SHIFT_ROW(4) SHIFT_ROW(5) SHIFT_ROW(6) SHIFT_ROW(7)

// How the fused passes store a vec4 (WIDE_STORES is set by their .comp):
// as two 64-bit integers holding the float bits (needs shaderInt64 and
// GL_EXT_shader_explicit_arithmetic_types_int64), or as a vec4. The bits are
// moved unchanged either way.
#if WIDE_STORES
#define STORED_VEC4 u64vec2
#define STORE_VEC4(v) u64vec2(packUint2x32(floatBitsToUint((v).xy)), packUint2x32(floatBitsToUint((v).zw)))
#else
#define STORED_VEC4 vec4
#define STORE_VEC4(v) (v)
#endif
