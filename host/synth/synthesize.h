// The frequency synthesizer, paper §2 Eq. 1 and the rule after it
// (DESIGN.md step 6):
//
//   f_M' = g_M (.) f_M  +  g_D (.) (f_M'i - f_Mi)
//
// on the wavelet coefficients of N x N x 3 geometry signals in the layout of
// host/wavelet/dwt.h (SpectrumLayout). A Filter (host/synth/filter.h) is
// first resolved for one grid into a SynthesisPlan: the gain tables of the
// base synthesis and of each region that shares its wavelet (blended per
// coefficient through the region's mask pyramid, host/synth/region_mask.h),
// and the regions that name another wavelet (paper Fig. 5f-h), each to be
// synthesized separately with its own gains and blended into the result in
// the signal domain by blend_signals (the caller runs the transforms).
//
// Every kernel has a CPU reference (double arithmetic, float or double
// spans) and a GPU version with the same arguments; tests hold them together.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/synth/filter.h"
#include "host/synth/region_mask.h"
#include "host/synth/spectrum_layout.h"

namespace meshwave::synth {

// The family edits and filters use unless told otherwise: cdf97 with
// symmetric extension is boundary-safe on raw positions (DESIGN.md §5-7).
inline constexpr const char* kDefaultWavelet = "cdf97";

struct SynthesisOptions {
  // Wavelet family of the base synthesis (the caller's --wavelet); empty:
  // the filter's "wavelet", else kDefaultWavelet. A region naming this
  // family, or none, is blended per coefficient; a region naming another
  // family becomes a SeparateSynthesis.
  std::string wavelet;
  // Mask weights below this are set to 0 (keeps far-away coefficients
  // bit-identical to the global synthesis).
  float mask_floor = 1e-6f;
};

// A region synthesized in its own wavelet and blended in the signal domain.
struct SeparateSynthesis {
  std::string wavelet;             // the region's family
  BandGains gains;                 // the region's gains, used over the whole grid in that synthesis
  std::vector<float> sample_mask;  // N*N weights of the blend (region_mask)
  std::string label;               // "regions[1]"
};

struct SynthesisPlan {
  SpectrumLayout layout;
  std::string wavelet;                      // family of the base synthesis
  std::vector<BandGains> tables;            // [0] the global gains, [k] coefficient-domain region k
  std::size_t pyramid_size = 0;             // floats of one region's mask pyramid
  std::vector<float> mask_pyramids;         // region k (1-based) at (k - 1) * pyramid_size
  std::vector<SeparateSynthesis> separate;  // in the filter's order, blended after the base

  uint32_t region_count() const { return static_cast<uint32_t>(tables.size()) - 1; }
  // The tables as the shader reads them: [table][level-1][band][channel][g_M, g_D].
  std::vector<float> packed_gains() const;
  // True when every gain of every table is 1 and there is no region: the
  // synthesis is f_M + (f_M'i - f_Mi).
  bool is_identity() const;
};

// Resolves `filter` for `layout` (validated) over the samples and proxy in
// `geometry`. Throws InputError naming the region on bad region data.
SynthesisPlan plan_synthesis(const Filter& filter, const SpectrumLayout& layout,
                             const RegionGeometry& geometry, const SynthesisOptions& options = {});
// A plan with one gain table and no region (for a SeparateSynthesis, or tests).
SynthesisPlan uniform_plan(const BandGains& gains, const SpectrumLayout& layout, const std::string& wavelet);

// CPU reference of the synthesizer: out = g_M original + g_D (edited - proxy)
// per coefficient, gains as the plan says. All spans hold
// layout.element_count values; `out` may alias `original`. Elements the
// layout does not address (padding lanes) are left as they are.
template <class T>
void synthesize_spectrum_cpu(std::span<T> out, std::span<const T> original, std::span<const T> proxy,
                             std::span<const T> edited, const SynthesisPlan& plan);
// GPU version (shaders/synth_spectrum.comp): uploads, runs, downloads.
void synthesize_spectrum_gpu(gpu::Context& context, std::span<float> out, std::span<const float> original,
                             std::span<const float> proxy, std::span<const float> edited,
                             const SynthesisPlan& plan);

// The deformation term alone: out = g_D (.) deformation per coefficient, the
// gains (and per-coefficient regions) as the plan says. The edit pipeline's
// linear form uses it (host/pipeline/session.h): the synthesis is linear, so
// f_M' - f_M = (g_M - 1) f_M + g_D (f_M'i - f_Mi), the first term depends on
// the filter only (precomputed per filter) and the second is this, applied
// to the spectrum of the small difference s_M'i - s_Mi. CPU reference; `out`
// may alias `deformation`; elements the layout does not address are left as
// they are.
template <class T>
void synthesize_deformation_cpu(std::span<T> out, std::span<const T> deformation, const SynthesisPlan& plan);
// GPU version (shaders/synth_deformation.comp): uploads, runs, downloads.
// Needs 4 consecutive columns per texel: column stride 1, row and channel
// strides and N multiples of 4 (planar storage); InputError otherwise.
void synthesize_deformation_gpu(gpu::Context& context, std::span<float> out,
                                std::span<const float> deformation, const SynthesisPlan& plan);

// The plan of the original term's change, (g_M - 1) f_M: every table's g_M
// lowered by 1 and its g_D set to 0 (the region blend is linear in the gains,
// so the blended g_M is lowered by exactly 1 too). With
// synthesize_spectrum_cpu(out, f_M, f_M, f_M, plan) it gives (g_M - 1) f_M.
SynthesisPlan original_change_plan(const SynthesisPlan& plan);
// True when some g_M of some table differs from 1 (the filter changes f_M).
bool changes_original(const SynthesisPlan& plan);

// CPU reference of the signal-domain blend: out = base + mask (region - base)
// per sample and channel, mask N*N row-major. `out` may alias `base`.
template <class T>
void blend_signals_cpu(std::span<T> out, std::span<const T> base, std::span<const T> region,
                       std::span<const float> mask, const SpectrumLayout& layout);
// GPU version (shaders/synth_blend.comp).
void blend_signals_gpu(gpu::Context& context, std::span<float> out, std::span<const float> base,
                       std::span<const float> region, std::span<const float> mask,
                       const SpectrumLayout& layout);

// A plan uploaded once (gain tables, mask pyramids, the pipelines), recorded
// into a caller's command buffer per edit: what the cached session uses.
class GpuSynthesizer {
 public:
  GpuSynthesizer(gpu::Context& context, const SynthesisPlan& plan);
  // Records out = synthesis(original, proxy, edited); each buffer holds
  // layout.element_count floats. No barrier is added after it.
  void record(gpu::CommandRecorder& recorder, const gpu::Buffer& out, const gpu::Buffer& original,
              const gpu::Buffer& proxy, const gpu::Buffer& edited) const;
  // Records out = g_D (.) deformation (synthesize_deformation_cpu); buffers of
  // layout.element_count floats. No barrier is added after it.
  void record_deformation(gpu::CommandRecorder& recorder, const gpu::Buffer& out,
                          const gpu::Buffer& deformation) const;
  // Records out = base + mask (region - base) with a sample mask already in
  // `mask` (N*N floats).
  void record_blend(gpu::CommandRecorder& recorder, const gpu::Buffer& out, const gpu::Buffer& base,
                    const gpu::Buffer& region, const gpu::Buffer& mask) const;
  const SpectrumLayout& layout() const { return layout_; }

 private:
  gpu::Context* context_;
  SpectrumLayout layout_;
  uint32_t region_count_ = 0;
  std::size_t pyramid_size_ = 0;
  gpu::Buffer gains_;              // [table][level-1][band][channel][g_M, g_D] (synth_spectrum.comp)
  gpu::Buffer deformation_gains_;  // [table][level-1][band] = (g_D x, y, z, 0) (synth_deformation.comp)
  gpu::Buffer masks_;
};

}  // namespace meshwave::synth
