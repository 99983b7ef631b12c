// The 2D DWT: perfect reconstruction (CPU and GPU, every family and mode, on
// random data and a smooth geometry-image-like signal), GPU == CPU reference
// on every band with max/mean error and the first failing index, the
// polyphase taps, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/wavelet/dwt.h"
#include "host/wavelet/dwt_gpu.h"
#include "tests/support/test_support.h"
#include "tests/wavelet_test_util.h"

namespace meshwave {
namespace {

using wavelet::Band;
using wavelet::DwtOptions;
using wavelet::Family;
using wavelet::Mode;

class WaveletTransformTest : public test::GpuTest {};

std::vector<DwtOptions> every_family_and_mode(int levels = 0) {
  std::vector<DwtOptions> out;
  for (Family f : {Family::haar, Family::db2, Family::db3, Family::db4, Family::cdf97})
    for (Mode m : {Mode::periodization, Mode::symmetric})
      if (wavelet::supports(f, m)) out.push_back({f, m, levels});
  return out;
}

std::string name(const DwtOptions& o) {
  return std::string(wavelet::to_string(o.family)) + "/" + wavelet::to_string(o.mode) + "/L" +
         std::to_string(o.levels);
}

TEST(WaveletTransformCpu, PerfectReconstructionEveryFamilyAndMode) {
  std::uint32_t seed = test::seed(1);
  for (int n : {8, 64, 256}) {
    for (const DwtOptions& o : every_family_and_mode()) {
      for (int kind = 0; kind < 2; ++kind) {
        SCOPED_TRACE(name(o) + " N=" + std::to_string(n) + (kind ? " ramp+bumps" : " random"));
        const auto x = kind ? test::ramp_bumps_signal(n, seed++) : test::random_signal(3ull * n * n, seed++);
        std::vector<double> c(x.size()), back(x.size());
        wavelet::dwt2_forward_cpu(c, x, n, o);
        wavelet::dwt2_inverse_cpu(back, c, n, o);
        const auto st = test::compare<double, double>(x, back, 1e-12 * test::max_abs(x));
        EXPECT_LT(st.first_failure, 0) << st.describe();
        // Not the identity: the transform did change the array.
        EXPECT_GT((test::compare<double, double>(x, c, 0.0).max_error), 1e-3);
      }
    }
  }
}

TEST(WaveletTransformCpu, OrthogonalFamiliesPreserveEnergy) {
  const int n = 64;
  const auto x = test::random_signal(std::size_t(n) * n, test::seed(5));
  double ex = 0;
  for (double v : x) ex += v * v;
  for (Family f : {Family::haar, Family::db2, Family::db3, Family::db4}) {
    std::vector<double> c(x.size());
    wavelet::dwt2_forward_cpu(c, x, n, {f});
    double ec = 0;
    for (double v : c) ec += v * v;
    EXPECT_NEAR(ec, ex, 1e-9 * ex) << wavelet::to_string(f);
  }
}

TEST(WaveletTransformCpu, ConstantSignalHasNoDetails) {
  // Every family annihilates constants (vanishing moment 0); with symmetric
  // extension cdf97 also annihilates a ramp's interior.
  const int n = 32;
  std::vector<double> x(std::size_t(n) * n, 2.5), c(x.size());
  for (const DwtOptions& o : every_family_and_mode()) {
    wavelet::dwt2_forward_cpu(c, x, n, o);
    const int levels = wavelet::resolve_levels(n, o);
    for (int level = 1; level <= levels; ++level)
      for (Band b : {Band::HL, Band::LH, Band::HH})
        EXPECT_LT(test::max_abs(test::band_values<double>(c, n, 0, level, b)), 1e-12) << name(o);
    // DC gain sqrt(2) per axis and level: LL = 2.5 * 2^levels.
    EXPECT_NEAR(c[0], 2.5 * std::pow(2.0, levels), 1e-9) << name(o);
  }
}

TEST(WaveletTransformCpu, PolyphaseTapsReproduceTheOneDimensionalTransform) {
  for (Family f : {Family::haar, Family::db2, Family::db3, Family::db4, Family::cdf97}) {
    const auto taps = wavelet::polyphase_taps(f);
    EXPECT_EQ(taps.radius, f == Family::haar  ? 1
                           : f == Family::db2 ? 2
                           : f == Family::db3 ? 3
                                              : 4)
        << wavelet::to_string(f);
    const int n = 16;
    const auto x = test::random_signal(n, test::seed(77));
    std::vector<double> lo(n / 2), hi(n / 2), back(n);
    wavelet::dwt1_forward(lo, hi, x, f, Mode::periodization);
    for (int p = 0; p < n; ++p) {
      double y = 0;
      for (int m = -4; m <= 4; ++m) y += taps.forward[p & 1][m + 4] * x[((p + m) % n + n) % n];
      EXPECT_NEAR(y, (p & 1) ? hi[p / 2] : lo[p / 2], 1e-6) << wavelet::to_string(f) << " p=" << p;
    }
    for (int q = 0; q < n; ++q) {
      double v = 0;
      for (int m = -4; m <= 4; ++m) {
        const int i = ((q + m) % n + n) % n;
        v += taps.inverse[q & 1][m + 4] * ((i & 1) ? hi[i / 2] : lo[i / 2]);
      }
      EXPECT_NEAR(v, x[q], 1e-6) << wavelet::to_string(f) << " q=" << q;
    }
  }
}

// GPU forward and inverse against the CPU reference, band by band, for every
// family and mode, several sizes (bands below 16 run the shared-memory tile
// shader, larger ones the fused one-pass levels: one strip of 16 x 64 per
// invocation, so N = 256 has several strips and column blocks, N = 16 .. 64
// one strip per column block), 3 channels and non-default depths.
TEST_F(WaveletTransformTest, GpuMatchesCpuOnEveryBandFamilyAndMode) {
  auto& context = test::gpu();
  std::uint32_t seed = test::seed(100);
  struct Case {
    int n, levels;
  };
  for (Case cs : {Case{8, 2}, Case{64, 5}, Case{128, 1}, Case{256, 0}}) {
    for (DwtOptions o : every_family_and_mode(cs.levels)) {
      const int n = cs.n;
      SCOPED_TRACE(name(o) + " N=" + std::to_string(n));
      const auto x = test::random_signal(3ull * n * n, seed++);
      const std::vector<float> xf(x.begin(), x.end());
      std::vector<double> cpu(x.size());
      std::vector<float> gpu(x.size());
      wavelet::dwt2_forward_cpu(cpu, x, n, o);
      wavelet::dwt2_forward_gpu(context, gpu, xf, n, o);
      const int levels = wavelet::resolve_levels(n, o);
      for (int c = 0; c < 3; ++c)
        for (int level = levels; level >= 1; --level)
          for (Band b : {Band::LL, Band::HL, Band::LH, Band::HH}) {
            if (b == Band::LL && level != levels) continue;
            const auto e = test::band_values<double>(cpu, n, c, level, b);
            const auto g = test::band_values<float>(gpu, n, c, level, b);
            const auto st = test::compare<double, double>(e, g, 2e-6 * std::max(1.0, test::max_abs(e)));
            EXPECT_LT(st.first_failure, 0) << "forward channel " << c << " level " << level << " "
                                           << wavelet::to_string(b) << ": " << st.describe();
          }
      // Inverse of the CPU coefficients on the GPU, and the GPU round trip.
      const std::vector<float> cf(cpu.begin(), cpu.end());
      std::vector<float> back(x.size()), round(x.size());
      wavelet::dwt2_inverse_gpu(context, back, cf, n, o);
      const auto si = test::compare<double, float>(x, back, 2e-6);
      EXPECT_LT(si.first_failure, 0) << "inverse: " << si.describe();
      wavelet::dwt2_inverse_gpu(context, round, gpu, n, o);
      const auto sr = test::compare<double, float>(x, round, 1e-5);
      EXPECT_LT(sr.first_failure, 0) << "round trip: " << sr.describe();
    }
  }
}

TEST_F(WaveletTransformTest, GpuPerfectReconstructionOnGeometryImageLikeSignal) {
  const int n = 256;
  const auto x = test::ramp_bumps_signal(n, test::seed(3));
  const std::vector<float> xf(x.begin(), x.end());
  for (const DwtOptions& o : every_family_and_mode()) {
    std::vector<float> c(x.size()), back(x.size());
    wavelet::dwt2_forward_gpu(test::gpu(), c, xf, n, o);
    wavelet::dwt2_inverse_gpu(test::gpu(), back, c, n, o);
    const auto st = test::compare<float, float>(xf, back, 1e-5 * 1.2);  // |x| <= 1.2: 1e-5 relative
    EXPECT_LT(st.first_failure, 0) << name(o) << ": " << st.describe();
  }
}

TEST_F(WaveletTransformTest, RecordsWholeTransformIntoOneCommandBuffer) {
  auto& context = test::gpu();
  const int n = 128;
  const wavelet::Dwt2Gpu dwt(context, n, 3, {Family::db3});
  const auto x = test::random_signal(3ull * n * n, test::seed(11));
  const std::vector<float> xf(x.begin(), x.end());
  gpu::Buffer signal(context, dwt.buffer_bytes()), coefficients(context, dwt.buffer_bytes()),
      back(context, dwt.buffer_bytes());
  signal.upload(xf);
  gpu::CommandRecorder recorder(context);
  dwt.record_forward(recorder, coefficients, signal);
  dwt.record_inverse(recorder, back, coefficients);
  recorder.submit();
  const auto result = back.download_vector<float>(xf.size());
  const auto st = test::compare<float, float>(xf, result, 1e-5);
  EXPECT_LT(st.first_failure, 0) << st.describe();
  EXPECT_EQ(signal.download_vector<float>(xf.size()), xf) << "the forward pass must not change its input";

  // The inverse leaves its coefficients alone, and one Dwt2Gpu (one scratch
  // buffer) recorded several times into one command buffer gives the same
  // coefficients every time.
  const auto coefficients_before = coefficients.download_vector<float>(xf.size());
  gpu::Buffer again(context, dwt.buffer_bytes());
  recorder.reset();
  dwt.record_inverse(recorder, back, coefficients);
  dwt.record_forward(recorder, again, back);
  dwt.record_forward(recorder, again, signal);
  recorder.submit();
  EXPECT_EQ(coefficients.download_vector<float>(xf.size()), coefficients_before)
      << "the inverse pass must not change its input";
  EXPECT_EQ(again.download_vector<float>(xf.size()), coefficients_before);
}

// The vec4-store variant of the fused passes (devices without shaderInt64)
// against the CPU reference, and bit-identical to the default (64-bit stores
// where the device has them, as lavapipe does).
TEST_F(WaveletTransformTest, Vec4StoresMatchCpuAndTheDefaultStores) {
  auto& context = test::gpu();
  std::uint32_t seed = test::seed(300);
  for (int n : {64, 128}) {
    for (DwtOptions o :
         {DwtOptions{Family::db3, Mode::periodization, 0}, DwtOptions{Family::cdf97, Mode::symmetric, 0}}) {
      SCOPED_TRACE(name(o) + " N=" + std::to_string(n));
      const auto x = test::random_signal(3ull * n * n, seed++);
      const std::vector<float> xf(x.begin(), x.end());
      std::vector<double> cpu(x.size());
      wavelet::dwt2_forward_cpu(cpu, x, n, o);
      std::vector<float> coefficients[2], back[2];
      int variant = 0;
      for (wavelet::GpuStores stores : {wavelet::GpuStores::widest, wavelet::GpuStores::vec4}) {
        const wavelet::Dwt2Gpu dwt(context, n, 3, o, stores);
        gpu::Buffer signal(context, dwt.buffer_bytes()), c(context, dwt.buffer_bytes()),
            b(context, dwt.buffer_bytes());
        signal.upload(xf);
        gpu::CommandRecorder recorder(context);
        dwt.record_forward(recorder, c, signal);
        dwt.record_inverse(recorder, b, c);
        recorder.submit();
        coefficients[variant] = c.download_vector<float>(xf.size());
        back[variant] = b.download_vector<float>(xf.size());
        ++variant;
      }
      const auto sc =
          test::compare<double, float>(cpu, coefficients[1], 2e-6 * std::max(1.0, test::max_abs(cpu)));
      EXPECT_LT(sc.first_failure, 0) << "vec4 forward: " << sc.describe();
      const auto sb = test::compare<double, float>(x, back[1], 1e-5);
      EXPECT_LT(sb.first_failure, 0) << "vec4 round trip: " << sb.describe();
      EXPECT_EQ(coefficients[0], coefficients[1]);
      EXPECT_EQ(back[0], back[1]);
    }
  }
}

void expect_error_mentioning(const std::function<void()>& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no error thrown";
  } catch (const Error& e) {
    for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

TEST(WaveletTransformBadInput, ErrorsNameTheValidChoices) {
  expect_error_mentioning([] { wavelet::resolve_levels(100, {}); }, {"100", "power of two"});
  expect_error_mentioning([] { wavelet::resolve_levels(0, {}); }, {"power of two"});
  expect_error_mentioning(
      [] {
        wavelet::resolve_levels(64, {Family::db3, Mode::periodization, 6});
      },
      {"levels 6", "1..5"});
  expect_error_mentioning(
      [] {
        wavelet::resolve_levels(64, {Family::db3, Mode::periodization, -1});
      },
      {"1..5"});
  expect_error_mentioning(
      [] {
        wavelet::resolve_levels(64, {Family::db3, Mode::symmetric});
      },
      {"db3", "symmetric", "periodization"});
  EXPECT_THROW(wavelet::resolve_levels(100, {}), InputError);
  std::vector<double> a(64 * 64), b(64 * 64 + 1);
  expect_error_mentioning([&] { wavelet::dwt2_forward_cpu(b, a, 64, {}); }, {"64x64"});
  expect_error_mentioning([&] { wavelet::dwt2_inverse_cpu(a, a, 48, {}); }, {"48"});
  EXPECT_EQ(wavelet::resolve_levels(1024, {}), 7);  // default: down to 8x8
  EXPECT_EQ(wavelet::resolve_levels(8, {}), 1);
}

TEST_F(WaveletTransformTest, GpuBadInput) {
  std::vector<float> a(64 * 64), b(64 * 64 * 2 + 3);
  expect_error_mentioning([&] { wavelet::dwt2_forward_gpu(test::gpu(), b, a, 64, {}); }, {"64x64"});
  expect_error_mentioning([&] { wavelet::dwt2_forward_gpu(test::gpu(), a, a, 63, {}); },
                          {"63", "power of two"});
  expect_error_mentioning([&] { wavelet::Dwt2Gpu(test::gpu(), 64, 0, {}); }, {"channel"});
  // 64 channels of 4096^2 floats (4 GiB) exceed every device's buffer range.
  expect_error_mentioning([&] { wavelet::Dwt2Gpu(test::gpu(), 4096, 64, {}); }, {"4096x4096", "limits"});
}

}  // namespace
}  // namespace meshwave
