#include "host/wavelet/dwt_gpu.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "host/common/errors.h"
#include "host/gpu/shader_structs.h"
#include "meshwave/spirv/wavelet_forward_cols_comp.h"
#include "meshwave/spirv/wavelet_forward_comp.h"
#include "meshwave/spirv/wavelet_forward_rows_comp.h"
#include "meshwave/spirv/wavelet_inverse_cols_comp.h"
#include "meshwave/spirv/wavelet_inverse_comp.h"
#include "meshwave/spirv/wavelet_inverse_rows_comp.h"

namespace meshwave::wavelet {
namespace {

constexpr uint32_t kTile = 32;       // TILE in shaders/wavelet_level.glsl
constexpr uint32_t kVectorMin = 16;  // smallest band side the vec4 row/column passes handle
// local_size of the row passes (8-sample segments x rows) and the column
// passes (vec4 columns x 8-row blocks), as in the shaders.
constexpr uint32_t kRowsLocal[2] = {16, 16};
constexpr uint32_t kColsLocal[2] = {32, 8};

gpu::Specialization specialization(const PolyphaseTaps& taps,
                                   const std::array<std::array<float, 9>, 2>& table, Mode mode) {
  gpu::Specialization s;
  s.values.push_back(static_cast<uint32_t>(taps.radius));
  for (int parity = 0; parity < 2; ++parity)
    for (float t : table[parity]) s.values.push_back(gpu::Specialization::f(t));
  s.values.push_back(mode == Mode::symmetric ? 1u : 0u);
  return s;
}

std::size_t plane(std::size_t side) {
  return side * side;
}

}  // namespace

struct Dwt2Gpu::Pipelines {
  gpu::ComputePipeline forward_rows, forward_cols, inverse_rows, inverse_cols;
  gpu::ComputePipeline forward_tile, inverse_tile;  // bands of side < kVectorMin
};

Dwt2Gpu::Dwt2Gpu(gpu::Context& context, int resolution, int channels, const DwtOptions& options)
    : resolution_(resolution), channels_(channels), levels_(resolve_levels(resolution, options)) {
  if (channels < 1 || channels > 64)
    throw InputError("wavelet transform: channel count " + std::to_string(channels) + " is not in 1..64");
  static std::mutex mutex;
  static std::map<std::tuple<gpu::Context*, Family, Mode>, std::shared_ptr<const Pipelines>> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[{&context, options.family, options.mode}];
    if (!slot) {
      const PolyphaseTaps taps = polyphase_taps(options.family);
      const gpu::Specialization fwd = specialization(taps, taps.forward, options.mode);
      const gpu::Specialization inv = specialization(taps, taps.inverse, options.mode);
      constexpr uint32_t push = sizeof(gpu::WaveletLevelPush);
      auto p = std::make_shared<Pipelines>();
      p->forward_rows = gpu::ComputePipeline(context, wavelet_forward_rows_comp, 2, push, fwd);
      p->forward_cols = gpu::ComputePipeline(context, wavelet_forward_cols_comp, 2, push, fwd);
      p->inverse_cols = gpu::ComputePipeline(context, wavelet_inverse_cols_comp, 2, push, inv);
      p->inverse_rows = gpu::ComputePipeline(context, wavelet_inverse_rows_comp, 2, push, inv);
      p->forward_tile = gpu::ComputePipeline(context, wavelet_forward_comp, 3, push, fwd);
      p->inverse_tile = gpu::ComputePipeline(context, wavelet_inverse_comp, 3, push, inv);
      slot = std::move(p);
    }
    pipelines_ = slot;
  }
  rows_ = gpu::Buffer(context, std::size_t(channels) * plane(resolution) * 4);
}

std::size_t Dwt2Gpu::buffer_bytes() const {
  return std::size_t(channels_) * plane(resolution_) * 4;
}

void Dwt2Gpu::record_forward(gpu::CommandRecorder& recorder, const gpu::Buffer& coefficients,
                             const gpu::Buffer& signal, std::vector<int>* pass_timestamps) const {
  if (coefficients.size() < buffer_bytes() || signal.size() < buffer_bytes())
    throw InputError("wavelet transform: buffers smaller than " + std::to_string(buffer_bytes()) + " bytes");
  if (coefficients.handle() == signal.handle())
    throw InputError("wavelet transform: signal and coefficients must be distinct buffers");
  const auto stamp = [&] {
    if (pass_timestamps) pass_timestamps->push_back(recorder.timestamp());
  };
  // Level 1 reads the signal; every later level reads the LL band left in
  // place in `coefficients` (stride N) and overwrites it with its subbands.
  const uint32_t full = resolution_;
  for (int level = 1; level <= levels_; ++level) {
    const uint32_t n = full >> (level - 1);
    const gpu::Buffer& plain = level == 1 ? signal : coefficients;
    const gpu::WaveletLevelPush push{n, full, full * full, full, full * full, full, full * full, 0};
    if (n >= kVectorMin) {
      recorder.dispatch(pipelines_->forward_rows, {plain, rows_}, push,
                        gpu::group_count(n / 16, kRowsLocal[0]), gpu::group_count(n, kRowsLocal[1]),
                        channels_);
      recorder.barrier();
      stamp();
      recorder.dispatch(pipelines_->forward_cols, {rows_, coefficients}, push,
                        gpu::group_count(n / 4, kColsLocal[0]), gpu::group_count(n / 16, kColsLocal[1]),
                        channels_);
    } else {  // one workgroup per channel: reads its whole band before writing
      const uint32_t groups = gpu::group_count(n, kTile);
      recorder.dispatch(pipelines_->forward_tile, {plain, coefficients, coefficients}, push, groups, groups,
                        channels_);
    }
    recorder.barrier();
    stamp();
  }
}

void Dwt2Gpu::record_inverse(gpu::CommandRecorder& recorder, const gpu::Buffer& signal,
                             const gpu::Buffer& coefficients, std::vector<int>* pass_timestamps) const {
  if (coefficients.size() < buffer_bytes() || signal.size() < buffer_bytes())
    throw InputError("wavelet transform: buffers smaller than " + std::to_string(buffer_bytes()) + " bytes");
  if (coefficients.handle() == signal.handle())
    throw InputError("wavelet transform: signal and coefficients must be distinct buffers");
  const auto stamp = [&] {
    if (pass_timestamps) pass_timestamps->push_back(recorder.timestamp());
  };
  // The reconstruction runs in place in `signal`, which starts as a copy of
  // the coefficients: each level reads its LL band and details there (stride
  // N) and writes the next finer LL band over them.
  recorder.copy(coefficients, signal, buffer_bytes());
  recorder.barrier();
  stamp();
  const uint32_t full = resolution_;
  for (int level = levels_; level >= 1; --level) {
    const uint32_t n = full >> (level - 1);
    const gpu::WaveletLevelPush push{n, full, full * full, full, full * full, full, full * full, 0};
    if (n >= kVectorMin) {
      recorder.dispatch(pipelines_->inverse_cols, {rows_, signal}, push,
                        gpu::group_count(n / 4, kColsLocal[0]), gpu::group_count(n / 16, kColsLocal[1]),
                        channels_);
      recorder.barrier();
      stamp();
      recorder.dispatch(pipelines_->inverse_rows, {signal, rows_}, push,
                        gpu::group_count(n / 16, kRowsLocal[0]), gpu::group_count(n, kRowsLocal[1]),
                        channels_);
    } else {
      const uint32_t groups = gpu::group_count(n, kTile);
      recorder.dispatch(pipelines_->inverse_tile, {signal, signal, signal}, push, groups, groups, channels_);
    }
    recorder.barrier();
    stamp();
  }
}

namespace {

int channel_count(std::size_t a, std::size_t b, int resolution, const char* what) {
  const std::size_t p = plane(resolution);
  if (resolution <= 0 || a != b || a == 0 || a % p != 0)
    throw InputError(std::string(what) + ": buffers of " + std::to_string(a) + " and " + std::to_string(b) +
                     " values do not hold whole " + std::to_string(resolution) + "x" +
                     std::to_string(resolution) + " channels of equal count");
  return static_cast<int>(a / p);
}

}  // namespace

void dwt2_forward_gpu(gpu::Context& context, std::span<float> coefficients, std::span<const float> signal,
                      int resolution, const DwtOptions& options) {
  resolve_levels(resolution, options);
  const int channels = channel_count(coefficients.size(), signal.size(), resolution, "dwt2_forward_gpu");
  const Dwt2Gpu dwt(context, resolution, channels, options);
  gpu::Buffer in(context, dwt.buffer_bytes()), out(context, dwt.buffer_bytes());
  in.upload(signal);
  gpu::CommandRecorder recorder(context, 0);
  dwt.record_forward(recorder, out, in);
  recorder.submit();
  out.download(coefficients);
}

void dwt2_inverse_gpu(gpu::Context& context, std::span<float> signal, std::span<const float> coefficients,
                      int resolution, const DwtOptions& options) {
  resolve_levels(resolution, options);
  const int channels = channel_count(signal.size(), coefficients.size(), resolution, "dwt2_inverse_gpu");
  const Dwt2Gpu dwt(context, resolution, channels, options);
  gpu::Buffer in(context, dwt.buffer_bytes()), out(context, dwt.buffer_bytes());
  in.upload(coefficients);
  gpu::CommandRecorder recorder(context, 0);
  dwt.record_inverse(recorder, out, in);
  recorder.submit();
  out.download(signal);
}

}  // namespace meshwave::wavelet
