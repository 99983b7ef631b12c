// One level of the separable 2D DWT (forward or inverse), fused: a workgroup
// loads a TILE x TILE block of the interleaved domain plus a RADIUS halo into
// shared memory (with the boundary mode's index extension), filters the rows,
// then the columns, and writes a 2x2 block per invocation. Included by
// wavelet_forward.comp (WAVELET_FORWARD 1) and wavelet_inverse.comp
// (WAVELET_FORWARD 0). Mirrors meshwave::wavelet::WaveletLevelPush
// (host/wavelet/dwt_gpu_structs.h); the taps are
// meshwave::wavelet::PolyphaseTaps (host/wavelet/dwt.h):
//   forward y[p] = sum_m T[p % 2][m] x[ext(p + m)]   (y interleaved: y[2k] low, y[2k+1] high)
//   inverse x[q] = sum_m T[q % 2][m] y[ext(q + m)]
// Buffers (planar channels, channel = gl_WorkGroupID.z):
//   0 `plain`:  the n x n band in natural order (forward: input; inverse: output)
//   1 `low`:    the LL band, (n/2) x (n/2)      (forward: output; inverse: input)
//   2 `detail`: the Mallat coefficient array holding HL, LH, HH of this level
// Used for the small last levels (n < 16, one workgroup per channel); the
// bands are at the push constants' offsets and never overlap (the host
// ping-pongs LL bands through scratch regions).
#define TILE 32
#define SPAN (TILE + 2 * MAX_RADIUS)

layout(local_size_x = 16, local_size_y = 16) in;

#include "wavelet_common.glsl"

#if WAVELET_FORWARD
layout(std430, binding = 0) readonly buffer Plain { float plain[]; };
layout(std430, binding = 1) writeonly buffer Low { float low[]; };
layout(std430, binding = 2) writeonly buffer Detail { float detail[]; };
#else
layout(std430, binding = 0) writeonly buffer Plain { float plain[]; };
layout(std430, binding = 1) readonly buffer Low { float low[]; };
layout(std430, binding = 2) readonly buffer Detail { float detail[]; };
#endif

shared float tile_in[SPAN][SPAN];
shared float tile_rows[SPAN][TILE];

// Interleaved-domain value (row qy, column qx) of the level's input, both in [0, n).
float load_input(uint c, int qy, int qx) {
#if WAVELET_FORWARD
  return plain[pc.plain_offset + c * pc.plain_channel_stride + uint(qy) * pc.plain_stride + uint(qx)];
#else
  const uint h = pc.n >> 1;
  const uint ky = uint(qy) >> 1, kx = uint(qx) >> 1;
  if (((qx | qy) & 1) == 0) return low[pc.low_offset + c * pc.low_channel_stride + ky * pc.low_stride + kx];
  const uint row = (qy & 1) == 1 ? h + ky : ky;
  const uint col = (qx & 1) == 1 ? h + kx : kx;
  return detail[c * pc.detail_channel_stride + row * pc.detail_stride + col];
#endif
}

void main() {
  const int n = int(pc.n);
  const uint c = gl_WorkGroupID.z;
  const int x0 = int(gl_WorkGroupID.x) * TILE;
  const int y0 = int(gl_WorkGroupID.y) * TILE;
  const int span = TILE + 2 * RADIUS;
  const int lid = int(gl_LocalInvocationIndex);

  for (int i = lid; i < span * span; i += 256) {
    const int ry = i / span, rx = i - ry * span;
    tile_in[ry][rx] = load_input(c, extend(y0 - RADIUS + ry, n), extend(x0 - RADIUS + rx, n));
  }
  barrier();

  // Rows: filtered value at (region row ry, tile column px).
  for (int i = lid; i < span * TILE; i += 256) {
    const int ry = i / TILE, px = i - ry * TILE;
    float sum = 0.0;
    if ((px & 1) == 0) {
      for (int m = -MAX_RADIUS; m <= MAX_RADIUS; ++m)
        if (abs(m) <= RADIUS) sum += even_tap(m + MAX_RADIUS) * tile_in[ry][px + m + RADIUS];
    } else {
      for (int m = -MAX_RADIUS; m <= MAX_RADIUS; ++m)
        if (abs(m) <= RADIUS) sum += odd_tap(m + MAX_RADIUS) * tile_in[ry][px + m + RADIUS];
    }
    tile_rows[ry][px] = sum;
  }
  barrier();

  // Columns: each invocation one 2x2 block of the tile.
  const int lx = int(gl_LocalInvocationID.x), ly = int(gl_LocalInvocationID.y);
  float v[2][2];
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      const int qy = 2 * ly + b, px = 2 * lx + a;
      float sum = 0.0;
      for (int m = -MAX_RADIUS; m <= MAX_RADIUS; ++m)
        if (abs(m) <= RADIUS)
          sum += tap(b, m + MAX_RADIUS) * tile_rows[qy + m + RADIUS][px];
      v[b][a] = sum;
    }

#if WAVELET_FORWARD
  const uint h = uint(n) >> 1;
  const uint kx = uint(x0 / 2 + lx), ky = uint(y0 / 2 + ly);
  if (kx >= h || ky >= h) return;
  const uint d = c * pc.detail_channel_stride;
  low[pc.low_offset + c * pc.low_channel_stride + ky * pc.low_stride + kx] = v[0][0];
  detail[d + ky * pc.detail_stride + h + kx] = v[0][1];
  detail[d + (h + ky) * pc.detail_stride + kx] = v[1][0];
  detail[d + (h + ky) * pc.detail_stride + h + kx] = v[1][1];
#else
  const int qx = x0 + 2 * lx, qy = y0 + 2 * ly;
  if (qx >= n || qy >= n) return;
  const uint base = pc.plain_offset + c * pc.plain_channel_stride + uint(qy) * pc.plain_stride + uint(qx);
  plain[base] = v[0][0];
  plain[base + 1] = v[0][1];
  plain[base + pc.plain_stride] = v[1][0];
  plain[base + pc.plain_stride + 1] = v[1][1];
#endif
}
