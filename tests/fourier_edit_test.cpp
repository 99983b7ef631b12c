// The Fourier synthesizer (host/fourier/fourier_edit.h): the dyadic band of
// DFT bins, the identity filter giving the raw deformation, a translation
// passing through any filter exactly, and the GPU and CPU backends agreeing.
#include "host/fourier/fourier_edit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <vector>

#include "host/common/errors.h"
#include "host/synth/filter.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using fourier::fourier_band;
using synth::Subband;

TEST(FourierBand, DyadicBandsAsTheWaveletLevels) {
  // N = 64, 3 levels: level 1 holds max frequency 17..32, level 2 9..16,
  // level 3 5..8, LL 0..4; frequency of index k is min(k, 64 - k).
  const struct {
    int kx, ky;
    uint32_t level;
    Subband band;
  } cases[] = {{0, 0, 3, Subband::LL},  {4, 4, 3, Subband::LL},  {60, 4, 3, Subband::LL},
               {5, 0, 3, Subband::HL},  {0, 8, 3, Subband::LH},  {6, 7, 3, Subband::HH},
               {9, 16, 2, Subband::HH}, {3, 16, 2, Subband::LH}, {10, 10, 2, Subband::HH},
               {32, 0, 1, Subband::HL}, {47, 3, 1, Subband::HL}, {17, 17, 1, Subband::HH},
               {3, 63, 3, Subband::LL}};
  for (const auto& c : cases) {
    const fourier::FourierBand b = fourier_band(64, 3, c.kx, c.ky);
    EXPECT_EQ(b.level, c.level) << "bin (" << c.kx << ", " << c.ky << ")";
    EXPECT_EQ(b.band, c.band) << "bin (" << c.kx << ", " << c.ky << ")";
  }
}

struct Signals {
  std::vector<glm::dvec3> original, proxy, edited;
};

// A wavy surface over the grid, a smoothed copy as the proxy, and the proxy
// with a local bump lifted.
Signals signals(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 0.05 * u(rng), b = 0.05 * u(rng);
  Signals s;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = double(x) / (n - 1), py = double(y) / (n - 1);
      const double smooth = a * std::sin(3 * px) + b * std::cos(2 * py);
      s.proxy.push_back({px, py, smooth});
      s.original.push_back({px, py, smooth + 0.01 * std::sin(40 * px) * std::sin(37 * py)});
      const double r2 = (px - 0.5) * (px - 0.5) + (py - 0.4) * (py - 0.4);
      s.edited.push_back({px, py, smooth + 0.2 * std::max(0.0, 1 - r2 / 0.02)});
    }
  return s;
}

synth::BandGains preset_gains(const char* preset, uint32_t levels) {
  return synth::resolve_global_gains(synth::preset_filter(preset), levels);
}

TEST(FourierEdit, IdentityFilterGivesTheRawDeformation) {
  const int n = 64;
  const Signals s = signals(n, test::seed(1));
  fourier::FourierEditOptions options;
  options.backend = Backend::cpu;
  const auto d =
      fourier::fourier_displacement(s.original, s.proxy, s.edited, n, preset_gains("identity", 3), options);
  for (std::size_t i = 0; i < d.size(); ++i)
    ASSERT_LT(glm::length(d[i] - (s.edited[i] - s.proxy[i])), 1e-6) << "first failing sample " << i;
}

TEST(FourierEdit, TranslationPassesThroughAnyFilterExactly) {
  const int n = 64;
  Signals s = signals(n, test::seed(2));
  const glm::dvec3 t(0.1, -0.2, 0.3);
  for (std::size_t i = 0; i < s.edited.size(); ++i) s.edited[i] = s.proxy[i] + t;
  fourier::FourierEditOptions options;
  options.backend = Backend::cpu;
  const auto d = fourier::fourier_displacement(s.original, s.proxy, s.edited, n,
                                               preset_gains("smooth-deformation", 3), options);
  for (std::size_t i = 0; i < d.size(); ++i)
    ASSERT_LT(glm::length(d[i] - t), 1e-6) << "first failing sample " << i;
}

class FourierEditGpu : public test::GpuTest {};

TEST_F(FourierEditGpu, BackendsAgree) {
  const int n = 128;
  const Signals s = signals(n, test::seed(3));
  for (const char* preset : {"smooth-deformation", "enhance-details=2", "smooth-details=2"}) {
    fourier::FourierEditOptions cpu, gpu;
    cpu.backend = Backend::cpu;
    gpu.backend = Backend::gpu;
    const auto gains = preset_gains(preset, 4);
    const auto a = fourier::fourier_displacement(s.original, s.proxy, s.edited, n, gains, cpu);
    const auto b = fourier::fourier_displacement(s.original, s.proxy, s.edited, n, gains, gpu);
    const test::Comparison d = test::compare(a, b, 1e-5, test::EuclideanDistance{});
    EXPECT_TRUE(d.ok()) << preset << ": " << d.describe();
    EXPECT_LT(d.mean_error, 2e-6) << preset << ": " << d.describe();
  }
}

TEST(FourierEdit, RefusesBadInput) {
  const Signals s = signals(64, test::seed(4));
  EXPECT_THROW(fourier::fourier_displacement(s.original, s.proxy, s.edited, 32, preset_gains("identity", 3)),
               InputError);
  EXPECT_THROW(fourier::fourier_displacement(s.original, s.proxy, s.edited, 64, preset_gains("identity", 9)),
               InputError);
}

}  // namespace
}  // namespace meshwave
