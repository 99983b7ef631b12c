// Inverse DWT, one whole level (n >= 16) in one pass: a strip of 16 x
// STRIP_ROWS plain outputs per invocation (wavelet_common.glsl). Input: the
// LL band through an RGBA32F texel view (binding 1: the Mallat array at the
// coarsest level, the scratch band the previous pass wrote after) and the
// details HL, LH, HH of the Mallat array (binding 2, RGBA32F). Output: the
// plain n x n band (binding 0: the signal at level 1, a scratch band after),
// which never overlaps the inputs.
//   x[q] = sum_m T[q % 2][m] y[ext(q + m)], y interleaved (y[2k] low, y[2k+1] high),
// first along each interleaved row (low row ky: LL | HL, high row: LH | HH),
// then along the columns of the rebuilt rows.
// Invocation: column block k (plain columns 16k .. 16k+16) and strip b
// (rows STRIP_ROWS b ..) of channel gl_GlobalInvocationID.z.
// Included by wavelet_inverse_fused.comp (WIDE_STORES 1: 64-bit stores) and
// wavelet_inverse_fused_vec4.comp (WIDE_STORES 0, for devices without
// shaderInt64); see wavelet_forward_fused.glsl.
layout(local_size_x = 64) in;
#include "wavelet_common.glsl"

layout(std430, binding = 0) writeonly buffer Plain4 { STORED_VEC4 plain4[]; };
layout(binding = 1) uniform samplerBuffer low;     // RGBA32F
layout(binding = 2) uniform samplerBuffer detail;  // RGBA32F

// Texel t of a band of side h (columns 4t .. 4t+3, t possibly outside):
// periodic wrap; for the mirror any texel in the band (fixed up in registers).
int band_texel(int t, int h) {
  return SYMMETRIC == 0 ? (t & ((h >> 2) - 1)) : clamp(t, 0, (h >> 2) - 1);
}

// The row filter of one interleaved row: L[e], H[e] are low / high columns
// 8k - 4 + e (texels L0..L3, H0..H3), mirrored at the band's edges in
// symmetric mode; the window w[i] = y[16k - 4 + i] interleaves them from
// column 8k - 2; R0..R3 get the 16 rebuilt samples 16k .. 16k+16.
void filter_row(vec4 L0, vec4 L1, vec4 L2, vec4 L3, vec4 H0, vec4 H1, vec4 H2, vec4 H3, bool left,
                bool right, out vec4 R0, out vec4 R1, out vec4 R2, out vec4 R3) {
  float L[16] = float[16](L0.x, L0.y, L0.z, L0.w, L1.x, L1.y, L1.z, L1.w, L2.x, L2.y, L2.z, L2.w, L3.x,
                          L3.y, L3.z, L3.w);
  float H[16] = float[16](H0.x, H0.y, H0.z, H0.w, H1.x, H1.y, H1.z, H1.w, H2.x, H2.y, H2.z, H2.w, H3.x,
                          H3.y, H3.z, H3.w);
  if (SYMMETRIC != 0) {  // low[-i] = low[i], high[-i] = high[i-1]; low[h-1+i] = low[h-1-i], high[h+i] = high[h-2-i]
    L[3] = left ? L[5] : L[3];
    L[2] = left ? L[6] : L[2];
    H[3] = left ? H[4] : H[3];
    H[2] = left ? H[5] : H[2];
    L[12] = right ? L[11] : L[12];
    L[13] = right ? L[10] : L[13];
    H[12] = right ? H[10] : H[12];
    H[13] = right ? H[9] : H[13];
  }
  float w[24];
#define INTERLEAVE(j)  \
  w[2 * (j)] = L[(j) + 2]; \
  w[2 * (j) + 1] = H[(j) + 2];
  UNROLL12(INTERLEAVE)
  R0 = vec4(FIR(even_tap, w, 0), FIR(odd_tap, w, 1), FIR(even_tap, w, 2), FIR(odd_tap, w, 3));
  R1 = vec4(FIR(even_tap, w, 4), FIR(odd_tap, w, 5), FIR(even_tap, w, 6), FIR(odd_tap, w, 7));
  R2 = vec4(FIR(even_tap, w, 8), FIR(odd_tap, w, 9), FIR(even_tap, w, 10), FIR(odd_tap, w, 11));
  R3 = vec4(FIR(even_tap, w, 12), FIR(odd_tap, w, 13), FIR(even_tap, w, 14), FIR(odd_tap, w, 15));
}

void main() {
  FUSED_STRIP_COORDINATES()

  // Band columns 8k - 4 .. 8k + 12: texels 2k - 1 .. 2k + 2 of each half.
  const int t0 = band_texel(2 * k - 1, h), t1 = band_texel(2 * k, h), t2 = band_texel(2 * k + 1, h),
            t3 = band_texel(2 * k + 2, h);
  const int high4 = h >> 2;
  const int low0 = int(pc.low_offset + c * pc.low_channel_stride) >> 2;
  const int low_stride4 = int(pc.low_stride) >> 2;
  const int detail0 = int(c * pc.detail_channel_stride) >> 2;
  const int detail_stride4 = int(pc.detail_stride) >> 2;
  const int plain0 = int(pc.plain_offset + c * pc.plain_channel_stride) / 4 + 4 * k;
  const int plain_stride4 = int(pc.plain_stride) >> 2;

  // Interleaved row 2(y0/2 + j) is low row ky = ext(y0/2 + j) of LL | HL, row
  // 2(y0/2 + j) + 1 the high row h + ky of LH | HH: into window rows 8 and 9.
#define FETCH_ROWS(j)                                                                                    \
  {                                                                                                      \
    const int ky = extend_low((y0 >> 1) + (j), h);                                                       \
    const int lrow = low0 + ky * low_stride4, hrow = detail0 + ky * detail_stride4 + high4;              \
    filter_row(texelFetch(low, lrow + t0), texelFetch(low, lrow + t1), texelFetch(low, lrow + t2),       \
               texelFetch(low, lrow + t3), texelFetch(detail, hrow + t0), texelFetch(detail, hrow + t1), \
               texelFetch(detail, hrow + t2), texelFetch(detail, hrow + t3), left, right, W[8][0],       \
               W[8][1], W[8][2], W[8][3]);                                                               \
    const int kh = extend_high((y0 >> 1) + (j), h);                                                      \
    const int lrow2 = detail0 + (h + kh) * detail_stride4, hrow2 = lrow2 + high4;                        \
    filter_row(texelFetch(detail, lrow2 + t0), texelFetch(detail, lrow2 + t1),                           \
               texelFetch(detail, lrow2 + t2), texelFetch(detail, lrow2 + t3),                           \
               texelFetch(detail, hrow2 + t0), texelFetch(detail, hrow2 + t1),                           \
               texelFetch(detail, hrow2 + t2), texelFetch(detail, hrow2 + t3), left, right, W[9][0],     \
               W[9][1], W[9][2], W[9][3]);                                                               \
  }

  vec4 W[WINDOW_ROWS][4];  // W[r] = interleaved row y0 + 2i - 4 + r filtered along x
  for (int i = -4; i < 0; ++i) {  // interleaved rows y0 - 4 .. y0 + 3 into W[2..9]
    SHIFT_WINDOW
    FETCH_ROWS(i + 2)
  }
  for (int i = 0; i < pairs; ++i) {
    SHIFT_WINDOW
    FETCH_ROWS(i + 2)
    const int o = plain0 + (y0 + 2 * i) * plain_stride4, o2 = o + plain_stride4;
    plain4[o] = STORE_VEC4(COLUMN(even_tap, W, 0, 0));
    plain4[o + 1] = STORE_VEC4(COLUMN(even_tap, W, 0, 1));
    plain4[o + 2] = STORE_VEC4(COLUMN(even_tap, W, 0, 2));
    plain4[o + 3] = STORE_VEC4(COLUMN(even_tap, W, 0, 3));
    plain4[o2] = STORE_VEC4(COLUMN(odd_tap, W, 1, 0));
    plain4[o2 + 1] = STORE_VEC4(COLUMN(odd_tap, W, 1, 1));
    plain4[o2 + 2] = STORE_VEC4(COLUMN(odd_tap, W, 1, 2));
    plain4[o2 + 3] = STORE_VEC4(COLUMN(odd_tap, W, 1, 3));
  }
}
