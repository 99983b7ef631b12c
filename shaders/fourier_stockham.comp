#version 450
// One radix-2 Stockham pass of a batch of 1D complex DFTs of length n (a
// power of two) along the rows or the columns of N x N planar channels:
// invocation j < n/2 of line `line` reads a = x[j], b = x[j + n/2], multiplies
// b by the twiddle w^(k * n / (2 ns)) (k = j mod ns, w = exp(-+2 pi i / n)
// from a table computed in double on the host), and writes a + b and a - b to
// y[(j / ns) * 2 ns + k] and that + ns. After log2(n) passes with
// ns = 1, 2, ..., n/2 the lines hold their DFTs in natural order (no bit
// reversal). The last pass multiplies by `scale` (1/n^2 after the inverse's
// column passes). Mirrors meshwave::fourier::FourierPassPush
// (host/fourier/fft_gpu_structs.h).
layout(local_size_x = 64, local_size_y = 4) in;

layout(std430, binding = 0) writeonly buffer Out { vec2 y[]; };
layout(binding = 1) uniform samplerBuffer x;  // R32G32 view of the input lines
layout(binding = 2) uniform samplerBuffer twiddles;  // R32G32: w^k, k < n/2 (conjugated for the inverse)

layout(push_constant) uniform Push {
  uint n;              // line length
  uint ns;             // current sub-transform size: 1, 2, ..., n/2
  uint element_stride; // distance between neighbours along a line (1 rows, n columns)
  uint line_stride;    // distance between lines (n rows, 1 columns)
  uint lines;          // lines per channel (n)
  uint channel_stride; // n * n
  float scale;         // factor on the output (1 except the last inverse pass)
  uint pad;
} pc;

vec2 complex_mul(vec2 a, vec2 b) { return vec2(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

void main() {
  const uint j = gl_GlobalInvocationID.x, line = gl_GlobalInvocationID.y, c = gl_GlobalInvocationID.z;
  const uint half_n = pc.n >> 1;
  if (j >= half_n || line >= pc.lines) return;
  const uint base = c * pc.channel_stride + line * pc.line_stride;
  const vec2 a = texelFetch(x, int(base + j * pc.element_stride)).xy;
  const vec2 b0 = texelFetch(x, int(base + (j + half_n) * pc.element_stride)).xy;
  const uint k = j & (pc.ns - 1);
  const vec2 w = texelFetch(twiddles, int(k * (half_n / pc.ns))).xy;
  const vec2 b = complex_mul(b0, w);
  const uint out_index = (j / pc.ns) * 2u * pc.ns + k;
  y[base + out_index * pc.element_stride] = pc.scale * (a + b);
  y[base + (out_index + pc.ns) * pc.element_stride] = pc.scale * (a - b);
}
