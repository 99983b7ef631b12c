#version 450
// Blend of two synthesized signals by a region's per-sample mask (paper
// Fig. 5f-h: a different wavelet per region), one invocation per sample,
// three channels: out = base + mask * (region - base). Mirrors
// meshwave::synth::SynthBlendPush (host/synth/synthesize_gpu_structs.h) and
// blend_signals_cpu (host/synth/synthesize.cpp).
layout(local_size_x = 16, local_size_y = 16) in;

layout(std430, binding = 0) writeonly buffer Out { float out_signal[]; };
layout(std430, binding = 1) readonly buffer Base { float base_signal[]; };
layout(std430, binding = 2) readonly buffer Region { float region_signal[]; };
layout(std430, binding = 3) readonly buffer Mask { float mask[]; };  // N*N, row-major

layout(push_constant) uniform Push {
  uint resolution;
  uint channel_stride;
  uint row_stride;
  uint column_stride;
} pc;

void main() {
  const uint column = gl_GlobalInvocationID.x;
  const uint row = gl_GlobalInvocationID.y;
  if (column >= pc.resolution || row >= pc.resolution) return;
  const float weight = mask[row * pc.resolution + column];
  const uint cell_index = row * pc.row_stride + column * pc.column_stride;
  for (uint c = 0u; c < 3u; ++c) {
    const uint i = cell_index + c * pc.channel_stride;
    out_signal[i] = base_signal[i] + weight * (region_signal[i] - base_signal[i]);
  }
}
