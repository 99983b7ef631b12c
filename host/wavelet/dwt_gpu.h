// GPU version of the 2D DWT in host/wavelet/dwt.h (same layout, same
// families and modes; float instead of double). The polyphase taps and the
// mode are specialization constants (shaders/wavelet_common.glsl). Levels
// with a band of side >= 16 run as a row pass and a column pass
// (shaders/wavelet_{forward,inverse}_{rows,cols}.comp): every invocation
// computes 16 outputs from its window with all indices constant, and the
// column pass writes straight into the Mallat layout, the LL band in place.
// The small last levels (side 8 and 4) run as one fused pass over a
// shared-memory tile (shaders/wavelet_forward.comp, wavelet_inverse.comp).
// A whole decomposition or reconstruction is recorded into one command
// buffer, passes separated by barriers. Speed: docs/BENCHMARKS.md.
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
class Dwt2Gpu {
 public:
  // Throws InputError like resolve_levels().
  Dwt2Gpu(gpu::Context& context, int resolution, int channels, const DwtOptions& options);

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
  gpu::Buffer rows_;  // between the row and the column pass: channels x n x n
};

// Uploads, transforms, downloads: the GPU counterparts of dwt2_forward_cpu and
// dwt2_inverse_cpu with the same arguments (float).
void dwt2_forward_gpu(gpu::Context& context, std::span<float> coefficients, std::span<const float> signal,
                      int resolution, const DwtOptions& options);
void dwt2_inverse_gpu(gpu::Context& context, std::span<float> signal, std::span<const float> coefficients,
                      int resolution, const DwtOptions& options);

}  // namespace meshwave::wavelet
