// The filter's change on the stationary Haar transform (host/synth/stationary.h)
// against two answers known another way:
//  - PyWavelets: pywt.swt2(s, "haar"), each band scaled by its gain, then
//    pywt.iswt2, on fresh random data (a missing python3 or pywt fails);
//  - the decimated Haar DWT of host/wavelet averaged over every circular
//    shift of one 2^L block (cycle spinning carried to the end);
// and the property it exists for: smoothing a crease does not ring (no
// sample of a convex neighbourhood moves down), where the cdf97 projection
// does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/synth/filter.h"
#include "host/synth/region_mask.h"
#include "host/synth/stationary.h"
#include "host/synth/synthesize.h"
#include "host/wavelet/dwt.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using synth::BandGains;
using synth::Subband;

// Gains drawn per level, band and channel from {0, 0.25, 1, 2, 3} (some
// details removed, some kept, some enhanced).
BandGains random_gains(uint32_t levels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const float choices[] = {0.0f, 0.25f, 1.0f, 2.0f, 3.0f};
  std::uniform_int_distribution<int> pick(0, 4);
  BandGains g = BandGains::ones(levels);
  for (float& v : g.original) v = choices[pick(rng)];
  return g;
}

std::vector<double> random_planar(std::size_t side, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<double> v(3 * side * side);
  for (double& x : v) x = value(rng);
  return v;
}

synth::SynthesisPlan plan_for(const BandGains& gains, uint32_t side, const std::string& wavelet = "haar") {
  return synth::uniform_plan(gains, synth::SpectrumLayout::planar(side, gains.levels), wavelet);
}

std::vector<double> read_doubles(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<double> v(std::filesystem::file_size(path) / 8);
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * 8));
  return v;
}

// For each channel: swt2 with Haar, every band times its gain (cV is the
// high-pass along x: HL; cH along y: LH; cD: HH; the coarsest cA: LL), iswt2.
constexpr const char* kScript = R"PY(
import sys
import numpy as np
import pywt
side, levels = int(sys.argv[1]), int(sys.argv[2])
s = np.fromfile(sys.argv[3], dtype=np.float64).reshape(3, side, side)
g = np.fromfile(sys.argv[4], dtype=np.float32).astype(np.float64).reshape(levels, 4, 3)
out = np.zeros_like(s)
for c in range(3):
    bands = pywt.swt2(s[c], "haar", level=levels)  # coarsest level first
    scaled = []
    for i, (cA, (cH, cV, cD)) in enumerate(bands):
        level = levels - i
        gl = g[level - 1]
        a = cA * gl[0][c] if level == levels else cA
        scaled.append((a, (cH * gl[2][c], cV * gl[1][c], cD * gl[3][c])))
    out[c] = pywt.iswt2(scaled, "haar")
out.tofile(sys.argv[5])
)PY";

TEST(StationaryChange, MatchesPyWaveletsSwt2) {
  const auto dir = test::temp_dir("stationary_pywt");
  { std::ofstream(dir / "swt2.py") << kScript; }
  struct Case {
    uint32_t side, levels;
  };
  for (const Case c : {Case{32, 3}, Case{64, 4}, Case{128, 2}}) {
    const std::vector<double> signal = random_planar(c.side, test::seed(11 + c.side));
    const BandGains gains = random_gains(c.levels, test::seed(17 + c.side));
    // The gains table in PyWavelets' order: [level-1][band LL, HL, LH, HH][channel].
    std::vector<float> table(gains.original.begin(), gains.original.end());
    {
      std::ofstream(dir / "signal.bin", std::ios::binary)
          .write(reinterpret_cast<const char*>(signal.data()), std::streamsize(signal.size() * 8));
      std::ofstream(dir / "gains.bin", std::ios::binary)
          .write(reinterpret_cast<const char*>(table.data()), std::streamsize(table.size() * 4));
    }
    const test::ToolResult r =
        test::run_shell(test::python() + " " + (dir / "swt2.py").string() + " " + std::to_string(c.side) +
                        " " + std::to_string(c.levels) + " " + (dir / "signal.bin").string() + " " +
                        (dir / "gains.bin").string() + " " + (dir / "filtered.bin").string());
    ASSERT_EQ(r.exit_code, 0) << "python3 with PyWavelets failed (install python3-pywt): " << r.err;
    const std::vector<double> filtered = read_doubles(dir / "filtered.bin");
    ASSERT_EQ(filtered.size(), signal.size());
    std::vector<double> change(signal.size()), expected(signal.size());
    synth::stationary_change_cpu(change, signal, plan_for(gains, c.side));
    for (std::size_t i = 0; i < signal.size(); ++i) expected[i] = filtered[i] - signal[i];
    const test::Comparison cmp = test::compare(expected, change, 1e-12);
    EXPECT_TRUE(cmp.ok()) << c.side << " x " << c.side << ", " << c.levels << " levels: " << cmp.describe();
    EXPECT_LT(cmp.mean_error, 1e-13) << cmp.describe();
  }
}

// All gains 2: the change is the signal itself (the bands and c_L add up to it).
TEST(StationaryChange, BandsAddUpToTheSignal) {
  const std::vector<double> signal = random_planar(64, test::seed(3));
  BandGains gains = BandGains::ones(5);
  for (float& g : gains.original) g = 2.0f;
  std::vector<double> change(signal.size());
  synth::stationary_change_cpu(change, signal, plan_for(gains, 64));
  const test::Comparison cmp = test::compare(signal, change, 1e-12);
  EXPECT_TRUE(cmp.ok()) << cmp.describe();
}

// Cycle spinning carried to the end: the decimated Haar DWT's change averaged
// over all 2^L x 2^L circular shifts is the stationary change.
TEST(StationaryChange, IsTheHaarDwtAveragedOverEveryShift) {
  const std::size_t side = 32, plane = side * side;
  const uint32_t levels = 3;
  const std::size_t block = std::size_t(1) << levels;
  const std::vector<double> signal = random_planar(side, test::seed(5));
  const BandGains gains = random_gains(levels, test::seed(7));
  const synth::SynthesisPlan plan = plan_for(gains, uint32_t(side));
  const synth::SynthesisPlan change_plan = synth::original_change_plan(plan);
  wavelet::DwtOptions dwt;
  dwt.family = wavelet::Family::haar;
  dwt.mode = wavelet::Mode::periodization;
  dwt.levels = int(levels);
  std::vector<double> average(signal.size(), 0.0), rolled(signal.size()), spectrum(signal.size()),
      change(signal.size()), back(signal.size());
  for (std::size_t dy = 0; dy < block; ++dy)
    for (std::size_t dx = 0; dx < block; ++dx) {
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t y = 0; y < side; ++y)
          for (std::size_t x = 0; x < side; ++x)
            rolled[c * plane + ((y + dy) % side) * side + (x + dx) % side] = signal[c * plane + y * side + x];
      wavelet::dwt2_forward_cpu(spectrum, rolled, int(side), dwt);
      synth::synthesize_spectrum_cpu<double>(change, spectrum, spectrum, spectrum, change_plan);
      wavelet::dwt2_inverse_cpu(back, change, int(side), dwt);
      for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t y = 0; y < side; ++y)
          for (std::size_t x = 0; x < side; ++x)
            average[c * plane + y * side + x] +=
                back[c * plane + ((y + dy) % side) * side + (x + dx) % side] / double(block * block);
    }
  std::vector<double> stationary(signal.size());
  synth::stationary_change_cpu(stationary, signal, plan);
  const test::Comparison cmp = test::compare(average, stationary, 1e-12);
  EXPECT_TRUE(cmp.ok()) << cmp.describe();
}

// A valley crease (z = |x - valley| near it, a triangle wave along x, every
// row the same) smoothed by smooth-details=3: every sample within the
// filter's reach of the valley but not of the peak moves up or stays (a
// positive kernel on a convex stretch), the straight flanks beyond it stay.
// The decimated cdf97 projection of the same signal moves flank samples
// down (it rings), and the test checks that too, so that it can tell them apart.
TEST(StationaryChange, SmoothingAValleyDoesNotRing) {
  const std::size_t side = 64, plane = side * side, valley = 20, peak = valley + side / 2;
  std::vector<double> signal(3 * plane, 0.0);
  for (std::size_t y = 0; y < side; ++y)
    for (std::size_t x = 0; x < side; ++x) {
      const double from_valley = std::abs(double(x) - double(valley));
      signal[2 * plane + y * side + x] = std::min(from_valley, double(side) - from_valley);
    }
  const synth::Filter filter = synth::preset_filter("smooth-details=3");
  const uint32_t levels = 4;
  const BandGains gains = synth::resolve_global_gains(filter, levels);
  std::vector<double> change(signal.size());
  synth::stationary_change_cpu(change, signal, plan_for(gains, uint32_t(side)));
  const std::size_t reach = (std::size_t(1) << 3) - 1;  // taps 1 + 2 + 4 samples away
  auto distance = [&](std::size_t x, std::size_t to) {
    const std::size_t d = x > to ? x - to : to - x;
    return std::min(d, side - d);
  };
  double lowest_near = 0, largest_beyond = 0;
  for (std::size_t y = 0; y < side; ++y)
    for (std::size_t x = 0; x < side; ++x) {
      const double dz = change[2 * plane + y * side + x];
      if (distance(x, valley) <= reach && distance(x, peak) > reach) lowest_near = std::min(lowest_near, dz);
      if (distance(x, valley) > reach && distance(x, peak) > reach)
        largest_beyond = std::max(largest_beyond, std::abs(dz));
      EXPECT_EQ(change[y * side + x], 0.0);  // the x and y channels are zero: nothing moves there
      EXPECT_EQ(change[plane + y * side + x], 0.0);
    }
  std::printf("stationary: lowest change near the valley %.3g, largest beyond the reach %.3g\n", lowest_near,
              largest_beyond);
  EXPECT_GE(lowest_near, -1e-12);
  EXPECT_LE(largest_beyond, 1e-12);
  EXPECT_GT(change[2 * plane + valley], 0.5);  // the valley rises (measured 0.97 samples)

  // The decimated cdf97 projection, one shift: the flanks beside the valley dip.
  wavelet::DwtOptions dwt;
  dwt.family = wavelet::Family::cdf97;
  dwt.mode = wavelet::Mode::periodization;
  dwt.levels = int(levels);
  std::vector<double> spectrum(signal.size()), decimated_change(signal.size()), back(signal.size());
  wavelet::dwt2_forward_cpu(spectrum, signal, int(side), dwt);
  const synth::SynthesisPlan cdf = synth::original_change_plan(plan_for(gains, uint32_t(side), "cdf97"));
  synth::synthesize_spectrum_cpu<double>(decimated_change, spectrum, spectrum, spectrum, cdf);
  wavelet::dwt2_inverse_cpu(back, decimated_change, int(side), dwt);
  double lowest_cdf = 0;
  for (std::size_t x = 0; x < side; ++x)
    if (distance(x, valley) <= reach && distance(x, peak) > reach)
      lowest_cdf = std::min(lowest_cdf, back[2 * plane + x]);
  std::printf("decimated cdf97: lowest change near the valley %.3g\n", lowest_cdf);
  EXPECT_LT(lowest_cdf, -1e-3);
}

// A coefficient-domain region: each sample takes its level's mask pyramid
// block's weight. With the left half of the square masked (blocks aligned, so
// every level's weights are exactly 1 or 0), the left half is the region's
// gains' change and the right half the base gains', sample for sample.
TEST(StationaryChange, ARegionTakesItsGainsWhereItsMaskIs) {
  const uint32_t side = 64, levels = 4;
  const std::vector<double> signal = random_planar(side, test::seed(19));
  const BandGains base = random_gains(levels, test::seed(23)), region = random_gains(levels, test::seed(29));
  synth::SynthesisPlan plan = plan_for(base, side);
  std::vector<float> mask(std::size_t(side) * side, 0.0f);
  for (uint32_t r = 0; r < side; ++r)
    for (uint32_t c = 0; c < side / 2; ++c) mask[std::size_t(r) * side + c] = 1.0f;
  plan.tables.push_back(region);
  plan.pyramid_size = synth::mask_pyramid_size(side, levels);
  plan.mask_pyramids = synth::mask_pyramid(mask, side, levels);
  ASSERT_EQ(plan.region_count(), 1u);
  std::vector<double> blended(signal.size()), with_base(signal.size()), with_region(signal.size());
  synth::stationary_change_cpu(blended, signal, plan);
  synth::stationary_change_cpu(with_base, signal, plan_for(base, side));
  synth::stationary_change_cpu(with_region, signal, plan_for(region, side));
  std::vector<double> expected(signal.size());
  for (std::size_t i = 0; i < signal.size(); ++i)
    expected[i] = (i % side) < side / 2 ? with_region[i] : with_base[i];
  const test::Comparison cmp = test::compare(expected, blended, 1e-15);
  EXPECT_TRUE(cmp.ok()) << cmp.describe();
  EXPECT_FALSE(with_base == with_region);  // the two gain tables do differ
}

TEST(StationaryChange, DoesNotDependOnTheThreadCount) {
  const std::vector<double> signal = random_planar(128, test::seed(9));
  const BandGains gains = random_gains(4, test::seed(13));
  std::vector<double> one(signal.size()), three(signal.size());
  set_host_threads(1);
  synth::stationary_change_cpu(one, signal, plan_for(gains, 128));
  set_host_threads(3);
  synth::stationary_change_cpu(three, signal, plan_for(gains, 128));
  set_host_threads(0);
  EXPECT_EQ(one, three);
}

TEST(StationaryChange, RefusesALayoutItCannotRead) {
  const BandGains gains = BandGains::ones(3);
  std::vector<double> signal(3 * 32 * 32), change(signal.size());
  const synth::SynthesisPlan interleaved =
      synth::uniform_plan(gains, synth::SpectrumLayout::interleaved(32, 3, 3), "haar");
  EXPECT_THROW(synth::stationary_change_cpu(change, signal, interleaved), InputError);
  std::vector<double> short_change(10);
  EXPECT_THROW(synth::stationary_change_cpu(short_change, signal, plan_for(gains, 32)), InputError);
}

}  // namespace
}  // namespace meshwave
