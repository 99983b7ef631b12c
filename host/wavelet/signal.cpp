#include "host/wavelet/signal.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "host/common/errors.h"
#include "host/gpu/shader_structs.h"
#include "host/wavelet/dwt_gpu.h"
#include "meshwave/spirv/wavelet_signal_coons_comp.h"

namespace meshwave::wavelet {
namespace {

void run_transform(std::span<double> out, std::span<const double> in, int resolution,
                   const DwtOptions& options, Backend backend, bool forward) {
  if (backend == Backend::cpu) {
    if (forward)
      dwt2_forward_cpu(out, in, resolution, options);
    else
      dwt2_inverse_cpu(out, in, resolution, options);
    return;
  }
  gpu::Context& context = gpu::Context::shared();
  const Dwt2Gpu dwt(context, resolution, 3, options);  // pipelines are cached
  std::vector<float> staging(in.begin(), in.end());
  gpu::Buffer input(context, dwt.buffer_bytes()), output(context, dwt.buffer_bytes());
  input.upload(staging);
  gpu::CommandRecorder recorder(context, 0);
  if (forward)
    dwt.record_forward(recorder, output, input);
  else
    dwt.record_inverse(recorder, output, input);
  recorder.submit();
  output.download(std::span<float>(staging));
  std::copy(staging.begin(), staging.end(), out.begin());
}

constexpr uint32_t kCoonsLocalSize = 64;  // local_size_x of shaders/wavelet_signal_coons.comp

void check_coons_sizes(std::size_t residual, std::size_t patch, std::size_t samples, std::size_t per_sample,
                       int resolution) {
  const std::size_t n = resolution > 0 ? std::size_t(resolution) : 0, plane = n * n;
  if (resolution < 4 || resolution > 16384 || resolution % 4 != 0 || residual != 3 * plane ||
      patch != 3 * plane || samples != per_sample * plane)
    throw InputError("coons residual: " + std::to_string(samples) + " sample values, " +
                     std::to_string(residual) + " residual and " + std::to_string(patch) +
                     " patch values for a " + std::to_string(resolution) + "x" + std::to_string(resolution) +
                     " grid (expected 3 N^2 each, N >= 4 a multiple of 4)");
}

// The kernel's arithmetic in T; value(c, i) is channel c of sample i.
template <class T, class Value>
void coons_residual(std::span<T> residual, std::span<T> patch, int resolution, Value value) {
  const std::size_t n = resolution, plane = n * n, last_row = (n - 1) * n;
  const T last = static_cast<T>(n - 1);
  for (int c = 0; c < 3; ++c) {
    const T f00 = value(c, 0), f10 = value(c, n - 1), f01 = value(c, last_row),
            f11 = value(c, last_row + n - 1);
    T* r = residual.data() + c * plane;
    T* p = patch.data() + c * plane;
    for (std::size_t y = 0; y < n; ++y) {
      const T t = static_cast<T>(y) / last;
      const T left = value(c, y * n), right = value(c, y * n + n - 1);
      for (std::size_t x = 0; x < n; ++x) {
        const T s = static_cast<T>(x) / last;
        const T own = value(c, y * n + x);
        const T bilinear = (1 - s) * (1 - t) * f00 + s * (1 - t) * f10 + (1 - s) * t * f01 + s * t * f11;
        T p_value =
            (1 - t) * value(c, x) + t * value(c, last_row + x) + (1 - s) * left + s * right - bilinear;
        if (x == 0 || y == 0 || x == n - 1 || y == n - 1) p_value = own;
        p[y * n + x] = p_value;
        r[y * n + x] = own - p_value;
      }
    }
  }
}

const gpu::ComputePipeline& coons_pipeline(gpu::Context& context) {
  using gpu::BindingKind;
  return gpu::cached_pipeline(
      context, wavelet_signal_coons_comp,
      {BindingKind::storage_buffer, BindingKind::storage_buffer, BindingKind::uniform_texel_buffer},
      sizeof(gpu::WaveletCoonsPush));
}

}  // namespace

void coons_residual_cpu(std::span<float> residual, std::span<float> patch, std::span<const float> samples,
                        int resolution) {
  check_coons_sizes(residual.size(), patch.size(), samples.size(), 3, resolution);
  const std::size_t plane = std::size_t(resolution) * resolution;
  coons_residual<float>(residual, patch, resolution,
                        [&](int c, std::size_t i) { return samples[c * plane + i]; });
}

void coons_residual_cpu(std::span<double> residual, std::span<double> patch,
                        std::span<const glm::dvec3> samples, int resolution) {
  check_coons_sizes(residual.size(), patch.size(), samples.size(), 1, resolution);
  coons_residual<double>(residual, patch, resolution, [&](int c, std::size_t i) { return samples[i][c]; });
}

void record_coons_residual(gpu::CommandRecorder& recorder, const gpu::Buffer& residual,
                           const gpu::Buffer& patch, const gpu::Buffer& samples, int resolution) {
  const gpu::WaveletCoonsPush push{static_cast<uint32_t>(resolution)};
  const std::size_t bytes = 3 * std::size_t(resolution) * resolution * sizeof(float);
  recorder.dispatch(coons_pipeline(recorder.context()),
                    {residual, patch, gpu::Binding::texels(samples, VK_FORMAT_R32G32B32A32_SFLOAT, 0, bytes)},
                    push, gpu::group_count(std::size_t(resolution) / 4, kCoonsLocalSize),
                    static_cast<uint32_t>(resolution));
}

void coons_residual_gpu(gpu::Context& context, std::span<float> residual, std::span<float> patch,
                        std::span<const float> samples, int resolution) {
  check_coons_sizes(residual.size(), patch.size(), samples.size(), 3, resolution);
  gpu::Buffer sample_buffer(context, samples.size_bytes()), residual_buffer(context, residual.size_bytes()),
      patch_buffer(context, patch.size_bytes());
  sample_buffer.upload(samples);
  gpu::CommandRecorder recorder(context, 0);
  record_coons_residual(recorder, residual_buffer, patch_buffer, sample_buffer, resolution);
  recorder.submit();
  residual_buffer.download(residual);
  patch_buffer.download(patch);
}

const char* to_string(BoundaryHandling boundary) {
  return boundary == BoundaryHandling::coons_residual ? "coons" : "none";
}

BoundaryHandling parse_boundary_handling(const std::string& name) {
  if (name == "coons") return BoundaryHandling::coons_residual;
  if (name == "none") return BoundaryHandling::none;
  throw UsageError("unknown boundary handling '" + name + "' (choose one of: coons, none)");
}

std::vector<double> to_planar(std::span<const glm::dvec3> samples) {
  const std::size_t n = samples.size();
  std::vector<double> planar(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) planar[c * n + i] = samples[i][c];
  return planar;
}

void from_planar(std::span<glm::dvec3> samples, std::span<const double> planar) {
  const std::size_t n = samples.size();
  if (planar.size() != 3 * n) throw InputError("from_planar: expected 3 channels of the sample count");
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) samples[i][c] = planar[c * n + i];
}

void coons_patch(std::span<double> patch, std::span<const double> signal, int resolution) {
  const std::size_t n = resolution, plane = n * n;
  if (resolution < 2 || signal.size() != patch.size() || signal.size() % plane != 0)
    throw InputError("coons_patch: buffers do not hold whole " + std::to_string(resolution) + "x" +
                     std::to_string(resolution) + " channels");
  const double last = static_cast<double>(n - 1);
  for (std::size_t c = 0; c < signal.size() / plane; ++c) {
    const double* f = signal.data() + c * plane;
    double* p = patch.data() + c * plane;
    const double f00 = f[0], f10 = f[n - 1], f01 = f[(n - 1) * n], f11 = f[(n - 1) * n + n - 1];
    for (std::size_t y = 0; y < n; ++y) {
      const double t = y / last;
      const double left = f[y * n], right = f[y * n + n - 1];
      for (std::size_t x = 0; x < n; ++x) {
        const double s = x / last;
        const double bottom = f[x], top = f[(n - 1) * n + x];
        const double bilinear = (1 - s) * (1 - t) * f00 + s * (1 - t) * f10 + (1 - s) * t * f01 + s * t * f11;
        p[y * n + x] = (1 - t) * bottom + t * top + (1 - s) * left + s * right - bilinear;
      }
    }
  }
}

WaveletSignal analyse(std::span<const glm::dvec3> samples, int resolution,
                      const SignalTransformOptions& options) {
  WaveletSignal out;
  out.levels = resolve_levels(resolution, options.dwt);
  if (samples.size() != std::size_t(resolution) * resolution)
    throw InputError("wavelet analysis: " + std::to_string(samples.size()) + " samples for a " +
                     std::to_string(resolution) + "x" + std::to_string(resolution) + " grid (expected " +
                     std::to_string(std::size_t(resolution) * resolution) + ")");
  out.resolution = resolution;
  out.dwt = options.dwt;
  out.dwt.levels = out.levels;
  out.boundary = options.boundary;
  std::vector<double> planar = to_planar(samples);
  out.boundary_interpolant.assign(planar.size(), 0.0);
  if (options.boundary == BoundaryHandling::coons_residual) {
    coons_patch(out.boundary_interpolant, planar, resolution);
    for (std::size_t i = 0; i < planar.size(); ++i) planar[i] -= out.boundary_interpolant[i];
  }
  out.coefficients.resize(planar.size());
  run_transform(out.coefficients, planar, resolution, out.dwt, options.backend, true);
  return out;
}

void synthesise(std::span<glm::dvec3> samples, const WaveletSignal& signal, Backend backend) {
  const std::size_t count = std::size_t(signal.resolution) * signal.resolution;
  if (samples.size() != count || signal.coefficients.size() != 3 * count ||
      signal.boundary_interpolant.size() != 3 * count)
    throw InputError("wavelet synthesis: signal of resolution " + std::to_string(signal.resolution) +
                     " does not match " + std::to_string(samples.size()) + " output samples");
  std::vector<double> planar(3 * count);
  run_transform(planar, signal.coefficients, signal.resolution, signal.dwt, backend, false);
  for (std::size_t i = 0; i < planar.size(); ++i) planar[i] += signal.boundary_interpolant[i];
  from_planar(samples, planar);
}

}  // namespace meshwave::wavelet
