// Forward DWT, one whole level (n >= 16) in one pass: rows then columns of
// a strip of 16 x STRIP_ROWS outputs per invocation (wavelet_common.glsl).
// Input: the plain n x n band through an RGBA32F texel view (binding 0; the
// signal at level 1, the previous level's LL band after). Output: the HL, LH,
// HH bands straight into the Mallat array (binding 1) and the LL band
// (binding 2: a scratch band read by the next level, or the Mallat array at
// the last level). The input and the outputs never overlap, so there is no
// in-place hazard between workgroups.
//   row filter:    y[p] = sum_m T[p % 2][m] x[ext(p + m)]   (8 low, 8 high per row)
//   column filter: the same along y on the row outputs.
// Invocation: column block k (interleaved columns 16k .. 16k+16) and strip
// b (rows STRIP_ROWS b ..) of channel gl_GlobalInvocationID.z.
// Included by wavelet_forward_fused.comp (WIDE_STORES 1: 64-bit stores, two
// floats per stored component; llvmpipe stores every component of every lane
// separately, so this halves the work of the stores) and
// wavelet_forward_fused_vec4.comp (WIDE_STORES 0, for devices without
// shaderInt64).
layout(local_size_x = 64) in;
#include "wavelet_common.glsl"

layout(binding = 0) uniform samplerBuffer plain;  // RGBA32F
layout(std430, binding = 1) writeonly buffer Coefficients4 { STORED_VEC4 coefficients4[]; };
layout(std430, binding = 2) writeonly buffer Low4 { STORED_VEC4 low4[]; };

// Texel holding columns x .. x+3 (x a multiple of 4, possibly outside the
// band): periodic wrap; for the mirror any texel in the band (the window is
// fixed up in registers).
int window_texel(int x, int n) {
  return (SYMMETRIC == 0 ? (x & (n - 1)) : clamp(x, 0, n - 4)) >> 2;
}

// The row filter on the window w[i] = x[16k - 4 + i] (texels a .. f),
// mirrored at the band's left / right edge in symmetric mode: low outputs
// 0..3, 4..7 in R0, R1, high outputs in R2, R3.
void filter_row(vec4 a, vec4 b, vec4 c, vec4 d, vec4 e, vec4 f, bool left, bool right, out vec4 R0,
                out vec4 R1, out vec4 R2, out vec4 R3) {
  float w[24] = float[24](a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c.x, c.y, c.z, c.w, d.x, d.y, d.z, d.w,
                          e.x, e.y, e.z, e.w, f.x, f.y, f.z, f.w);
  if (SYMMETRIC != 0) {  // x[-i] = x[i] at the left, x[n-1+i] = x[n-1-i] at the right
    w[0] = left ? w[8] : w[0];
    w[1] = left ? w[7] : w[1];
    w[2] = left ? w[6] : w[2];
    w[3] = left ? w[5] : w[3];
    w[20] = right ? w[18] : w[20];
    w[21] = right ? w[17] : w[21];
    w[22] = right ? w[16] : w[22];
    w[23] = right ? w[15] : w[23];
  }
  R0 = vec4(FIR(even_tap, w, 0), FIR(even_tap, w, 2), FIR(even_tap, w, 4), FIR(even_tap, w, 6));
  R1 = vec4(FIR(even_tap, w, 8), FIR(even_tap, w, 10), FIR(even_tap, w, 12), FIR(even_tap, w, 14));
  R2 = vec4(FIR(odd_tap, w, 1), FIR(odd_tap, w, 3), FIR(odd_tap, w, 5), FIR(odd_tap, w, 7));
  R3 = vec4(FIR(odd_tap, w, 9), FIR(odd_tap, w, 11), FIR(odd_tap, w, 13), FIR(odd_tap, w, 15));
}

void main() {
  FUSED_STRIP_COORDINATES()

  // Window w[i] = x[16k - 4 + i], i in [0, 24): six texels per row.
  const int plane = int(pc.plain_offset + c * pc.plain_channel_stride) >> 2;
  const int stride4 = int(pc.plain_stride) >> 2;
  const int x0 = 16 * k - 4;
  const int t0 = window_texel(x0, n), t1 = window_texel(x0 + 4, n), t2 = window_texel(x0 + 8, n),
            t3 = window_texel(x0 + 12, n), t4 = window_texel(x0 + 16, n), t5 = window_texel(x0 + 20, n);
#define FETCH_ROW(y, r)                                                                                   \
  {                                                                                                       \
    const int row = plane + extend_near(y, n) * stride4;                                                  \
    filter_row(texelFetch(plain, row + t0), texelFetch(plain, row + t1), texelFetch(plain, row + t2),     \
               texelFetch(plain, row + t3), texelFetch(plain, row + t4), texelFetch(plain, row + t5),     \
               left, right, W[r][0], W[r][1], W[r][2], W[r][3]);                                          \
  }

  // Outputs: low row ky = y0/2 + i: LL at columns 8k.., HL at h + 8k..;
  // high row h + ky: LH, HH.
  const int low0 = int(pc.low_offset + c * pc.low_channel_stride) / 4 + 2 * k;
  const int low_stride4 = int(pc.low_stride) >> 2;
  const int detail0 = int(c * pc.detail_channel_stride) / 4 + 2 * k;
  const int detail_stride4 = int(pc.detail_stride) >> 2;
  const int high4 = h >> 2;

  vec4 W[WINDOW_ROWS][4];  // W[r] = input row y0 + 2i - 4 + r filtered along x
  for (int i = -4; i < 0; ++i) {  // rows y0 - 4 .. y0 + 3 into W[2..9]
    SHIFT_WINDOW
    FETCH_ROW(y0 + 2 * i + 4, 8)
    FETCH_ROW(y0 + 2 * i + 5, 9)
  }
  for (int i = 0; i < pairs; ++i) {
    SHIFT_WINDOW
    FETCH_ROW(y0 + 2 * i + 4, 8)
    FETCH_ROW(y0 + 2 * i + 5, 9)
    const int ky = (y0 >> 1) + i;
    const int lo = low0 + ky * low_stride4, hl = detail0 + ky * detail_stride4 + high4;
    low4[lo] = STORE_VEC4(COLUMN(even_tap, W, 0, 0));
    low4[lo + 1] = STORE_VEC4(COLUMN(even_tap, W, 0, 1));
    coefficients4[hl] = STORE_VEC4(COLUMN(even_tap, W, 0, 2));
    coefficients4[hl + 1] = STORE_VEC4(COLUMN(even_tap, W, 0, 3));
    const int lh = detail0 + (h + ky) * detail_stride4, hh = lh + high4;
    coefficients4[lh] = STORE_VEC4(COLUMN(odd_tap, W, 1, 0));
    coefficients4[lh + 1] = STORE_VEC4(COLUMN(odd_tap, W, 1, 1));
    coefficients4[hh] = STORE_VEC4(COLUMN(odd_tap, W, 1, 2));
    coefficients4[hh + 1] = STORE_VEC4(COLUMN(odd_tap, W, 1, 3));
  }
}
