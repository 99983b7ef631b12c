#include "host/wavelet/dwt_gpu.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "host/common/errors.h"
#include "host/wavelet/dwt_gpu_structs.h"
#include "meshwave/spirv/wavelet_forward_comp.h"
#include "meshwave/spirv/wavelet_forward_fused_comp.h"
#include "meshwave/spirv/wavelet_forward_fused_vec4_comp.h"
#include "meshwave/spirv/wavelet_inverse_comp.h"
#include "meshwave/spirv/wavelet_inverse_fused_comp.h"
#include "meshwave/spirv/wavelet_inverse_fused_vec4_comp.h"

namespace meshwave::wavelet {
namespace {

constexpr uint32_t kTile = 32;        // TILE in shaders/wavelet_level.glsl
constexpr uint32_t kFusedMin = 16;    // smallest band side the fused passes handle
constexpr uint32_t kStripRows = 64;   // STRIP_ROWS in shaders/wavelet_common.glsl
constexpr uint32_t kFusedLocal = 64;  // local_size_x of the fused passes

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

uint32_t log2_of(uint32_t v) {
  uint32_t r = 0;
  while ((1u << r) < v) ++r;
  return r;
}

// Where a band lies: float offset, row stride, channel stride.
struct BandPlace {
  const gpu::Buffer* buffer;
  uint32_t offset, stride, channel_stride;
};

}  // namespace

struct Dwt2Gpu::Pipelines {
  gpu::ComputePipeline forward_fused, inverse_fused;  // bands of side >= kFusedMin
  gpu::ComputePipeline forward_tile, inverse_tile;    // bands of side < kFusedMin
};

Dwt2Gpu::Dwt2Gpu(gpu::Context& context, int resolution, int channels, const DwtOptions& options,
                 GpuStores stores)
    : resolution_(resolution), channels_(channels), levels_(resolve_levels(resolution, options)) {
  if (channels < 1 || channels > 64)
    throw InputError("wavelet transform: channel count " + std::to_string(channels) + " is not in 1..64");
  // Every pass binds whole buffers as storage buffers and as vec4 texel views.
  const VkPhysicalDeviceLimits& limits = context.properties().limits;
  const std::size_t bytes = std::size_t(channels) * plane(resolution) * 4;
  if (bytes > limits.maxStorageBufferRange || bytes / 16 > limits.maxTexelBufferElements)
    throw InputError("wavelet transform: " + std::to_string(channels) + " channels of " +
                     std::to_string(resolution) + "x" + std::to_string(resolution) + " floats (" +
                     std::to_string(bytes) + " bytes) exceed the device's buffer limits (" +
                     std::to_string(limits.maxStorageBufferRange) + " bytes, " +
                     std::to_string(limits.maxTexelBufferElements) + " texels)");
  // Allocated once and never freed, emptied per context (gpu::Context::on_destroy).
  static std::mutex& mutex = *new std::mutex;
  static auto& cache =
      *new std::map<std::tuple<gpu::Context*, Family, Mode, bool>, std::shared_ptr<const Pipelines>>;
  static const bool hooked =
      (gpu::Context::on_destroy([](gpu::Context& gone) {
         std::lock_guard<std::mutex> lock(mutex);
         std::erase_if(cache, [&](const auto& e) { return std::get<0>(e.first) == &gone; });
       }),
       true);
  (void)hooked;
  const bool wide = stores == GpuStores::widest && context.shader_int64();
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[{&context, options.family, options.mode, wide}];
    if (!slot) {
      using gpu::BindingKind;
      const PolyphaseTaps taps = polyphase_taps(options.family);
      const gpu::Specialization fwd = specialization(taps, taps.forward, options.mode);
      const gpu::Specialization inv = specialization(taps, taps.inverse, options.mode);
      constexpr uint32_t push = sizeof(WaveletLevelPush);
      auto p = std::make_shared<Pipelines>();
      p->forward_fused = gpu::ComputePipeline(
          context,
          wide ? std::span<const uint32_t>(wavelet_forward_fused_comp)
               : std::span<const uint32_t>(wavelet_forward_fused_vec4_comp),
          {BindingKind::uniform_texel_buffer, BindingKind::storage_buffer, BindingKind::storage_buffer}, push,
          fwd);
      p->inverse_fused = gpu::ComputePipeline(
          context,
          wide ? std::span<const uint32_t>(wavelet_inverse_fused_comp)
               : std::span<const uint32_t>(wavelet_inverse_fused_vec4_comp),
          {BindingKind::storage_buffer, BindingKind::uniform_texel_buffer, BindingKind::uniform_texel_buffer},
          push, inv);
      p->forward_tile = gpu::ComputePipeline(context, wavelet_forward_comp, 3, push, fwd);
      p->inverse_tile = gpu::ComputePipeline(context, wavelet_inverse_comp, 3, push, inv);
      slot = std::move(p);
    }
    pipelines_ = slot;
  }
  // Two scratch regions for the LL bands between levels: A holds the bands
  // of odd levels (side <= N/2), B those of even levels (side <= N/4).
  const std::size_t region_a = std::size_t(channels) * plane(resolution / 2);
  const std::size_t region_b = std::size_t(channels) * plane(std::max(resolution / 4, 1));
  scratch_ = gpu::Buffer(context, (region_a + region_b) * 4);
}

std::size_t Dwt2Gpu::buffer_bytes() const {
  return std::size_t(channels_) * plane(resolution_) * 4;
}

namespace {

// The scratch place of the LL band of `level` (side N >> level; level >= 1).
BandPlace scratch_band(const gpu::Buffer& scratch, uint32_t full, uint32_t channels, int level) {
  const uint32_t side = full >> level;
  const uint32_t offset = level % 2 == 1 ? 0u : channels * (full / 2) * (full / 2);
  return {&scratch, offset, side, side * side};
}

WaveletLevelPush level_push(uint32_t n, const BandPlace& plain, const BandPlace& low, uint32_t full) {
  WaveletLevelPush p{};
  p.n = n;
  p.block_shift = n >= kFusedMin ? log2_of(n / 16) : 0;
  p.plain_offset = plain.offset;
  p.plain_stride = plain.stride;
  p.plain_channel_stride = plain.channel_stride;
  p.low_offset = low.offset;
  p.low_stride = low.stride;
  p.low_channel_stride = low.channel_stride;
  p.detail_stride = full;
  p.detail_channel_stride = full * full;
  return p;
}

gpu::Binding texels(const gpu::Buffer& buffer) {
  return gpu::Binding::texels(buffer, VK_FORMAT_R32G32B32A32_SFLOAT);
}

}  // namespace

void Dwt2Gpu::record_forward(gpu::CommandRecorder& recorder, const gpu::Buffer& coefficients,
                             const gpu::Buffer& signal, std::vector<int>* pass_timestamps) const {
  if (coefficients.size() < buffer_bytes() || signal.size() < buffer_bytes())
    throw InputError("wavelet transform: buffers smaller than " + std::to_string(buffer_bytes()) + " bytes");
  if (coefficients.handle() == signal.handle())
    throw InputError("wavelet transform: signal and coefficients must be distinct buffers");
  // Level l reads the plain band (the signal, then the LL band of level
  // l - 1 in a scratch region), writes its details into `coefficients` and
  // its LL band into the other scratch region, or into `coefficients` at the
  // last level. No pass writes what it reads.
  const uint32_t full = resolution_, ch = channels_;
  BandPlace plain{&signal, 0, full, full * full};
  for (int level = 1; level <= levels_; ++level) {
    const uint32_t n = full >> (level - 1);
    const BandPlace low = level == levels_ ? BandPlace{&coefficients, 0, full, full * full}
                                           : scratch_band(scratch_, full, ch, level);
    const WaveletLevelPush push = level_push(n, plain, low, full);
    if (n >= kFusedMin) {
      const uint32_t blocks = (n / 16) * gpu::group_count(n, kStripRows);
      recorder.dispatch(pipelines_->forward_fused, {texels(*plain.buffer), coefficients, *low.buffer}, push,
                        gpu::group_count(blocks, kFusedLocal), 1, ch);
    } else {
      const uint32_t groups = gpu::group_count(n, kTile);
      recorder.dispatch(pipelines_->forward_tile, {*plain.buffer, *low.buffer, coefficients}, push, groups,
                        groups, ch);
    }
    recorder.barrier();
    if (pass_timestamps) pass_timestamps->push_back(recorder.timestamp());
    plain = low;
  }
}

void Dwt2Gpu::record_inverse(gpu::CommandRecorder& recorder, const gpu::Buffer& signal,
                             const gpu::Buffer& coefficients, std::vector<int>* pass_timestamps) const {
  if (coefficients.size() < buffer_bytes() || signal.size() < buffer_bytes())
    throw InputError("wavelet transform: buffers smaller than " + std::to_string(buffer_bytes()) + " bytes");
  if (coefficients.handle() == signal.handle())
    throw InputError("wavelet transform: signal and coefficients must be distinct buffers");
  // Level l reads its LL band (from `coefficients` at the coarsest level,
  // then from the scratch region the previous pass wrote) and its details
  // from `coefficients`, and writes the plain band into the other scratch
  // region, or into `signal` at level 1. No pass writes what it reads.
  const uint32_t full = resolution_, ch = channels_;
  BandPlace low{&coefficients, 0, full, full * full};
  for (int level = levels_; level >= 1; --level) {
    const uint32_t n = full >> (level - 1);
    const BandPlace plain =
        level == 1 ? BandPlace{&signal, 0, full, full * full} : scratch_band(scratch_, full, ch, level - 1);
    const WaveletLevelPush push = level_push(n, plain, low, full);
    if (n >= kFusedMin) {
      const uint32_t blocks = (n / 16) * gpu::group_count(n, kStripRows);
      recorder.dispatch(pipelines_->inverse_fused, {*plain.buffer, texels(*low.buffer), texels(coefficients)},
                        push, gpu::group_count(blocks, kFusedLocal), 1, ch);
    } else {
      const uint32_t groups = gpu::group_count(n, kTile);
      recorder.dispatch(pipelines_->inverse_tile, {*plain.buffer, *low.buffer, coefficients}, push, groups,
                        groups, ch);
    }
    recorder.barrier();
    if (pass_timestamps) pass_timestamps->push_back(recorder.timestamp());
    low = plain;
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
