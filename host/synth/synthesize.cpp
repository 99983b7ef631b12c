#include "host/synth/synthesize.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>

#include "host/common/errors.h"
#include "host/synth/synthesize_gpu_structs.h"
#include "meshwave/spirv/synth_blend_comp.h"
#include "meshwave/spirv/synth_deformation_comp.h"
#include "meshwave/spirv/synth_spectrum_comp.h"

namespace meshwave::synth {

namespace {

constexpr uint32_t kTile = 16;  // local_size_x = local_size_y of both shaders

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

struct Pipelines {
  gpu::ComputePipeline spectrum;
  gpu::ComputePipeline blend;
  gpu::ComputePipeline deformation;
};

const Pipelines& pipelines(gpu::Context& context) {
  // Allocated once and never freed, emptied per context (gpu::Context::on_destroy).
  static std::mutex& mutex = *new std::mutex;
  static auto& cache = *new std::map<gpu::Context*, std::unique_ptr<Pipelines>>;
  static const bool hooked = (gpu::Context::on_destroy([](gpu::Context& gone) {
                                std::lock_guard<std::mutex> lock(mutex);
                                cache.erase(&gone);
                              }),
                              true);
  (void)hooked;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[&context];
  if (!slot) {
    slot = std::make_unique<Pipelines>();
    slot->spectrum = gpu::ComputePipeline(context, synth_spectrum_comp, 6, sizeof(SynthSpectrumPush));
    slot->blend = gpu::ComputePipeline(context, synth_blend_comp, 4, sizeof(SynthBlendPush));
    slot->deformation =
        gpu::ComputePipeline(context, synth_deformation_comp,
                             std::vector<gpu::BindingKind>{
                                 gpu::BindingKind::storage_buffer, gpu::BindingKind::uniform_texel_buffer,
                                 gpu::BindingKind::uniform_texel_buffer, gpu::BindingKind::storage_buffer},
                             sizeof(SynthSpectrumPush));
  }
  return *slot;
}

void check_sizes(const SpectrumLayout& layout, std::initializer_list<std::size_t> sizes, const char* what) {
  for (std::size_t size : sizes)
    if (size != layout.element_count)
      throw InputError(std::string(what) + ": an array holds " + std::to_string(size) +
                       " values, the layout " + std::to_string(layout.element_count));
}

void check_mask(const SpectrumLayout& layout, std::size_t size) {
  if (size != std::size_t(layout.resolution) * layout.resolution)
    throw InputError("blend: the mask holds " + std::to_string(size) + " values, expected " +
                     std::to_string(std::size_t(layout.resolution) * layout.resolution));
}

}  // namespace

// ---- plan --------------------------------------------------------------------

std::vector<float> SynthesisPlan::packed_gains() const {
  const uint32_t levels = layout.levels;
  const std::size_t entries = BandGains::size(levels);
  std::vector<float> packed(tables.size() * entries * 2);
  for (std::size_t t = 0; t < tables.size(); ++t)
    for (std::size_t e = 0; e < entries; ++e) {
      packed[(t * entries + e) * 2] = tables[t].original[e];
      packed[(t * entries + e) * 2 + 1] = tables[t].deformation[e];
    }
  return packed;
}

bool SynthesisPlan::is_identity() const {
  if (tables.size() != 1 || !separate.empty()) return false;
  auto ones = [](const std::vector<float>& g) {
    return std::all_of(g.begin(), g.end(), [](float x) { return x == 1.0f; });
  };
  return ones(tables[0].original) && ones(tables[0].deformation);
}

SynthesisPlan uniform_plan(const BandGains& gains, const SpectrumLayout& layout, const std::string& wavelet) {
  layout.validate();
  if (gains.levels != layout.levels || gains.original.size() != BandGains::size(layout.levels) ||
      gains.deformation.size() != BandGains::size(layout.levels))
    throw InputError("synthesis plan: gains for " + std::to_string(gains.levels) +
                     " levels, the layout has " + std::to_string(layout.levels));
  SynthesisPlan plan;
  plan.layout = layout;
  plan.wavelet = wavelet;
  plan.tables.push_back(gains);
  plan.pyramid_size = mask_pyramid_size(layout.resolution, layout.levels);
  return plan;
}

SynthesisPlan plan_synthesis(const Filter& filter, const SpectrumLayout& layout,
                             const RegionGeometry& geometry, const SynthesisOptions& options) {
  const std::string wavelet =
      lower(!options.wavelet.empty() ? options.wavelet
                                     : (!filter.wavelet.empty() ? filter.wavelet : kDefaultWavelet));
  SynthesisPlan plan = uniform_plan(resolve_global_gains(filter, layout.levels), layout, wavelet);
  if (!filter.regions.empty() && geometry.resolution != layout.resolution)
    throw InputError("synthesis plan: the region geometry is for a " + std::to_string(geometry.resolution) +
                     "-grid, the layout " + std::to_string(layout.resolution));
  for (std::size_t i = 0; i < filter.regions.size(); ++i) {
    const Region& region = filter.regions[i];
    std::vector<float> mask = region_mask(region, geometry);
    for (float& m : mask)
      if (m < options.mask_floor) m = 0.0f;
    BandGains gains = resolve_region_gains(filter, region, layout.levels);
    const std::string label = region.label.empty() ? "regions[" + std::to_string(i) + "]" : region.label;
    if (!region.wavelet.empty() && lower(region.wavelet) != wavelet) {
      plan.separate.push_back({lower(region.wavelet), std::move(gains), std::move(mask), label});
      continue;
    }
    std::vector<float> pyramid = mask_pyramid(mask, layout.resolution, layout.levels);
    for (float& m : pyramid)
      if (m < options.mask_floor) m = 0.0f;
    plan.tables.push_back(std::move(gains));
    plan.mask_pyramids.insert(plan.mask_pyramids.end(), pyramid.begin(), pyramid.end());
  }
  return plan;
}

// ---- CPU references ----------------------------------------------------------

template <class T>
void synthesize_spectrum_cpu(std::span<T> out, std::span<const T> original, std::span<const T> proxy,
                             std::span<const T> edited, const SynthesisPlan& plan) {
  const SpectrumLayout& layout = plan.layout;
  check_sizes(layout, {out.size(), original.size(), proxy.size(), edited.size()}, "synthesis");
  const uint32_t n = layout.resolution;
  const uint32_t regions = plan.region_count();
  for (uint32_t row = 0; row < n; ++row) {
    for (uint32_t column = 0; column < n; ++column) {
      const CoefficientSite site = layout.site(row, column);
      double g_original[kChannelCount], g_deformation[kChannelCount];
      for (uint32_t c = 0; c < kChannelCount; ++c) {
        const std::size_t e = BandGains::index(site.level, site.band, c);
        g_original[c] = plan.tables[0].original[e];
        g_deformation[c] = plan.tables[0].deformation[e];
      }
      const std::size_t cell = mask_pyramid_offset(n, site.level) +
                               std::size_t(site.band_row) * (n >> site.level) + site.band_column;
      for (uint32_t k = 0; k < regions; ++k) {
        const double weight = plan.mask_pyramids[k * plan.pyramid_size + cell];
        if (weight == 0.0) continue;
        for (uint32_t c = 0; c < kChannelCount; ++c) {
          const std::size_t e = BandGains::index(site.level, site.band, c);
          g_original[c] += weight * (double(plan.tables[k + 1].original[e]) - g_original[c]);
          g_deformation[c] += weight * (double(plan.tables[k + 1].deformation[e]) - g_deformation[c]);
        }
      }
      for (uint32_t c = 0; c < kChannelCount; ++c) {
        const std::size_t i = layout.index(c, row, column);
        out[i] = static_cast<T>(g_original[c] * double(original[i]) +
                                g_deformation[c] * (double(edited[i]) - double(proxy[i])));
      }
    }
  }
}

template <class T>
void synthesize_deformation_cpu(std::span<T> out, std::span<const T> deformation, const SynthesisPlan& plan) {
  const SpectrumLayout& layout = plan.layout;
  check_sizes(layout, {out.size(), deformation.size()}, "deformation synthesis");
  const uint32_t n = layout.resolution;
  const uint32_t regions = plan.region_count();
  for (uint32_t row = 0; row < n; ++row) {
    for (uint32_t column = 0; column < n; ++column) {
      const CoefficientSite site = layout.site(row, column);
      double g[kChannelCount];
      for (uint32_t c = 0; c < kChannelCount; ++c)
        g[c] = plan.tables[0].deformation[BandGains::index(site.level, site.band, c)];
      const std::size_t cell = mask_pyramid_offset(n, site.level) +
                               std::size_t(site.band_row) * (n >> site.level) + site.band_column;
      for (uint32_t k = 0; k < regions; ++k) {
        const double weight = plan.mask_pyramids[k * plan.pyramid_size + cell];
        if (weight == 0.0) continue;
        for (uint32_t c = 0; c < kChannelCount; ++c)
          g[c] += weight *
                  (double(plan.tables[k + 1].deformation[BandGains::index(site.level, site.band, c)]) - g[c]);
      }
      for (uint32_t c = 0; c < kChannelCount; ++c) {
        const std::size_t i = layout.index(c, row, column);
        out[i] = static_cast<T>(g[c] * double(deformation[i]));
      }
    }
  }
}

SynthesisPlan original_change_plan(const SynthesisPlan& plan) {
  SynthesisPlan change = plan;
  for (BandGains& table : change.tables) {
    for (float& g : table.original) g -= 1.0f;
    std::fill(table.deformation.begin(), table.deformation.end(), 0.0f);
  }
  change.separate.clear();
  return change;
}

bool changes_original(const SynthesisPlan& plan) {
  for (const BandGains& table : plan.tables)
    for (float g : table.original)
      if (g != 1.0f) return true;
  return false;
}

template <class T>
void blend_signals_cpu(std::span<T> out, std::span<const T> base, std::span<const T> region,
                       std::span<const float> mask, const SpectrumLayout& layout) {
  check_sizes(layout, {out.size(), base.size(), region.size()}, "blend");
  check_mask(layout, mask.size());
  const uint32_t n = layout.resolution;
  for (uint32_t row = 0; row < n; ++row)
    for (uint32_t column = 0; column < n; ++column) {
      const double weight = mask[std::size_t(row) * n + column];
      for (uint32_t c = 0; c < kChannelCount; ++c) {
        const std::size_t i = layout.index(c, row, column);
        out[i] = static_cast<T>(double(base[i]) + weight * (double(region[i]) - double(base[i])));
      }
    }
}

template void synthesize_spectrum_cpu<float>(std::span<float>, std::span<const float>, std::span<const float>,
                                             std::span<const float>, const SynthesisPlan&);
template void synthesize_spectrum_cpu<double>(std::span<double>, std::span<const double>,
                                              std::span<const double>, std::span<const double>,
                                              const SynthesisPlan&);
template void synthesize_deformation_cpu<float>(std::span<float>, std::span<const float>,
                                                const SynthesisPlan&);
template void synthesize_deformation_cpu<double>(std::span<double>, std::span<const double>,
                                                 const SynthesisPlan&);
template void blend_signals_cpu<float>(std::span<float>, std::span<const float>, std::span<const float>,
                                       std::span<const float>, const SpectrumLayout&);
template void blend_signals_cpu<double>(std::span<double>, std::span<const double>, std::span<const double>,
                                        std::span<const float>, const SpectrumLayout&);

// ---- GPU ---------------------------------------------------------------------

GpuSynthesizer::GpuSynthesizer(gpu::Context& context, const SynthesisPlan& plan)
    : context_(&context),
      layout_(plan.layout),
      region_count_(plan.region_count()),
      pyramid_size_(plan.pyramid_size) {
  layout_.validate();
  const std::vector<float> packed = plan.packed_gains();
  gains_ = gpu::Buffer(context, packed.size() * sizeof(float));
  gains_.upload(packed);
  // g_D alone as one RGBA32F texel per (table, level, band) for shaders/synth_deformation.comp.
  std::vector<float> deformation_gains;
  for (const BandGains& table : plan.tables)
    for (uint32_t level = 1; level <= layout_.levels; ++level)
      for (uint32_t band = 0; band < kSubbandCount; ++band) {
        for (uint32_t c = 0; c < kChannelCount; ++c)
          deformation_gains.push_back(table.deformation[BandGains::index(level, Subband(band), c)]);
        deformation_gains.push_back(0.0f);
      }
  deformation_gains_ = gpu::Buffer(context, deformation_gains.size() * sizeof(float));
  deformation_gains_.upload(deformation_gains);
  masks_ = gpu::Buffer(context, std::max<std::size_t>(plan.mask_pyramids.size(), 4) * sizeof(float));
  if (!plan.mask_pyramids.empty()) masks_.upload(plan.mask_pyramids);
  pipelines(context);  // build the pipelines now, not inside the first timed edit
}

void GpuSynthesizer::record(gpu::CommandRecorder& recorder, const gpu::Buffer& out,
                            const gpu::Buffer& original, const gpu::Buffer& proxy,
                            const gpu::Buffer& edited) const {
  const SynthSpectrumPush push{
      layout_.resolution,     layout_.levels,     region_count_,         static_cast<uint32_t>(pyramid_size_),
      layout_.channel_stride, layout_.row_stride, layout_.column_stride, 0};
  const uint32_t groups = gpu::group_count(layout_.resolution, kTile);
  recorder.dispatch(pipelines(*context_).spectrum, {out, original, proxy, edited, gains_, masks_}, push,
                    groups, groups);
}

void GpuSynthesizer::record_deformation(gpu::CommandRecorder& recorder, const gpu::Buffer& out,
                                        const gpu::Buffer& deformation) const {
  const SynthSpectrumPush push{
      layout_.resolution,     layout_.levels,     region_count_,         static_cast<uint32_t>(pyramid_size_),
      layout_.channel_stride, layout_.row_stride, layout_.column_stride, 0};
  if (layout_.column_stride != 1 || layout_.row_stride % 4 != 0 || layout_.channel_stride % 4 != 0 ||
      layout_.resolution % 4 != 0)
    throw InputError(
        "deformation synthesis on the GPU: needs 4 consecutive columns per texel (column stride 1, "
        "row and channel strides and N multiples of 4); the layout has strides " +
        std::to_string(layout_.channel_stride) + ", " + std::to_string(layout_.row_stride) + ", " +
        std::to_string(layout_.column_stride) + " at N = " + std::to_string(layout_.resolution));
  const uint32_t groups = gpu::group_count(layout_.resolution, kTile);
  const gpu::Binding texels = gpu::Binding::texels(deformation, VK_FORMAT_R32G32B32A32_SFLOAT, 0,
                                                   std::size_t(layout_.element_count) * sizeof(float));
  recorder.dispatch(
      pipelines(*context_).deformation,
      {out, texels, gpu::Binding::texels(deformation_gains_, VK_FORMAT_R32G32B32A32_SFLOAT), masks_}, push,
      groups, groups);
}

void GpuSynthesizer::record_blend(gpu::CommandRecorder& recorder, const gpu::Buffer& out,
                                  const gpu::Buffer& base, const gpu::Buffer& region,
                                  const gpu::Buffer& mask) const {
  const SynthBlendPush push{layout_.resolution, layout_.channel_stride, layout_.row_stride,
                            layout_.column_stride};
  const uint32_t groups = gpu::group_count(layout_.resolution, kTile);
  recorder.dispatch(pipelines(*context_).blend, {out, base, region, mask}, push, groups, groups);
}

void synthesize_spectrum_gpu(gpu::Context& context, std::span<float> out, std::span<const float> original,
                             std::span<const float> proxy, std::span<const float> edited,
                             const SynthesisPlan& plan) {
  check_sizes(plan.layout, {out.size(), original.size(), proxy.size(), edited.size()}, "synthesis");
  const std::size_t bytes = original.size_bytes();
  gpu::Buffer original_buffer(context, bytes), proxy_buffer(context, bytes), edited_buffer(context, bytes),
      out_buffer(context, bytes);
  original_buffer.upload(original);
  proxy_buffer.upload(proxy);
  edited_buffer.upload(edited);
  out_buffer.upload(std::span<const float>(out));  // keeps lanes the layout does not address
  const GpuSynthesizer synthesizer(context, plan);
  gpu::CommandRecorder recorder(context, 0);
  synthesizer.record(recorder, out_buffer, original_buffer, proxy_buffer, edited_buffer);
  recorder.submit();
  out_buffer.download(out);
}

void synthesize_deformation_gpu(gpu::Context& context, std::span<float> out,
                                std::span<const float> deformation, const SynthesisPlan& plan) {
  check_sizes(plan.layout, {out.size(), deformation.size()}, "deformation synthesis");
  const std::size_t bytes = deformation.size_bytes();
  gpu::Buffer deformation_buffer(context, bytes), out_buffer(context, bytes);
  deformation_buffer.upload(deformation);
  out_buffer.upload(std::span<const float>(out));  // keeps lanes the layout does not address
  const GpuSynthesizer synthesizer(context, plan);
  gpu::CommandRecorder recorder(context, 0);
  synthesizer.record_deformation(recorder, out_buffer, deformation_buffer);
  recorder.submit();
  out_buffer.download(out);
}

void blend_signals_gpu(gpu::Context& context, std::span<float> out, std::span<const float> base,
                       std::span<const float> region, std::span<const float> mask,
                       const SpectrumLayout& layout) {
  layout.validate();
  check_sizes(layout, {out.size(), base.size(), region.size()}, "blend");
  check_mask(layout, mask.size());
  const std::size_t bytes = base.size_bytes();
  gpu::Buffer base_buffer(context, bytes), region_buffer(context, bytes), out_buffer(context, bytes),
      mask_buffer(context, mask.size_bytes());
  base_buffer.upload(base);
  region_buffer.upload(region);
  mask_buffer.upload(mask);
  out_buffer.upload(std::span<const float>(out));
  const GpuSynthesizer synthesizer(context,
                                   uniform_plan(BandGains::ones(layout.levels), layout, kDefaultWavelet));
  gpu::CommandRecorder recorder(context, 0);
  synthesizer.record_blend(recorder, out_buffer, base_buffer, region_buffer, mask_buffer);
  recorder.submit();
  out_buffer.download(out);
}

}  // namespace meshwave::synth
