#version 450
// The odd extension of a geometry signal (host/wavelet/signal.h,
// odd_extension_cpu; DESIGN.md §5-7): the bilinear interpolant B of each
// channel's four corners is written to `patch` (N x N), and s - B, three
// planar N x N channels, is extended into three planar 2N x 2N ones, the real samples at rows and columns N/2 .. 3N/2 - 1,
// the band around them by point reflection about each border sample,
// x(-k) = 2 x(0) - x(k), separably; halfway across the band the reflections
// of the two opposite borders are blended with a smootherstep so the result
// is smooth and periodic. Each axis gives 1 term inside and 2 or 4 in the
// band (extension_terms), so an output sample is a sum of at most 16 input
// samples; inside, one. The input is read through an R32F texel view.
//
// An invocation computes one output column of 16 rows, every channel; a
// workgroup covers 64 columns x 16 rows (gl_WorkGroupID.y: the row block). Mirrors meshwave::gpu::WaveletExtendPush.
layout(local_size_x = 64) in;
const int kRows = 16;  // output rows per workgroup (host: kExtendRows)

layout(std430, binding = 0) writeonly buffer Extended { float extended[]; };
layout(std430, binding = 1) writeonly buffer Patch { float patch_values[]; };
layout(binding = 2) uniform samplerBuffer samples;  // R32F, planar 3 N^2

layout(push_constant) uniform Push {
  uint resolution;
} pc;

// One axis of the extension: extended index m is sum_k weight[k] * x[index[k]]
// (extension_terms on the host). Unused terms get weight 0 and index 0, so
// every loop below has a fixed trip count; the weights sum to 1.
void terms_of(int m, int n, out ivec4 index, out vec4 weight, out bool inside) {
  const int origin = n / 2, side = 2 * n;
  index = ivec4(0);
  weight = vec4(0.0);
  inside = m >= origin && m < origin + n;
  if (inside) {
    index.x = m - origin;
    weight.x = 1.0;
    return;
  }
  const int q = ((m - (origin + n - 1)) % side + side) % side;
  const int b = n + 1 - q;
  const float q0 = float(n / 4), q1 = float(3 * n / 4 + 1);
  const float s = clamp((float(q) - q0) / (q1 - q0), 0.0, 1.0);
  const float right = 1.0 - s * s * s * (s * (s * 6.0 - 15.0) + 10.0), left = 1.0 - right;
  if (right > 0.0) {
    index.xy = ivec2(n - 1, n - 1 - q);
    weight.xy = vec2(2.0 * right, -right);
  }
  if (left > 0.0) {
    index.zw = ivec2(0, b);
    weight.zw = vec2(2.0 * left, -left);
  }
}

void main() {
  const int n = int(pc.resolution), side = 2 * n;
  const int x = int(gl_GlobalInvocationID.x);
  if (x >= side) return;
  ivec4 ix;
  vec4 wx;
  bool inside_x;
  terms_of(x, n, ix, wx, inside_x);
  const float last = float(n - 1);
  const float u = dot(wx, vec4(ix)) / last;
  const int plane = n * n, extended_plane = side * side;
  vec4 corners[3];  // f00, f10, f01, f11 per channel
  for (int c = 0; c < 3; ++c) {
    const int o = c * plane;
    corners[c] = vec4(texelFetch(samples, o).x, texelFetch(samples, o + n - 1).x,
                      texelFetch(samples, o + plane - n).x, texelFetch(samples, o + plane - 1).x);
  }
  // kRows consecutive output rows per workgroup (llvmpipe pays per workgroup).
  for (int r = 0; r < kRows; ++r) {
    const int y = int(gl_WorkGroupID.y) * kRows + r;
    if (y >= side) break;
    ivec4 iy;
    vec4 wy;
    bool inside_y;
    terms_of(y, n, iy, wy, inside_y);
    // B is bilinear and the weights sum to 1 along each axis, so the
    // extension of B is B at the weighted mean index: E(s - B) = E(s) - B(X, Y).
    const float t = dot(wy, vec4(iy)) / last;
    const vec4 blend = vec4((1.0 - u) * (1.0 - t), u * (1.0 - t), (1.0 - u) * t, u * t);
    for (int c = 0; c < 3; ++c) {
      const int o = c * plane;
      const float bilinear = dot(blend, corners[c]);
      float value;
      if (inside_x && inside_y) {
        value = texelFetch(samples, o + iy.x * n + ix.x).x;
        patch_values[o + iy.x * n + ix.x] = bilinear;
      } else {
        // Zero-weight terms are skipped: y is uniform over the workgroup,
        // and its columns mostly fall in one zone (inside, a pure reflection
        // with 2 terms, or the blend with 4).
        value = 0.0;
        for (int a = 0; a < 4; ++a) {
          if (wy[a] == 0.0) continue;
          const int row = o + iy[a] * n;
          float along = 0.0;
          for (int k = 0; k < 4; ++k)
            if (wx[k] != 0.0) along += wx[k] * texelFetch(samples, row + ix[k]).x;
          value += wy[a] * along;
        }
      }
      extended[c * extended_plane + y * side + x] = value - bilinear;
    }
  }
}
