// The boundary-safe signal transform the edit pipeline uses: zeroing the
// finest level on a flat square moves no sample more than 1 % of its width,
// for every family (regular and warped grids, CPU and GPU), while the raw
// periodic transform does move the border (so the check can fail); identity
// round trips; the Coons patch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/wavelet/signal.h"
#include "tests/support/test_support.h"
#include "tests/wavelet_test_util.h"

namespace meshwave {
namespace {

using wavelet::Band;
using wavelet::BoundaryHandling;
using wavelet::Family;
using wavelet::Mode;

class WaveletSignalTest : public test::GpuTest {};

// A flat square of side `width` in the z = 0 plane sampled on an N x N grid,
// either regularly or through a smooth fold-free warp that keeps every border
// sample on its side (as relaxed adaptive sampling does).
std::vector<glm::dvec3> flat_square(int n, double width, bool warped) {
  std::vector<glm::dvec3> samples(std::size_t(n) * n);
  const double pi = std::numbers::pi;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double s = x / double(n - 1), t = y / double(n - 1);
      double u = s, v = t;
      if (warped) {
        u = s + 0.1 * std::sin(pi * s) * std::cos(pi * t);
        v = t + 0.1 * std::sin(pi * t) * std::cos(2 * pi * s);
      }
      samples[std::size_t(y) * n + x] = glm::dvec3(width * u, width * v, 0.0);
    }
  return samples;
}

void zero_finest_level(wavelet::WaveletSignal& signal) {
  const int n = signal.side;
  for (int c = 0; c < 3; ++c)
    for (Band b : {Band::HL, Band::LH, Band::HH}) {
      const auto r = wavelet::band_rect(n, 1, b);
      for (int y = r.y0; y < r.y0 + r.size; ++y)
        for (int x = r.x0; x < r.x0 + r.size; ++x)
          signal.coefficients[std::size_t(c) * n * n + y * n + x] = 0.0;
    }
}

// Largest displacement of a sample after zeroing the finest level, / width.
double finest_level_removal_move(const std::vector<glm::dvec3>& samples, int n, double width,
                                 const wavelet::SignalTransformOptions& options) {
  wavelet::WaveletSignal signal = wavelet::analyse(samples, n, options);
  zero_finest_level(signal);
  std::vector<glm::dvec3> out(samples.size());
  wavelet::synthesise(out, signal, options.backend);
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) worst = std::max(worst, glm::length(out[i] - samples[i]));
  return worst / width;
}

std::vector<wavelet::DwtOptions> every_family_and_mode() {
  std::vector<wavelet::DwtOptions> out;
  for (Family f : {Family::haar, Family::db2, Family::db3, Family::db4, Family::cdf97})
    for (Mode m : {Mode::periodization, Mode::symmetric})
      if (wavelet::supports(f, m)) out.push_back({f, m});
  return out;
}

TEST_F(WaveletSignalTest, ZeroingTheFinestLevelOnAFlatSquareMovesNoSampleMoreThanOnePercent) {
  const int n = 64;
  const double width = 2.0;
  for (Backend backend : {Backend::cpu, Backend::gpu})
    for (bool warped : {false, true}) {
      const auto square = flat_square(n, width, warped);
      for (const auto& dwt : every_family_and_mode()) {
        wavelet::SignalTransformOptions options;  // default boundary handling
        options.dwt = dwt;
        options.backend = backend;
        const double move = finest_level_removal_move(square, n, width, options);
        options.boundary = BoundaryHandling::coons_residual;
        const double coons = finest_level_removal_move(square, n, width, options);
        std::printf("%s/%s %s on %s: odd extension %.3g, Coons residual %.3g\n",
                    wavelet::to_string(dwt.family), wavelet::to_string(dwt.mode),
                    warped ? "warped" : "regular", to_string(backend), move, coons);
        EXPECT_LE(move, 0.01) << wavelet::to_string(dwt.family) << "/" << wavelet::to_string(dwt.mode)
                              << (warped ? " warped" : " regular") << " on " << to_string(backend);
        if (warped) {
          EXPECT_GT(move, 0.0) << "the warped square must have details to remove";
        }
      }
    }
}

TEST(WaveletSignalCpu, RawPeriodizationMovesTheBorderSoTheCheckCanFail) {
  const int n = 64;
  const auto square = flat_square(n, 1.0, false);
  wavelet::SignalTransformOptions options;
  options.boundary = BoundaryHandling::none;
  options.backend = Backend::cpu;
  for (Family f : {Family::db2, Family::db3, Family::db4, Family::cdf97}) {
    options.dwt = {f, Mode::periodization};
    EXPECT_GT(finest_level_removal_move(square, n, 1.0, options), 0.1) << wavelet::to_string(f);
  }
}

TEST_F(WaveletSignalTest, IdentityRoundTripCpuAndGpu) {
  const int n = 128;
  const auto planar = test::ramp_bumps_signal(n, test::seed(8));
  std::vector<glm::dvec3> samples(std::size_t(n) * n);
  wavelet::from_planar(samples, planar);
  for (Backend backend : {Backend::cpu, Backend::gpu})
    for (const auto& dwt : every_family_and_mode()) {
      wavelet::SignalTransformOptions options;
      options.dwt = dwt;
      options.backend = backend;
      const auto signal = wavelet::analyse(samples, n, options);
      std::vector<glm::dvec3> out(samples.size());
      wavelet::synthesise(out, signal, backend);
      double worst = 0.0;
      for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, glm::length(out[i] - samples[i]));
      EXPECT_LT(worst, backend == Backend::cpu ? 1e-12 : 1e-5)
          << wavelet::to_string(dwt.family) << "/" << wavelet::to_string(dwt.mode) << " "
          << to_string(backend);
    }
}

TEST(WaveletSignalCpu, CoonsPatchMatchesTheBorderAndReproducesBilinearSignals) {
  const int n = 16;
  const auto x = test::random_signal(2ull * n * n, test::seed(4));
  std::vector<double> patch(x.size());
  wavelet::coons_patch(patch, x, n);
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < n; ++i)
      for (std::size_t k :
           {std::size_t(i), std::size_t(n - 1) * n + i, std::size_t(i) * n, std::size_t(i) * n + n - 1}) {
        const std::size_t j = std::size_t(c) * n * n + k;
        EXPECT_NEAR(patch[j], x[j], 1e-14) << "channel " << c << " border index " << k;
      }
  // A bilinear signal is its own Coons patch, so its residual (what gets transformed) is zero.
  std::vector<double> bilinear(std::size_t(n) * n), p2(bilinear.size());
  for (int y = 0; y < n; ++y)
    for (int xx = 0; xx < n; ++xx) bilinear[y * n + xx] = 1 + 2.0 * xx - 3.0 * y + 0.5 * xx * y;
  wavelet::coons_patch(p2, bilinear, n);
  const auto st = test::compare<double, double>(bilinear, p2, 1e-11);
  EXPECT_LT(st.first_failure, 0) << st.describe();
}

// Three planar N x N channels: a smooth ramp-and-bump field plus seeded noise.
std::vector<float> random_planar_samples(int n, uint32_t seed) {
  const std::size_t plane = std::size_t(n) * n;
  const auto noise = test::random_signal(3 * plane, seed, 0.05);
  std::vector<float> samples(3 * plane);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = std::size_t(y) * n + x;
      const double s = x / double(n - 1), t = y / double(n - 1);
      samples[i] = float(0.3 * s + noise[i]);
      samples[plane + i] = float(-0.2 * t + noise[plane + i]);
      samples[2 * plane + i] = float(0.1 * std::sin(6 * s) * t + noise[2 * plane + i]);
    }
  return samples;
}

TEST_F(WaveletSignalTest, CoonsResidualKernelMatchesCpuReference) {
  uint32_t seed = test::seed(300);
  for (int n : {4, 8, 64, 100, 512}) {  // 100: a row that does not fill the last workgroup
    const auto samples = random_planar_samples(n, seed++);
    const std::size_t count = 3ull * n * n;
    std::vector<float> residual_cpu(count), patch_cpu(count), residual_gpu(count, 7.0f),
        patch_gpu(count, 7.0f);
    wavelet::coons_residual_cpu(residual_cpu, patch_cpu, samples, n);
    wavelet::coons_residual_gpu(test::gpu(), residual_gpu, patch_gpu, samples, n);
    // |values| < 0.5: a few float roundings (and fused multiply-adds on the GPU).
    const double tolerance = 2e-6;
    const auto r = test::compare<float, float>(residual_cpu, residual_gpu, tolerance);
    const auto p = test::compare<float, float>(patch_cpu, patch_gpu, tolerance);
    const std::vector<double> rc(residual_cpu.begin(), residual_cpu.end()),
        rg(residual_gpu.begin(), residual_gpu.end());
    const std::vector<double> pc(patch_cpu.begin(), patch_cpu.end()), pg(patch_gpu.begin(), patch_gpu.end());
    EXPECT_LT(r.first_failure, 0) << "N " << n << " residual: " << r.describe();
    EXPECT_LT(p.first_failure, 0) << "N " << n << " patch: " << p.describe();
    EXPECT_LT(r.mean_error, 3e-7) << "N " << n;
    EXPECT_LT(p.mean_error, 3e-7) << "N " << n;
    // The residual is exactly zero on the border on both.
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < n; ++i)
        for (std::size_t k :
             {std::size_t(i), std::size_t(n - 1) * n + i, std::size_t(i) * n, std::size_t(i) * n + n - 1}) {
          const std::size_t j = std::size_t(c) * n * n + k;
          ASSERT_EQ(residual_gpu[j], 0.0f) << "N " << n << " channel " << c << " border index " << k;
          ASSERT_EQ(residual_cpu[j], 0.0f) << "N " << n << " channel " << c << " border index " << k;
        }
  }
}

TEST(WaveletSignalCpu, CoonsResidualIsSignalMinusCoonsPatch) {
  // The double overload against coons_patch() on planar data.
  const int n = 32;
  const auto planar = test::random_signal(3ull * n * n, test::seed(12));
  std::vector<glm::dvec3> samples(std::size_t(n) * n);
  wavelet::from_planar(samples, planar);
  std::vector<double> residual(planar.size()), patch(planar.size()), expected_patch(planar.size());
  wavelet::coons_residual_cpu(residual, patch, samples, n);
  wavelet::coons_patch(expected_patch, planar, n);
  const auto p = test::compare<double, double>(expected_patch, patch, 1e-14);
  EXPECT_LT(p.first_failure, 0) << p.describe();
  std::vector<double> sum(planar.size());
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = residual[i] + patch[i];
  const auto r = test::compare<double, double>(planar, sum, 1e-15);
  EXPECT_LT(r.first_failure, 0) << r.describe();
  // Bad sizes name the grid.
  std::vector<double> short_residual(residual.size() - 1);
  EXPECT_THROW(wavelet::coons_residual_cpu(short_residual, patch, samples, n), InputError);
  EXPECT_THROW(wavelet::coons_residual_cpu(residual, patch, samples, 1), InputError);
  std::vector<float> rf(12), pf(12), few(12);
  EXPECT_THROW(wavelet::coons_residual_cpu(rf, pf, few, 2), InputError);  // N below 4
  std::vector<float> r6(3 * 36), p6(3 * 36), s6(3 * 36);
  EXPECT_THROW(wavelet::coons_residual_cpu(r6, p6, s6, 6), InputError);  // N not a multiple of 4
}

TEST(WaveletSignalCpu, BadInput) {
  std::vector<glm::dvec3> samples(100);
  wavelet::SignalTransformOptions options;
  options.backend = Backend::cpu;
  try {
    wavelet::analyse(samples, 16, options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("256"), std::string::npos) << e.what();
  }
  EXPECT_THROW(wavelet::analyse(samples, 10, options), InputError);
  EXPECT_THROW(wavelet::parse_boundary_handling("mirror"), UsageError);
  wavelet::WaveletSignal empty;
  EXPECT_THROW(wavelet::synthesise(samples, empty, Backend::cpu), InputError);
}

}  // namespace
}  // namespace meshwave

namespace meshwave {
namespace {

TEST_F(WaveletSignalTest, OddExtensionKernelMatchesCpuReference) {
  uint32_t seed = test::seed(700);
  for (int n : {8, 16, 64, 104, 256}) {  // 8, 16, 104: rows that do not fill the last workgroup
    const auto samples = random_planar_samples(n, seed++);
    const std::size_t side = 2ull * n, count = 3 * side * side, plane = 3ull * n * n;
    std::vector<float> extended_cpu(count), patch_cpu(plane), extended_gpu(count, 7.0f),
        patch_gpu(plane, 7.0f);
    wavelet::odd_extension_cpu(extended_cpu, patch_cpu, samples, n);
    wavelet::odd_extension_gpu(test::gpu(), extended_gpu, patch_gpu, samples, n);
    // |values| < 1, up to 16 terms of weight <= 2 per output: a few float roundings.
    const double tolerance = 1e-5;
    const auto e = test::compare<float, float>(extended_cpu, extended_gpu, tolerance);
    const auto p = test::compare<float, float>(patch_cpu, patch_gpu, tolerance);
    const std::vector<double> ec(extended_cpu.begin(), extended_cpu.end()),
        eg(extended_gpu.begin(), extended_gpu.end());
    const std::vector<double> pc(patch_cpu.begin(), patch_cpu.end()), pg(patch_gpu.begin(), patch_gpu.end());
    EXPECT_LT(e.first_failure, 0) << "N " << n << " extension: " << e.describe();
    EXPECT_LT(p.first_failure, 0) << "N " << n << " patch: " << p.describe();
    EXPECT_LT(e.mean_error, 1e-6) << "N " << n;
  }
}

// Known answers: inside, the extension is the signal minus the corners'
// bilinear; across each border it is the point reflection 2 x(0) - x(k);
// a plane extends to zero (it is its own bilinear).
TEST(WaveletSignalCpu, OddExtensionReflectsThroughEachBorderSampleAndKeepsPlanes) {
  const int n = 32, side = 2 * n, origin = n / 2;
  std::vector<double> samples(3ull * n * n), patch(samples.size()), extended(3ull * side * side);
  const auto noise = test::random_signal(samples.size(), test::seed(9));
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = noise[i];
  wavelet::odd_extension_cpu(extended, patch, samples, n);
  auto residual = [&](int c, int y, int x) {
    const std::size_t i = std::size_t(c) * n * n + std::size_t(y) * n + x;
    return samples[i] - patch[i];
  };
  auto at = [&](int c, int y, int x) {
    return extended[std::size_t(c) * side * side + std::size_t(y) * side + x];
  };
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) ASSERT_NEAR(at(c, y + origin, x + origin), residual(c, y, x), 1e-15);
      for (int k = 1; k <= n / 4; ++k) {  // the pure reflections, before the blend
        ASSERT_NEAR(at(c, y + origin, origin - k), 2 * residual(c, y, 0) - residual(c, y, k), 1e-14)
            << "left of row " << y << " by " << k;
        ASSERT_NEAR(at(c, y + origin, origin + n - 1 + k),
                    2 * residual(c, y, n - 1) - residual(c, y, n - 1 - k), 1e-14)
            << "right of row " << y << " by " << k;
      }
    }
  // A plane: zero everywhere after its bilinear is taken out.
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int c = 0; c < 3; ++c)
        samples[std::size_t(c) * n * n + std::size_t(y) * n + x] = 0.3 * x - 0.7 * y + c;
  wavelet::odd_extension_cpu(extended, patch, samples, n);
  for (double v : extended) ASSERT_NEAR(v, 0.0, 1e-12);
  std::vector<double> short_extended(10);
  EXPECT_THROW(wavelet::odd_extension_cpu(short_extended, patch, samples, n), InputError);
}

}  // namespace
}  // namespace meshwave
