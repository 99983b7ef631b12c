#version 450
// Boundary residual of a geometry signal (host/wavelet/signal.h,
// coons_residual_cpu; DESIGN.md §5-7): the discrete Coons patch of the N x N
// grid's four border curves, bilinearly blended in index space,
//
//   p(x, y) = (1-t) f(x, 0) + t f(x, N-1) + (1-s) f(0, y) + s f(N-1, y) - bilinear(corners)
//
// with s = x / (N-1), t = y / (N-1), and the residual r = f - p (exactly 0 on
// the border). Input and outputs: three planar N x N channels; the input is
// read through an RGBA32F texel view (4 consecutive samples of a row per
// texel: on llvmpipe a texel fetch at a per-invocation address is one vector
// gather, a storage-buffer load a per-lane loop).
//
// An invocation computes 4 consecutive samples of one row; a workgroup row
// is one grid row (gl_WorkGroupID.y = y), so the row's two border values and
// the corners are fetched at invocation-invariant addresses. Needs N % 4 == 0.
// Mirrors meshwave::wavelet::WaveletCoonsPush (host/wavelet/signal_gpu_structs.h).
layout(local_size_x = 64) in;

layout(std430, binding = 0) writeonly buffer Residual { float residual[]; };
layout(std430, binding = 1) writeonly buffer Patch { float patch_values[]; };
layout(binding = 2) uniform samplerBuffer samples;  // RGBA32F over the planar signal

layout(push_constant) uniform Push {
  uint resolution;
} pc;

float at(uint index) {  // one float of the planar signal
  return texelFetch(samples, int(index >> 2u))[index & 3u];
}

void main() {
  const uint n = pc.resolution, plane = n * n;
  const uint x0 = gl_GlobalInvocationID.x * 4u;
  const uint y = gl_WorkGroupID.y;
  if (x0 >= n) return;
  const uint last_row = (n - 1u) * n;
  const float last = float(n - 1u);
  const float t = float(y) / last;
  const bool border_row = y == 0u || y == n - 1u;
  for (uint c = 0u; c < 3u; ++c) {
    const uint o = c * plane;
    const float f00 = at(o), f10 = at(o + n - 1u), f01 = at(o + last_row), f11 = at(o + last_row + n - 1u);
    const float left = at(o + y * n), right = at(o + y * n + n - 1u);
    const vec4 own = texelFetch(samples, int((o + y * n + x0) >> 2u));
    const vec4 bottom = texelFetch(samples, int((o + x0) >> 2u));
    const vec4 top = texelFetch(samples, int((o + last_row + x0) >> 2u));
    for (uint k = 0u; k < 4u; ++k) {
      const uint x = x0 + k;
      const float s = float(x) / last;
      const float bilinear = (1.0 - s) * (1.0 - t) * f00 + s * (1.0 - t) * f10 + (1.0 - s) * t * f01 + s * t * f11;
      float p = (1.0 - t) * bottom[k] + t * top[k] + (1.0 - s) * left + s * right - bilinear;
      if (border_row || x == 0u || x == n - 1u) p = own[k];  // residual exactly 0 on the border
      patch_values[o + y * n + x] = p;
      residual[o + y * n + x] = own[k] - p;
    }
  }
}
