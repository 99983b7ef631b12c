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
// An invocation computes 4 consecutive output columns of 16 rows, every
// channel; a workgroup covers 256 columns x 16 rows (gl_WorkGroupID.y: the
// row block). The real samples start at column N/2, a multiple of 4, so 4
// columns are either all inside (their row reads are one RGBA32F texel each)
// or all in the band (two runs of 4 reflected samples, 2 texels each, per
// row term). Needs N % 8 == 0. Mirrors meshwave::wavelet::WaveletExtendPush
// (host/wavelet/signal_gpu_structs.h).
layout(local_size_x = 64) in;
const int kRows = 16;  // output rows per workgroup (host: kExtendRows)

layout(std430, binding = 0) writeonly buffer Extended { float extended[]; };
layout(std430, binding = 1) writeonly buffer Patch { float patch_values[]; };
layout(binding = 2) uniform samplerBuffer samples;   // R32F, planar 3 N^2
layout(binding = 3) uniform samplerBuffer samples4;  // RGBA32F over the same floats

layout(push_constant) uniform Push {
  uint resolution;
} pc;

// One axis of the extension: extended index m is sum_k weight[k] * x[index[k]]
// (extension_terms on the host). Unused terms get weight 0 and index 0; the
// weights sum to 1.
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
  const int x0 = int(gl_GlobalInvocationID.x) * 4;
  if (x0 >= side) return;
  ivec4 ix[4];
  vec4 wx[4];
  bool inside_x = false;
  vec4 u;  // per column: B's weighted mean column / (N - 1)
  const float last = float(n - 1);
  vec4 wr, wl;  // band columns: the right and the left reflection's weight
  for (int k = 0; k < 4; ++k) {
    terms_of(x0 + k, n, ix[k], wx[k], inside_x);
    u[k] = dot(wx[k], vec4(ix[k])) / last;
    wr[k] = -wx[k].y;  // terms_of: (2w, -w) of the right reflection in .xy
    wl[k] = -wx[k].w;  // and of the left one in .zw
  }
  // The first sample of each run for column x0 (q: steps past the last sample).
  const int q0 = ((x0 - (n / 2 + n - 1)) % side + side) % side;
  const int top_r = n - 1 - q0, top_l = n + 1 - q0;
  const int plane = n * n, extended_plane = side * side;
  vec4 corners[3];  // f00, f10, f01, f11 per channel
  for (int c = 0; c < 3; ++c) {
    const int o = c * plane;
    corners[c] = vec4(texelFetch(samples, o).x, texelFetch(samples, o + n - 1).x,
                      texelFetch(samples, o + plane - n).x, texelFetch(samples, o + plane - 1).x);
  }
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
    for (int c = 0; c < 3; ++c) {
      const int o = c * plane;
      const vec4 f = corners[c];
      const vec4 bilinear = (1.0 - u) * (1.0 - t) * f.x + u * (1.0 - t) * f.y + (1.0 - u) * t * f.z + u * t * f.w;
      vec4 value = vec4(0.0);
      if (inside_x) {
        // 4 real columns: one texel per row term (y is uniform over the
        // workgroup, so the zero-weight skip does not diverge).
        for (int a = 0; a < 4; ++a)
          if (wy[a] != 0.0) value += wy[a] * texelFetch(samples4, (o + iy[a] * n + ix[0].x) >> 2);
        if (inside_y) {
          const int i = o + iy.x * n + ix[0].x;
          for (int k = 0; k < 4; ++k) patch_values[i + k] = bilinear[k];
        }
      } else {
        // 4 band columns: column k is wr[k] (2 x(N-1) - x(top_r - k)) +
        // wl[k] (2 x(0) - x(top_l - k)) along each row term. top_r = 2 and
        // top_l = 0 (mod 4) for every group (N % 8 == 0, x0 % 4 == 0), so each
        // run of 4 is two RGBA32F texels with fixed components. Where a
        // column's weight is 0 its run may leave the row: the texel index is
        // clamped and the value multiplied by 0.
        for (int a = 0; a < 4; ++a) {
          if (wy[a] == 0.0) continue;
          const int row = o + iy[a] * n;
          const int row_first = row >> 2, row_last = (row + n - 1) >> 2;
          const float first = texelFetch(samples4, row_first).x, final = texelFetch(samples4, row_last).w;
          vec4 sum = vec4(0.0);
          if (any(notEqual(wr, vec4(0.0)))) {
            const vec4 lo = texelFetch(samples4, clamp((row + top_r - 3) >> 2, row_first, row_last));
            const vec4 hi = texelFetch(samples4, clamp((row + top_r) >> 2, row_first, row_last));
            sum += wr * (2.0 * final - vec4(hi.z, hi.y, hi.x, lo.w));
          }
          if (any(notEqual(wl, vec4(0.0)))) {
            const vec4 lo = texelFetch(samples4, clamp((row + top_l - 3) >> 2, row_first, row_last));
            const vec4 hi = texelFetch(samples4, clamp((row + top_l) >> 2, row_first, row_last));
            sum += wl * (2.0 * first - vec4(hi.x, lo.w, lo.z, lo.y));
          }
          value += wy[a] * sum;
        }
      }
      const int out_index = c * extended_plane + y * side + x0;
      for (int k = 0; k < 4; ++k) extended[out_index + k] = value[k] - bilinear[k];
    }
  }
}
