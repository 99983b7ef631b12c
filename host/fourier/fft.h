// The 2D discrete Fourier transform of N x N complex grids, for the Fourier
// editing comparison (DESIGN.md "Extensions": "the same synthesis over a 2D
// FFT ... the paper's Fig. 5j shows why wavelets win"; paper §4).
//
// Layout: `channels` planar N x N channels, element (c, y, x) at
// c * N * N + y * N + x (row y, column x), as the wavelet signals. Conventions
// are numpy's: forward F[ky][kx] = sum x[y][x] exp(-2 pi i (kx x + ky y) / N),
// inverse x = (1 / N^2) sum F exp(+2 pi i ...), so inverse(forward(x)) = x.
//
// CPU reference: KISS FFT (Debian's libkissfft, float). GPU: radix-2 Stockham
// passes (shaders/fourier_stockham.comp), log2 N along the rows then log2 N
// along the columns, all recorded into one command buffer; twiddles come
// from a table computed in double. (VkFFT, which DESIGN.md names, generates
// and compiles its shaders at run time; meshwave embeds SPIR-V compiled at
// build time, so the transform is its own.)
#pragma once

#include <complex>
#include <cstdint>
#include <memory>
#include <span>

#include "host/gpu/context.h"
#include "host/gpu/resources.h"

namespace meshwave::fourier {

enum class FftDirection { forward, inverse };

// Throws InputError unless N is a power of two in [2, 4096], channels >= 1
// and both spans hold channels * N * N values. `out` may alias `in`.
void fft2_cpu(std::span<std::complex<float>> out, std::span<const std::complex<float>> in, int resolution,
              int channels, FftDirection direction);

// The same on the GPU: uploads, records, runs, downloads.
void fft2_gpu(gpu::Context& context, std::span<std::complex<float>> out,
              std::span<const std::complex<float>> in, int resolution, int channels, FftDirection direction);

// Pipelines, twiddle tables and scratch buffers for one N and channel count,
// recorded into a caller's command buffer.
class Fft2Gpu {
 public:
  Fft2Gpu(gpu::Context& context, int resolution, int channels);
  ~Fft2Gpu();
  Fft2Gpu(const Fft2Gpu&) = delete;
  Fft2Gpu& operator=(const Fft2Gpu&) = delete;

  // Records out = FFT2(in) (complex float, the layout above). `out` may be
  // `in`. Adds a barrier after every pass, including the last.
  void record(gpu::CommandRecorder& recorder, const gpu::Buffer& out, const gpu::Buffer& in,
              FftDirection direction) const;
  // Bytes of one grid (channels * N * N complex floats).
  std::size_t buffer_bytes() const;

 private:
  struct State;
  int resolution_, channels_;
  std::unique_ptr<State> state_;
};

}  // namespace meshwave::fourier
