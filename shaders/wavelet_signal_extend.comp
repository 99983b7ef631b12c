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
// samples. The input is read through an R32F texel view.
//
// An invocation computes one output sample of every channel; a workgroup row
// is one output row (gl_WorkGroupID.y). Mirrors meshwave::gpu::WaveletExtendPush.
layout(local_size_x = 64) in;

layout(std430, binding = 0) writeonly buffer Extended { float extended[]; };
layout(std430, binding = 1) writeonly buffer Patch { float patch_values[]; };
layout(binding = 2) uniform samplerBuffer samples;  // R32F, planar 3 N^2

layout(push_constant) uniform Push {
  uint resolution;
} pc;

struct Terms {
  int count;
  ivec4 index;
  vec4 weight;
};

Terms terms_of(int m, int n) {
  const int origin = n / 2, side = 2 * n;
  Terms t;
  t.count = 0;
  t.index = ivec4(0);
  t.weight = vec4(0.0);
  if (m >= origin && m < origin + n) {
    t.count = 1;
    t.index.x = m - origin;
    t.weight.x = 1.0;
    return t;
  }
  const int q = ((m - (origin + n - 1)) % side + side) % side;
  const int b = n + 1 - q;
  const float q0 = float(n / 4), q1 = float(3 * n / 4 + 1);
  const float s = clamp((float(q) - q0) / (q1 - q0), 0.0, 1.0);
  const float right = 1.0 - s * s * s * (s * (s * 6.0 - 15.0) + 10.0), left = 1.0 - right;
  if (right > 0.0) {
    t.index[t.count] = n - 1;
    t.weight[t.count] = 2.0 * right;
    t.count++;
    t.index[t.count] = n - 1 - q;
    t.weight[t.count] = -right;
    t.count++;
  }
  if (left > 0.0) {
    t.index[t.count] = 0;
    t.weight[t.count] = 2.0 * left;
    t.count++;
    t.index[t.count] = b;
    t.weight[t.count] = -left;
    t.count++;
  }
  return t;
}

void main() {
  const int n = int(pc.resolution), side = 2 * n;
  const int x = int(gl_GlobalInvocationID.x), y = int(gl_WorkGroupID.y);
  if (x >= side) return;
  const Terms tx = terms_of(x, n), ty = terms_of(y, n);
  const int plane = n * n, extended_plane = side * side;
  const float last = float(n - 1);
  for (int c = 0; c < 3; ++c) {
    const int o = c * plane;
    const float f00 = texelFetch(samples, o).x, f10 = texelFetch(samples, o + n - 1).x;
    const float f01 = texelFetch(samples, o + plane - n).x, f11 = texelFetch(samples, o + plane - 1).x;
    float value = 0.0;
    for (int a = 0; a < ty.count; ++a) {
      const int row = ty.index[a];
      const float t = float(row) / last;
      float sum = 0.0;
      for (int k = 0; k < tx.count; ++k) {
        const float u = float(tx.index[k]) / last;
        const float bilinear = (1.0 - u) * (1.0 - t) * f00 + u * (1.0 - t) * f10 + (1.0 - u) * t * f01 + u * t * f11;
        sum += tx.weight[k] * (texelFetch(samples, o + row * n + tx.index[k]).x - bilinear);
      }
      value += ty.weight[a] * sum;
    }
    extended[c * extended_plane + y * side + x] = value;
    if (tx.count == 1 && ty.count == 1) {  // a real sample: its patch value
      const float u = float(tx.index[0]) / last, t = float(ty.index[0]) / last;
      patch_values[o + ty.index[0] * n + tx.index[0]] =
          (1.0 - u) * (1.0 - t) * f00 + u * (1.0 - t) * f10 + (1.0 - u) * t * f01 + u * t * f11;
    }
  }
}
