#include "host/fourier/fft.h"

#include <kiss_fftnd.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/fourier/fft_gpu_structs.h"
#include "meshwave/spirv/fourier_stockham_comp.h"

namespace meshwave::fourier {
namespace {

int log2_exact(int n) {
  int bits = 0;
  while ((1 << bits) < n) ++bits;
  return bits;
}

void check(std::size_t out, std::size_t in, int resolution, int channels) {
  if (resolution < 2 || resolution > 4096 || (resolution & (resolution - 1)) != 0)
    throw InputError("fft: resolution " + std::to_string(resolution) + " is not a power of two in 2..4096");
  if (channels < 1) throw InputError("fft: channel count " + std::to_string(channels) + " is not >= 1");
  const std::size_t expected = std::size_t(channels) * resolution * resolution;
  if (in != expected || out != expected)
    throw InputError("fft: " + std::to_string(in) + " inputs and " + std::to_string(out) + " outputs for " +
                     std::to_string(channels) + " channels of " + std::to_string(resolution) + "^2");
}

}  // namespace

void fft2_cpu(std::span<std::complex<float>> out, std::span<const std::complex<float>> in, int resolution,
              int channels, FftDirection direction) {
  check(out.size(), in.size(), resolution, channels);
  const int dims[2] = {resolution, resolution};
  kiss_fftnd_cfg config = kiss_fftnd_alloc(dims, 2, direction == FftDirection::inverse ? 1 : 0, nullptr, nullptr);
  if (!config) throw SolverError("fft: KISS FFT could not allocate a " + std::to_string(resolution) + "^2 plan");
  const std::size_t plane = std::size_t(resolution) * resolution;
  std::vector<kiss_fft_cpx> source(plane), result(plane);
  const float scale = direction == FftDirection::inverse ? 1.0f / float(plane) : 1.0f;
  for (int c = 0; c < channels; ++c) {
    for (std::size_t i = 0; i < plane; ++i) source[i] = {in[c * plane + i].real(), in[c * plane + i].imag()};
    kiss_fftnd(config, source.data(), result.data());
    for (std::size_t i = 0; i < plane; ++i) out[c * plane + i] = {scale * result[i].r, scale * result[i].i};
  }
  kiss_fft_free(config);
}

struct Fft2Gpu::State {
  const gpu::ComputePipeline* pass = nullptr;  // cached per context
  gpu::Buffer twiddles;  // forward table (n/2 complex) then the inverse table
  gpu::Buffer scratch[2];
};

Fft2Gpu::Fft2Gpu(gpu::Context& context, int resolution, int channels)
    : resolution_(resolution), channels_(channels), state_(std::make_unique<State>()) {
  check(std::size_t(channels) * resolution * resolution, std::size_t(channels) * resolution * resolution,
        resolution, channels);
  using gpu::BindingKind;
  state_->pass = &gpu::cached_pipeline(
      context, fourier_stockham_comp,
      {BindingKind::storage_buffer, BindingKind::uniform_texel_buffer, BindingKind::uniform_texel_buffer},
      sizeof(FourierPassPush));
  const int half_n = std::max(resolution / 2, 1);
  // The inverse table starts at a 256-byte boundary (texel views need 16).
  const std::size_t table_bytes = (std::size_t(half_n) * 8 + 255) / 256 * 256;
  std::vector<float> table(2 * table_bytes / 4, 0.0f);
  for (int m = 0; m < half_n; ++m) {
    const double angle = -2.0 * M_PI * m / resolution;
    table[2 * m] = float(std::cos(angle));
    table[2 * m + 1] = float(std::sin(angle));
    table[table_bytes / 4 + 2 * m] = float(std::cos(angle));
    table[table_bytes / 4 + 2 * m + 1] = float(-std::sin(angle));
  }
  state_->twiddles = gpu::Buffer(context, table.size() * 4);
  state_->twiddles.upload(table);
  for (auto& b : state_->scratch) b = gpu::Buffer(context, buffer_bytes());
}

Fft2Gpu::~Fft2Gpu() = default;

std::size_t Fft2Gpu::buffer_bytes() const {
  return std::size_t(channels_) * resolution_ * resolution_ * 8;
}

void Fft2Gpu::record(gpu::CommandRecorder& recorder, const gpu::Buffer& out, const gpu::Buffer& in,
                     FftDirection direction) const {
  const uint32_t n = static_cast<uint32_t>(resolution_);
  const int bits = log2_exact(resolution_);
  const std::size_t table_bytes = (std::size_t(std::max(resolution_ / 2, 1)) * 8 + 255) / 256 * 256;
  const std::size_t table_offset = direction == FftDirection::inverse ? table_bytes : 0;
  const gpu::Binding table = gpu::Binding::texels(state_->twiddles, VK_FORMAT_R32G32_SFLOAT, table_offset, table_bytes);
  const int passes = 2 * bits;
  const gpu::Buffer* source = &in;
  for (int p = 0; p < passes; ++p) {
    const bool columns = p >= bits;
    const gpu::Buffer* target = p == passes - 1 ? &out : &state_->scratch[p % 2];
    FourierPassPush push{};
    push.n = n;
    push.ns = 1u << (columns ? p - bits : p);
    push.element_stride = columns ? n : 1u;
    push.line_stride = columns ? 1u : n;
    push.lines = n;
    push.channel_stride = n * n;
    push.scale = (p == passes - 1 && direction == FftDirection::inverse) ? 1.0f / float(n * n) : 1.0f;
    recorder.dispatch(*state_->pass,
                      {*target, gpu::Binding::texels(*source, VK_FORMAT_R32G32_SFLOAT, 0, buffer_bytes()), table},
                      push, gpu::group_count(n / 2, 64), gpu::group_count(n, 4), static_cast<uint32_t>(channels_));
    recorder.barrier();
    source = target;
  }
}

void fft2_gpu(gpu::Context& context, std::span<std::complex<float>> out,
              std::span<const std::complex<float>> in, int resolution, int channels, FftDirection direction) {
  check(out.size(), in.size(), resolution, channels);
  Fft2Gpu fft(context, resolution, channels);
  gpu::Buffer buffer(context, fft.buffer_bytes());
  buffer.upload(in.data(), in.size_bytes());
  gpu::CommandRecorder recorder(context, 0);
  fft.record(recorder, buffer, buffer, direction);
  recorder.submit();
  buffer.download(out.data(), out.size_bytes());
}

}  // namespace meshwave::fourier
