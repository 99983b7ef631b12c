// GPU version of the 2D DWT in host/wavelet/dwt.h (same layout, same
// families and modes; float instead of double). The polyphase taps and the
// mode are specialization constants (shaders/wavelet_common.glsl). Every
// level with a band of side >= 16 is one fused pass
// (shaders/wavelet_{forward,inverse}_fused.comp): an invocation filters the
// rows and then the columns of a 16 x 16 block of outputs in registers,
// reading through RGBA32F texel views and writing vec4 (or 64-bit) stores,
// so a level reads and writes its band once. The small last levels (side 8 and 4) run
// as one shared-memory tile per channel (shaders/wavelet_forward.comp,
// wavelet_inverse.comp). Between levels the LL band ping-pongs through two
// scratch regions; no pass writes what it reads. A whole decomposition or
// reconstruction is recorded into one command buffer, passes separated by
// barriers. Speed: docs/BENCHMARKS.md.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/wavelet/dwt.h"

namespace meshwave::wavelet {

// The row-pass buffer for one (resolution, channels, options) and the
// pipelines of its family and mode (compiled once per process and context,
// shared by every Dwt2Gpu); build once, record many times (the edit pipeline
// records into its own recorder).
// How the fused passes store their results: `widest` uses 64-bit stores of
// the float bits where the device has shaderInt64 (llvmpipe stores every
// component of every lane on its own, so this halves that work; docs/BENCHMARKS.md
// "Wavelet transform"), else vec4 stores; `vec4` always uses vec4
// stores. Both give bit-identical results.
enum class GpuStores { widest, vec4 };

class Dwt2Gpu {
 public:
  // Throws InputError like resolve_levels().
  Dwt2Gpu(gpu::Context& context, int resolution, int channels, const DwtOptions& options,
          GpuStores stores = GpuStores::widest);

  int resolution() const { return resolution_; }
  int channels() const { return channels_; }
  int levels() const { return levels_; }
  // Bytes a buffer of channels x N x N floats takes (signal or coefficients).
  std::size_t buffer_bytes() const;

  // Records the forward transform `signal` -> `coefficients` (two distinct
  // buffers of buffer_bytes()); ends with a barrier. `signal` is not changed.
  // With `pass_timestamps`, a timestamp slot is appended after every pass
  // (for benchmarks; read them with recorder.elapsed_ms after submit()).
  void record_forward(gpu::CommandRecorder& recorder, const gpu::Buffer& coefficients,
                      const gpu::Buffer& signal, std::vector<int>* pass_timestamps = nullptr) const;
  // Records the inverse `coefficients` -> `signal` (distinct buffers); ends
  // with a barrier. `coefficients` is not changed.
  void record_inverse(gpu::CommandRecorder& recorder, const gpu::Buffer& signal,
                      const gpu::Buffer& coefficients, std::vector<int>* pass_timestamps = nullptr) const;

 private:
  int resolution_, channels_, levels_;
  struct Pipelines;
  std::shared_ptr<const Pipelines> pipelines_;
  gpu::Buffer scratch_;  // the LL bands between levels: two regions, channels x (N/2)^2 and x (N/4)^2
};

// Uploads, transforms, downloads: the GPU counterparts of dwt2_forward_cpu and
// dwt2_inverse_cpu with the same arguments (float).
void dwt2_forward_gpu(gpu::Context& context, std::span<float> coefficients, std::span<const float> signal,
                      int resolution, const DwtOptions& options);
void dwt2_inverse_gpu(gpu::Context& context, std::span<float> signal, std::span<const float> coefficients,
                      int resolution, const DwtOptions& options);

}  // namespace meshwave::wavelet
