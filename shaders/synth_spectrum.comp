#version 450
// Frequency synthesizer (paper §2 Eq. 1; DESIGN.md step 6), one invocation
// per cell (row, column) of the N x N coefficient array, all three channels:
//
//   out = g_M * original + g_D * (edited - proxy)
//
// with the gains of the cell's (level, subband, channel) from table 0, then
// blended towards each region's table by the region's mask, box-filtered to
// the band's resolution (host/synth/region_mask.h). Mirrors
// meshwave::synth::SynthSpectrumPush (host/synth/synthesize_gpu_structs.h) and
// host/synth/synthesize.cpp (synthesize_spectrum_cpu).
layout(local_size_x = 16, local_size_y = 16) in;

layout(std430, binding = 0) writeonly buffer Out { float out_coefficients[]; };
layout(std430, binding = 1) readonly buffer Original { float original[]; };
layout(std430, binding = 2) readonly buffer Proxy { float proxy[]; };
layout(std430, binding = 3) readonly buffer Edited { float edited[]; };
// [table][level - 1][band][channel][g_M, g_D]; table 0 global, k = region k.
layout(std430, binding = 4) readonly buffer Gains { float gains[]; };
// [region][mask pyramid of levels 1..L], pyramid_size floats per region.
layout(std430, binding = 5) readonly buffer Masks { float masks[]; };

layout(push_constant) uniform Push {
  uint resolution;
  uint levels;
  uint region_count;
  uint pyramid_size;
  uint channel_stride;
  uint row_stride;
  uint column_stride;
  uint unused;
} pc;

void main() {
  const uint column = gl_GlobalInvocationID.x;
  const uint row = gl_GlobalInvocationID.y;
  const uint n = pc.resolution;
  if (column >= n || row >= n) return;

  // Level, band and position inside the band (Mallat layout).
  const uint coarsest = n >> pc.levels;
  const uint m = max(row, column);
  uint level, band, band_row, band_column;
  if (m < coarsest) {
    level = pc.levels;
    band = 0u;  // LL
    band_row = row;
    band_column = column;
  } else {
    const uint h = 1u << uint(findMSB(m));
    level = uint(findMSB(n)) - uint(findMSB(h));
    const bool low_rows = row < h, low_columns = column < h;
    band = low_rows ? 1u : (low_columns ? 2u : 3u);  // HL, LH, HH
    band_row = low_rows ? row : row - h;
    band_column = low_columns ? column : column - h;
  }

  const uint entry = ((level - 1u) * 4u + band) * 3u;  // [level][band][channel 0]
  const uint table_size = pc.levels * 4u * 3u * 2u;
  vec2 g[3];
  for (uint c = 0u; c < 3u; ++c) g[c] = vec2(gains[(entry + c) * 2u], gains[(entry + c) * 2u + 1u]);

  if (pc.region_count > 0u) {
    const uint side = n >> level;
    const uint h_prev = n >> (level - 1u);
    const uint level_offset = (n * n - h_prev * h_prev) / 3u;
    const uint cell = level_offset + band_row * side + band_column;
    for (uint k = 0u; k < pc.region_count; ++k) {
      const float weight = masks[k * pc.pyramid_size + cell];
      if (weight == 0.0) continue;
      const uint base = (k + 1u) * table_size;
      for (uint c = 0u; c < 3u; ++c) {
        const vec2 region_gain = vec2(gains[base + (entry + c) * 2u], gains[base + (entry + c) * 2u + 1u]);
        g[c] = g[c] + weight * (region_gain - g[c]);
      }
    }
  }

  const uint cell_index = row * pc.row_stride + column * pc.column_stride;
  for (uint c = 0u; c < 3u; ++c) {
    const uint i = cell_index + c * pc.channel_stride;
    out_coefficients[i] = g[c].x * original[i] + g[c].y * (edited[i] - proxy[i]);
  }
}
