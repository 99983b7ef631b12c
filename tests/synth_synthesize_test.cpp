// The synthesizer f_M' = g_M f_M + g_D (f_M'i - f_Mi): plans from filters,
// what the gains and region masks do to each coefficient, and the GPU kernels
// (shaders/synth_*.comp) held to their CPU references on fresh seeded data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "host/common/errors.h"
#include "host/synth/synthesize.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using synth::Subband;

std::vector<float> random_values(std::size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

std::vector<glm::dvec2> regular_uv(uint32_t n) {
  std::vector<glm::dvec2> uv(n * n);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j) uv[i * n + j] = {(j + 0.5) / n, (i + 0.5) / n};
  return uv;
}

// A filter exercising every part of a plan: global rules, two per-coefficient
// regions (a disc and a polygon, soft edges) and one in another wavelet.
synth::Filter busy_filter() {
  return synth::parse_filter_json(R"({
      "preset": "smooth-deformation=2",
      "original": [{"gain": 1.5, "levels": [1], "bands": ["hh"], "channels": "z"}],
      "regions": [
        {"disc": {"center": [0.3, 0.3], "radius": 0.15}, "soft_edge": 0.1,
         "original": [{"gain": 0, "levels": [1, 2], "bands": "details"}],
         "deformation": [{"scale": 0.5, "bands": "all"}]},
        {"polygon": [[0.5, 0.5], [0.95, 0.55], [0.7, 0.95]], "soft_edge": 0.05,
         "original": [{"gain": 3, "levels": [-1], "bands": "all", "channels": "xy"}]},
        {"disc": {"center": [0.8, 0.2], "radius": 0.1}, "wavelet": "haar", "deformation": 0}
      ]})",
                                  "busy.json");
}

TEST(SynthPlan, BuildsTablesMasksAndSeparateSyntheses) {
  const uint32_t n = 64;
  const auto layout = synth::SpectrumLayout::planar(n, 3);
  const auto uv = regular_uv(n);
  const auto plan = synth::plan_synthesis(busy_filter(), layout, {n, uv, {}, {}}, {});
  EXPECT_EQ(plan.wavelet, "cdf97");
  EXPECT_EQ(plan.region_count(), 2u);
  EXPECT_EQ(plan.mask_pyramids.size(), 2 * plan.pyramid_size);
  ASSERT_EQ(plan.separate.size(), 1u);
  EXPECT_EQ(plan.separate[0].wavelet, "haar");
  EXPECT_EQ(plan.separate[0].label, "regions[2]");
  EXPECT_EQ(plan.separate[0].sample_mask.size(), n * n);
  for (uint32_t l = 1; l <= 3; ++l)
    for (Subband band : {Subband::HL, Subband::LH, Subband::HH})
      EXPECT_EQ(plan.separate[0].gains.deformation[synth::BandGains::index(l, band, 1)], 0.0f);
  EXPECT_EQ(plan.separate[0].gains.deformation[synth::BandGains::index(3, Subband::LL, 2)], 0.0f);
  EXPECT_EQ(plan.packed_gains().size(), 3 * synth::BandGains::size(3) * 2);
  EXPECT_FALSE(plan.is_identity());
  // A region naming the base wavelet is blended per coefficient.
  synth::SynthesisOptions haar;
  haar.wavelet = "haar";
  const auto haar_plan = synth::plan_synthesis(busy_filter(), layout, {n, uv, {}, {}}, haar);
  EXPECT_EQ(haar_plan.region_count(), 3u);
  EXPECT_TRUE(haar_plan.separate.empty());
  EXPECT_TRUE(synth::plan_synthesis(synth::preset_filter("identity"), layout, {}, {}).is_identity());
}

TEST(SynthPlan, GainsAndMasksActWhereTheySay) {
  const uint32_t n = 64, levels = 3;
  const auto layout = synth::SpectrumLayout::planar(n, levels);
  const auto uv = regular_uv(n);
  // A hard-edged disc over the lower-right quarter of the uv square (u, v > 0.5)
  // zeroing every band of g_M there; g_D = 0 everywhere else.
  const auto filter = synth::parse_filter_json(R"({
      "deformation": 0,
      "regions": [{"polygon": [[0.5, 0.5], [1, 0.5], [1, 1], [0.5, 1]], "soft_edge": 0, "original": 0}]})",
                                               "quarter.json");
  const auto plan = synth::plan_synthesis(filter, layout, {n, uv, {}, {}}, {});
  const auto original = random_values(layout.element_count, test::seed(1));
  const auto proxy = random_values(layout.element_count, test::seed(2));
  const auto edited = random_values(layout.element_count, test::seed(3));
  std::vector<float> out(layout.element_count);
  synth::synthesize_spectrum_cpu<float>(out, original, proxy, edited, plan);
  for (uint32_t row = 0; row < n; ++row)
    for (uint32_t column = 0; column < n; ++column) {
      const auto site = layout.site(row, column);
      const uint32_t side = n >> site.level;
      // The quarter u, v > 0.5 in band coordinates.
      const bool inside = site.band_row >= side / 2 && site.band_column >= side / 2;
      for (uint32_t c = 0; c < 3; ++c) {
        const std::size_t i = layout.index(c, row, column);
        ASSERT_EQ(out[i], inside ? 0.0f : original[i]) << "row " << row << " col " << column << " ch " << c;
      }
    }
}

TEST(SynthPlan, IdentityPlanAddsTheDeformation) {
  const uint32_t n = 32;
  const auto layout = synth::SpectrumLayout::interleaved(n, 4, 4);
  const auto plan = synth::plan_synthesis(synth::preset_filter("identity"), layout, {}, {});
  const auto original = random_values(layout.element_count, test::seed(4));
  const auto proxy = random_values(layout.element_count, test::seed(5));
  const auto edited = random_values(layout.element_count, test::seed(6));
  std::vector<double> out(layout.element_count, 7.0);
  const std::vector<double> o(original.begin(), original.end()), p(proxy.begin(), proxy.end()),
      e(edited.begin(), edited.end());
  synth::synthesize_spectrum_cpu<double>(out, o, p, e, plan);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (i % 4 == 3) {
      ASSERT_EQ(out[i], 7.0) << "padding lane " << i << " was written";
    } else {
      ASSERT_NEAR(out[i], o[i] + e[i] - p[i], 1e-15) << i;
    }
  }
  std::vector<double> wrong(out.size() - 1);
  EXPECT_THROW(synth::synthesize_spectrum_cpu<double>(wrong, o, p, e, plan), InputError);
}

class SynthGpuTest : public test::GpuTest {};

TEST_F(SynthGpuTest, SpectrumKernelMatchesCpuReference) {
  // Planar and vec4-interleaved storage, several sizes and depths, busy filter.
  struct Case {
    uint32_t n, levels, lanes;  // lanes 0 = planar
  };
  uint32_t seed = test::seed(100);
  for (const Case& k : {Case{16, 1, 0}, Case{64, 3, 0}, Case{128, 4, 4}, Case{256, 5, 0}, Case{32, 5, 3}}) {
    const auto layout = k.lanes ? synth::SpectrumLayout::interleaved(k.n, k.levels, k.lanes)
                                : synth::SpectrumLayout::planar(k.n, k.levels);
    std::vector<glm::dvec2> uv = regular_uv(k.n);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.3 / k.n, 0.3 / k.n);
    for (auto& p : uv) p += glm::dvec2(jitter(rng), jitter(rng));
    const auto plan = synth::plan_synthesis(busy_filter(), layout, {k.n, uv, {}, {}}, {});
    const auto original = random_values(layout.element_count, seed + 1);
    const auto proxy = random_values(layout.element_count, seed + 2);
    const auto edited = random_values(layout.element_count, seed + 3);
    std::vector<float> cpu = random_values(layout.element_count, seed + 4), gpu = cpu;
    seed += 10;
    synth::synthesize_spectrum_cpu<float>(cpu, original, proxy, edited, plan);
    synth::synthesize_spectrum_gpu(test::gpu(), gpu, original, proxy, edited, plan);
    // |values| <= 1, gains <= 3: float rounding of a few products, ~1e-6.
    const double tolerance = 4e-6;
    const test::Comparison d = test::compare(cpu, gpu, tolerance);
    EXPECT_TRUE(d.ok()) << "N " << k.n << " L " << k.levels << " lanes " << k.lanes << ": " << d.describe();
    EXPECT_LT(d.mean_error, 5e-7) << "N " << k.n << ": " << d.describe();
  }
}

TEST_F(SynthGpuTest, DeformationKernelMatchesCpuReference) {
  // Depths whose coarse bands are smaller than a 16 x 16 tile (the per-cell
  // path) and larger (a tile-uniform LL band), planar and interleaved.
  struct Case {
    uint32_t n, levels, lanes;  // lanes 0 = planar
  };
  uint32_t seed = test::seed(500);
  for (const Case& k : {Case{4, 2, 0}, Case{16, 1, 0}, Case{64, 3, 0}, Case{64, 1, 0}, Case{128, 4, 0},
                        Case{256, 5, 0}, Case{512, 6, 0}, Case{32, 5, 0}}) {
    const auto layout = k.lanes ? synth::SpectrumLayout::interleaved(k.n, k.levels, k.lanes)
                                : synth::SpectrumLayout::planar(k.n, k.levels);
    std::vector<glm::dvec2> uv = regular_uv(k.n);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.3 / k.n, 0.3 / k.n);
    for (auto& p : uv) p += glm::dvec2(jitter(rng), jitter(rng));
    const auto plan = synth::plan_synthesis(busy_filter(), layout, {k.n, uv, {}, {}}, {});
    const auto deformation = random_values(layout.element_count, seed + 1);
    std::vector<float> cpu = random_values(layout.element_count, seed + 2), gpu = cpu;
    seed += 10;
    synth::synthesize_deformation_cpu<float>(cpu, deformation, plan);
    synth::synthesize_deformation_gpu(test::gpu(), gpu, deformation, plan);
    const double tolerance = 2e-6;
    const test::Comparison d = test::compare(cpu, gpu, tolerance);
    EXPECT_TRUE(d.ok()) << "N " << k.n << " L " << k.levels << " lanes " << k.lanes << ": " << d.describe();
    EXPECT_LT(d.mean_error, 2e-7) << "N " << k.n << ": " << d.describe();
  }
  // Interleaved storage is refused by the GPU kernel, with the reason.
  const auto interleaved = synth::SpectrumLayout::interleaved(32, 3, 3);
  const auto plan = synth::plan_synthesis(synth::preset_filter("identity"), interleaved, {}, {});
  std::vector<float> values(interleaved.element_count), out(interleaved.element_count);
  EXPECT_THROW(synth::synthesize_deformation_gpu(test::gpu(), out, values, plan), InputError);
}

TEST(SynthPlan, LinearFormSplitsTheSynthesisExactly) {
  // f_M' - f_M = (g_M - 1) f_M + g_D (f_M'i - f_Mi): synthesize_spectrum against
  // the original-change plan plus the deformation term, in double.
  const uint32_t n = 64;
  const auto layout = synth::SpectrumLayout::planar(n, 3);
  const auto uv = regular_uv(n);
  const auto plan = synth::plan_synthesis(busy_filter(), layout, {n, uv, {}, {}}, {});
  EXPECT_TRUE(synth::changes_original(plan));
  EXPECT_FALSE(synth::changes_original(
      synth::plan_synthesis(synth::preset_filter("smooth-deformation"), layout, {n, uv, {}, {}}, {})));
  const auto to_double = [](const std::vector<float>& v) { return std::vector<double>(v.begin(), v.end()); };
  const auto original = to_double(random_values(layout.element_count, test::seed(61)));
  const auto proxy = to_double(random_values(layout.element_count, test::seed(62)));
  const auto edited = to_double(random_values(layout.element_count, test::seed(63)));
  std::vector<double> full(layout.element_count), change(layout.element_count),
      deformation(layout.element_count), term(layout.element_count);
  synth::synthesize_spectrum_cpu<double>(full, original, proxy, edited, plan);
  synth::synthesize_spectrum_cpu<double>(change, original, original, original,
                                         synth::original_change_plan(plan));
  for (std::size_t i = 0; i < deformation.size(); ++i) deformation[i] = edited[i] - proxy[i];
  synth::synthesize_deformation_cpu<double>(term, deformation, plan);
  double worst = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    const double e = std::abs(full[i] - original[i] - change[i] - term[i]);
    if (e > worst) worst = e, at = i;
  }
  EXPECT_LT(worst, 1e-6) << "index " << at;  // gains are float, products double
  std::vector<double> wrong(layout.element_count - 1);
  EXPECT_THROW(synth::synthesize_deformation_cpu<double>(wrong, deformation, plan), InputError);
}

TEST_F(SynthGpuTest, BlendKernelMatchesCpuReference) {
  uint32_t seed = test::seed(900);
  for (uint32_t n : {16u, 64u, 512u}) {
    const auto layout = synth::SpectrumLayout::planar(n, 1);
    synth::Region disc;
    disc.center = {0.4, 0.6};
    disc.radius = 0.2;
    disc.soft_edge = 0.2;
    const auto uv = regular_uv(n);
    const auto mask = synth::region_mask(disc, {n, uv, {}, {}});
    const auto base = random_values(layout.element_count, seed++);
    const auto region = random_values(layout.element_count, seed++);
    std::vector<float> cpu(layout.element_count), gpu(layout.element_count);
    synth::blend_signals_cpu<float>(cpu, base, region, mask, layout);
    synth::blend_signals_gpu(test::gpu(), gpu, base, region, mask, layout);
    const double tolerance = 1e-6;
    const test::Comparison d = test::compare(cpu, gpu, tolerance);
    EXPECT_TRUE(d.ok()) << "N " << n << ": " << d.describe();
    EXPECT_LT(d.mean_error, 2e-7) << "N " << n << ": " << d.describe();
    // Where the mask is 1 the region's signal, where 0 the base's, exactly.
    for (std::size_t s = 0; s < mask.size(); ++s) {
      if (mask[s] == 1.0f) {
        ASSERT_EQ(cpu[s], region[s]) << s;
      } else if (mask[s] == 0.0f) {
        ASSERT_EQ(cpu[s], base[s]) << s;
      }
    }
  }
}

TEST_F(SynthGpuTest, RecordedSynthesizerReusesItsUploadsAcrossEdits) {
  const uint32_t n = 64;
  const auto layout = synth::SpectrumLayout::planar(n, 3);
  const auto uv = regular_uv(n);
  const auto plan = synth::plan_synthesis(busy_filter(), layout, {n, uv, {}, {}}, {});
  auto& context = test::gpu();
  const synth::GpuSynthesizer synthesizer(context, plan);
  const std::size_t bytes = layout.element_count * sizeof(float);
  gpu::Buffer original(context, bytes), proxy(context, bytes), edited(context, bytes), out(context, bytes);
  const auto f_original = random_values(layout.element_count, test::seed(41));
  const auto f_proxy = random_values(layout.element_count, test::seed(42));
  original.upload(f_original);
  proxy.upload(f_proxy);
  for (uint32_t edit = 0; edit < 3; ++edit) {
    const auto f_edited = random_values(layout.element_count, test::seed(50 + edit));
    edited.upload(f_edited);
    gpu::CommandRecorder recorder(context, 0);
    synthesizer.record(recorder, out, original, proxy, edited);
    recorder.submit();
    const auto gpu_out = out.download_vector<float>(layout.element_count);
    std::vector<float> cpu_out(layout.element_count);
    synth::synthesize_spectrum_cpu<float>(cpu_out, f_original, f_proxy, f_edited, plan);
    const test::Comparison d = test::compare(cpu_out, gpu_out, 4e-6);
    EXPECT_TRUE(d.ok()) << "edit " << edit << ": " << d.describe();
  }
}

}  // namespace
}  // namespace meshwave
