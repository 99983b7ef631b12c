#version 450
// The deformation term of the frequency synthesizer alone (paper §2 Eq. 1;
// DESIGN.md step 6), for the edit pipeline's linear form
// (host/synth/synthesize.h, synthesize_deformation_cpu):
//
//   out = g_D * deformation        (deformation = f_M'i - f_Mi)
//
// with g_D of the cell's (level, subband, channel) from table 0, blended
// towards each region's table by the region's mask, box-filtered to the
// band's resolution (host/synth/region_mask.h), exactly as
// shaders/synth_spectrum.comp blends its gains.
//
// On llvmpipe a buffer load whose address differs between invocations is a
// per-lane loop, an invocation-invariant one a single load, and a texel
// fetch one vector gather. So: an invocation handles 4 consecutive columns
// of a row, read as one RGBA32F texel per channel; and since a 16 x 16 tile
// of bands of side >= 16 lies inside one band (band sides are powers of two),
// there the level and band follow from gl_WorkGroupID alone and the gain
// loads are invariant; only the top-left tile, which holds the bands of side
// < 16, finds them per cell. Needs planar-like storage: column stride 1, row
// and channel strides multiples of 4. Mirrors meshwave::synth::SynthSpectrumPush
// (host/synth/synthesize_gpu_structs.h).
layout(local_size_x = 64) in;  // a 16 x 16 tile: 4 columns x 16 rows of invocations

layout(std430, binding = 0) writeonly buffer Out { float out_coefficients[]; };
layout(binding = 1) uniform samplerBuffer deformation;  // RGBA32F: 4 consecutive floats per texel
// g_D as RGBA32F texels [table][level - 1][band] = (x, y, z, unused); table 0
// global, k = region k (GpuSynthesizer's deformation gain table).
layout(binding = 2) uniform samplerBuffer gains;
// [region][mask pyramid of levels 1..L], pyramid_size floats per region.
layout(std430, binding = 3) readonly buffer Masks { float masks[]; };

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

const uint kTile = 16u;

// g_D of `table` at (level, band), channels x, y, z.
vec3 deformation_gains(uint table, uint level, uint band) {
  return texelFetch(gains, int((table * pc.levels + level - 1u) * 4u + band)).xyz;
}

// Level, band and position inside the band of cell (row, column) (Mallat layout).
void site(uint row, uint column, out uint level, out uint band, out uint band_row, out uint band_column) {
  const uint n = pc.resolution;
  const uint m = max(row, column);
  if (m < (n >> pc.levels)) {
    level = pc.levels;
    band = 0u;  // LL
    band_row = row;
    band_column = column;
    return;
  }
  const uint h = 1u << uint(findMSB(m));
  level = uint(findMSB(n)) - uint(findMSB(h));
  const bool low_rows = row < h, low_columns = column < h;
  band = low_rows ? 1u : (low_columns ? 2u : 3u);  // HL, LH, HH
  band_row = low_rows ? row : row - h;
  band_column = low_columns ? column : column - h;
}

// The gains at the cell, the regions blended in by their mask pyramids.
vec3 blended_gains(vec3 g, uint level, uint band, uint band_row, uint band_column) {
  const uint n = pc.resolution;
  const uint side = n >> level;
  const uint h_prev = n >> (level - 1u);
  const uint cell = (n * n - h_prev * h_prev) / 3u + band_row * side + band_column;
  for (uint k = 0u; k < pc.region_count; ++k) {
    const vec3 region_gain = deformation_gains(k + 1u, level, band);
    const float weight = masks[k * pc.pyramid_size + cell];
    g += weight * (region_gain - g);
  }
  return g;
}

void main() {
  const uint n = pc.resolution;
  const uint column0 = gl_WorkGroupID.x * kTile + (gl_LocalInvocationIndex & 3u) * 4u;
  const uint row = gl_WorkGroupID.y * kTile + (gl_LocalInvocationIndex >> 2u);
  if (column0 >= n || row >= n) return;

  const uint tile_row = gl_WorkGroupID.y * kTile, tile_column = gl_WorkGroupID.x * kTile;
  vec3 g[4];
  if (max(tile_row, tile_column) < kTile && (n >> pc.levels) < kTile) {
    // The top-left tile holds bands of side < 16: per cell.
    for (uint k = 0u; k < 4u; ++k) {
      uint level, band, band_row, band_column;
      site(row, column0 + k, level, band, band_row, band_column);
      g[k] = deformation_gains(0u, level, band);
      if (pc.region_count > 0u) g[k] = blended_gains(g[k], level, band, band_row, band_column);
    }
  } else {
    // The whole tile lies in one band: level and band from the tile.
    uint level, band, unused_row, unused_column;
    site(tile_row, tile_column, level, band, unused_row, unused_column);
    const vec3 tile_gains = deformation_gains(0u, level, band);
    const uint h = n >> level;
    const uint band_row = (band == 2u || band == 3u) ? row - h : row;
    const uint band_column = (band == 1u || band == 3u) ? column0 - h : column0;
    for (uint k = 0u; k < 4u; ++k)
      g[k] = pc.region_count > 0u ? blended_gains(tile_gains, level, band, band_row, band_column + k) : tile_gains;
  }

  const uint cell_index = row * pc.row_stride + column0;
  for (uint c = 0u; c < 3u; ++c) {
    const uint i = cell_index + c * pc.channel_stride;
    const vec4 f = texelFetch(deformation, int(i >> 2u));
    out_coefficients[i] = g[0][c] * f.x;
    out_coefficients[i + 1u] = g[1][c] * f.y;
    out_coefficients[i + 2u] = g[2][c] * f.z;
    out_coefficients[i + 3u] = g[3][c] * f.w;
  }
}
