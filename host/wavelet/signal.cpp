#include "host/wavelet/signal.h"

#include <algorithm>
#include <glm/vec2.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "host/common/enum_names.h"
#include "host/common/errors.h"
#include "host/wavelet/dwt_gpu.h"
#include "host/wavelet/signal_gpu_structs.h"
#include "meshwave/spirv/wavelet_signal_coons_comp.h"
#include "meshwave/spirv/wavelet_signal_extend_comp.h"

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

// Uploads `samples`, runs `record(recorder, first, second, samples)` in one
// submission and downloads both outputs (the *_gpu test entry points).
template <class Record>
void run_two_output_kernel(gpu::Context& context, std::span<float> first, std::span<float> second,
                           std::span<const float> samples, Record record) {
  gpu::Buffer sample_buffer(context, samples.size_bytes()), first_buffer(context, first.size_bytes()),
      second_buffer(context, second.size_bytes());
  sample_buffer.upload(samples);
  gpu::CommandRecorder recorder(context, 0);
  record(recorder, first_buffer, second_buffer, sample_buffer);
  recorder.submit();
  first_buffer.download(first);
  second_buffer.download(second);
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
      sizeof(WaveletCoonsPush));
}

constexpr uint32_t kExtendLocalSize = 64;  // local_size_x of shaders/wavelet_signal_extend.comp
constexpr uint32_t kExtendRows = 16;       // its kRows: output rows per workgroup

void check_extension_sizes(std::size_t extended, std::size_t patch, std::size_t samples, int resolution) {
  const std::size_t n = resolution > 0 ? std::size_t(resolution) : 0;
  if (resolution < 8 || resolution > 8192 || resolution % 8 != 0 || samples != 3 * n * n ||
      patch != 3 * n * n || extended != 12 * n * n)
    throw InputError("odd extension: " + std::to_string(samples) + " sample values and " +
                     std::to_string(extended) + " extended values for a " + std::to_string(resolution) + "x" +
                     std::to_string(resolution) +
                     " grid (expected 3 N^2 and 3 (2N)^2, N >= 8 a multiple of 8, at most 8192)");
}

template <class T>
void odd_extension(std::span<T> extended, std::span<T> patch, std::span<const T> samples, int resolution) {
  const int n = resolution, side = extended_side(n);
  const std::size_t plane = std::size_t(n) * n, extended_plane = std::size_t(side) * side;
  std::vector<ExtensionTerms> axis(side);
  for (int m = 0; m < side; ++m) axis[m] = extension_terms(m, n);
  std::vector<T> residual(plane);
  const T last = static_cast<T>(n - 1);
  for (int c = 0; c < 3; ++c) {
    const T* s = samples.data() + c * plane;
    T* p = patch.data() + c * plane;
    const T f00 = s[0], f10 = s[n - 1], f01 = s[plane - n], f11 = s[plane - 1];
    for (int y = 0; y < n; ++y) {
      const T t = static_cast<T>(y) / last;
      for (int x = 0; x < n; ++x) {
        const T u = static_cast<T>(x) / last;
        const std::size_t i = std::size_t(y) * n + x;
        p[i] = (1 - u) * (1 - t) * f00 + u * (1 - t) * f10 + (1 - u) * t * f01 + u * t * f11;
        residual[i] = s[i] - p[i];
      }
    }
    const T* in = residual.data();
    T* out = extended.data() + c * extended_plane;
    for (int y = 0; y < side; ++y) {
      const ExtensionTerms& ty = axis[y];
      for (int x = 0; x < side; ++x) {
        const ExtensionTerms& tx = axis[x];
        T value = 0;
        for (int a = 0; a < ty.terms; ++a) {
          T row = 0;
          const T* source = in + std::size_t(ty.index[a]) * n;
          for (int b = 0; b < tx.terms; ++b) row += static_cast<T>(tx.weight[b]) * source[tx.index[b]];
          value += static_cast<T>(ty.weight[a]) * row;
        }
        out[std::size_t(y) * side + x] = value;
      }
    }
  }
}

const gpu::ComputePipeline& extend_pipeline(gpu::Context& context) {
  using gpu::BindingKind;
  return gpu::cached_pipeline(context, wavelet_signal_extend_comp,
                              {BindingKind::storage_buffer, BindingKind::storage_buffer,
                               BindingKind::uniform_texel_buffer, BindingKind::uniform_texel_buffer},
                              sizeof(WaveletExtendPush));
}

}  // namespace

int transform_side(BoundaryHandling boundary, int resolution) {
  return boundary == BoundaryHandling::odd_extension ? extended_side(resolution) : resolution;
}

ExtensionTerms extension_terms(int m, int resolution) {
  const int n = resolution, origin = extension_origin(n), side = extended_side(n);
  ExtensionTerms t;
  if (m >= origin && m < origin + n) {
    t.terms = 1;
    t.index[0] = m - origin;
    t.weight[0] = 1.0;
    return t;
  }
  // q: steps past the last sample (1 .. N), through the wrap up to the first.
  const int q = ((m - (origin + n - 1)) % side + side) % side;
  const int b = n + 1 - q;  // steps before the first sample
  // Right reflection's weight: 1 for q <= N/4, smootherstep down to 0 at
  // q = 3N/4 + 1; the left one's is the rest (symmetric: w(q) + w(N+1-q) = 1).
  const double q0 = n / 4, q1 = 3 * n / 4 + 1;
  const double s = std::clamp((q - q0) / (q1 - q0), 0.0, 1.0);
  const double right = 1.0 - s * s * s * (s * (s * 6.0 - 15.0) + 10.0), left = 1.0 - right;
  if (right > 0) {
    t.index[t.terms] = n - 1, t.weight[t.terms++] = 2 * right;
    t.index[t.terms] = n - 1 - q, t.weight[t.terms++] = -right;
  }
  if (left > 0) {
    t.index[t.terms] = 0, t.weight[t.terms++] = 2 * left;
    t.index[t.terms] = b, t.weight[t.terms++] = -left;
  }
  return t;
}

int extension_source(int m, int resolution) {
  const int n = resolution, origin = extension_origin(n), side = extended_side(n);
  if (m >= origin && m < origin + n) return m - origin;
  const int q = ((m - (origin + n - 1)) % side + side) % side;
  return q <= n / 2 ? std::max(0, n - 1 - q) : std::min(n - 1, n + 1 - q);
}

void odd_extension_cpu(std::span<float> extended, std::span<float> patch, std::span<const float> samples,
                       int resolution) {
  check_extension_sizes(extended.size(), patch.size(), samples.size(), resolution);
  odd_extension<float>(extended, patch, samples, resolution);
}

void odd_extension_cpu(std::span<double> extended, std::span<double> patch, std::span<const double> samples,
                       int resolution) {
  check_extension_sizes(extended.size(), patch.size(), samples.size(), resolution);
  odd_extension<double>(extended, patch, samples, resolution);
}

void record_odd_extension(gpu::CommandRecorder& recorder, const gpu::Buffer& extended,
                          const gpu::Buffer& patch, const gpu::Buffer& samples, int resolution) {
  const WaveletExtendPush push{static_cast<uint32_t>(resolution)};
  const std::size_t bytes = 3 * std::size_t(resolution) * resolution * sizeof(float);
  const uint32_t side = static_cast<uint32_t>(extended_side(resolution));
  recorder.dispatch(extend_pipeline(recorder.context()),
                    {extended, patch, gpu::Binding::texels(samples, VK_FORMAT_R32_SFLOAT, 0, bytes),
                     gpu::Binding::texels(samples, VK_FORMAT_R32G32B32A32_SFLOAT, 0, bytes)},
                    push, gpu::group_count(side / 4, kExtendLocalSize),
                    (side + kExtendRows - 1) / kExtendRows);
}

void odd_extension_gpu(gpu::Context& context, std::span<float> extended, std::span<float> patch,
                       std::span<const float> samples, int resolution) {
  check_extension_sizes(extended.size(), patch.size(), samples.size(), resolution);
  run_two_output_kernel(context, extended, patch, samples,
                        [&](gpu::CommandRecorder& recorder, const gpu::Buffer& a, const gpu::Buffer& b,
                            const gpu::Buffer& in) { record_odd_extension(recorder, a, b, in, resolution); });
}

void restrict_to_grid(std::span<double> samples, std::span<const double> extended, int resolution, int side) {
  const std::size_t n = resolution, s = side, origin = (s - n) / 2;
  if (side < resolution || samples.size() != 3 * n * n || extended.size() != 3 * s * s)
    throw InputError("restrict_to_grid: " + std::to_string(extended.size()) + " values of a " +
                     std::to_string(side) + " grid into " + std::to_string(samples.size()) + " of a " +
                     std::to_string(resolution) + " grid");
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t y = 0; y < n; ++y)
      std::copy_n(extended.data() + c * s * s + (y + origin) * s + origin, n,
                  samples.data() + c * n * n + y * n);
}

template <class T>
std::vector<T> extend_evenly(std::span<const T> values, int resolution) {
  const int n = resolution, side = extended_side(n);
  if (values.size() != std::size_t(n) * n)
    throw InputError("extend_evenly: " + std::to_string(values.size()) + " values for a " +
                     std::to_string(n) + "x" + std::to_string(n) + " grid");
  std::vector<int> source(side);
  for (int m = 0; m < side; ++m) source[m] = extension_source(m, n);
  std::vector<T> out(std::size_t(side) * side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      out[std::size_t(y) * side + x] = values[std::size_t(source[y]) * n + source[x]];
  return out;
}
template std::vector<glm::dvec2> extend_evenly<glm::dvec2>(std::span<const glm::dvec2>, int);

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
  const WaveletCoonsPush push{static_cast<uint32_t>(resolution)};
  const std::size_t bytes = 3 * std::size_t(resolution) * resolution * sizeof(float);
  recorder.dispatch(coons_pipeline(recorder.context()),
                    {residual, patch, gpu::Binding::texels(samples, VK_FORMAT_R32G32B32A32_SFLOAT, 0, bytes)},
                    push, gpu::group_count(std::size_t(resolution) / 4, kCoonsLocalSize),
                    static_cast<uint32_t>(resolution));
}

void coons_residual_gpu(gpu::Context& context, std::span<float> residual, std::span<float> patch,
                        std::span<const float> samples, int resolution) {
  check_coons_sizes(residual.size(), patch.size(), samples.size(), 3, resolution);
  run_two_output_kernel(
      context, residual, patch, samples,
      [&](gpu::CommandRecorder& recorder, const gpu::Buffer& a, const gpu::Buffer& b, const gpu::Buffer& in) {
        record_coons_residual(recorder, a, b, in, resolution);
      });
}

const char* to_string(BoundaryHandling boundary) {
  static constexpr EnumName<BoundaryHandling> kNames[] = {{BoundaryHandling::odd_extension, "odd"},
                                                          {BoundaryHandling::coons_residual, "coons"},
                                                          {BoundaryHandling::none, "none"}};
  return name_of<BoundaryHandling>(kNames, boundary);
}

BoundaryHandling parse_boundary_handling(const std::string& name) {
  if (name == "odd") return BoundaryHandling::odd_extension;
  if (name == "coons") return BoundaryHandling::coons_residual;
  if (name == "none") return BoundaryHandling::none;
  throw UsageError("unknown boundary handling '" + name + "' (choose one of: odd, coons, none)");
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
  out.side = transform_side(options.boundary, resolution);
  out.dwt = options.dwt;
  out.dwt.levels = out.levels;
  out.boundary = options.boundary;
  std::vector<double> planar = to_planar(samples);
  out.boundary_interpolant.assign(planar.size(), 0.0);
  if (options.boundary == BoundaryHandling::coons_residual) {
    coons_patch(out.boundary_interpolant, planar, resolution);
    for (std::size_t i = 0; i < planar.size(); ++i) planar[i] -= out.boundary_interpolant[i];
  } else if (options.boundary == BoundaryHandling::odd_extension) {
    std::vector<double> extended(3 * std::size_t(out.side) * out.side);
    odd_extension_cpu(extended, out.boundary_interpolant, planar, resolution);
    planar = std::move(extended);
  }
  out.coefficients.resize(planar.size());
  run_transform(out.coefficients, planar, out.side, out.dwt, options.backend, true);
  return out;
}

void synthesise(std::span<glm::dvec3> samples, const WaveletSignal& signal, Backend backend) {
  const std::size_t count = std::size_t(signal.resolution) * signal.resolution;
  const std::size_t side = signal.side > 0 ? std::size_t(signal.side) : std::size_t(signal.resolution);
  if (samples.size() != count || signal.coefficients.size() != 3 * side * side ||
      signal.boundary_interpolant.size() != 3 * count)
    throw InputError("wavelet synthesis: signal of resolution " + std::to_string(signal.resolution) +
                     " does not match " + std::to_string(samples.size()) + " output samples");
  std::vector<double> planar(3 * side * side);
  run_transform(planar, signal.coefficients, static_cast<int>(side), signal.dwt, backend, false);
  if (side != std::size_t(signal.resolution)) {
    std::vector<double> middle(3 * count);
    restrict_to_grid(middle, planar, signal.resolution, static_cast<int>(side));
    planar = std::move(middle);
  }
  for (std::size_t i = 0; i < planar.size(); ++i) planar[i] += signal.boundary_interpolant[i];
  from_planar(samples, planar);
}

}  // namespace meshwave::wavelet
