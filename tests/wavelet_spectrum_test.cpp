// Energy per level and subband, and the coefficient picture.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "host/common/errors.h"
#include "host/wavelet/spectrum.h"
#include "tests/support/test_support.h"
#include "tests/wavelet_test_util.h"

namespace meshwave {
namespace {

using wavelet::Band;

TEST(WaveletSpectrum, EnergiesCoverEveryBandAndSumToTheSignalEnergy) {
  const int n = 64;
  const auto x = test::random_signal(3ull * n * n, test::seed(21));
  std::vector<double> c(x.size());
  const wavelet::DwtOptions options{wavelet::Family::db3};
  wavelet::dwt2_forward_cpu(c, x, n, options);
  const int levels = wavelet::resolve_levels(n, options);
  const auto energies = wavelet::band_energies(c, n, levels);
  ASSERT_EQ(energies.size(), 3u * (1 + 3 * levels));
  for (int ch = 0; ch < 3; ++ch) {
    double total = 0, fractions = 0, signal = 0;
    for (const auto& e : energies)
      if (e.channel == ch) {
        total += e.energy;
        fractions += e.fraction;
      }
    for (int i = 0; i < n * n; ++i) signal += x[ch * n * n + i] * x[ch * n * n + i];
    EXPECT_NEAR(total, signal, 1e-9 * signal) << "Parseval, channel " << ch;
    EXPECT_NEAR(fractions, 1.0, 1e-12);
  }
  EXPECT_EQ(energies[0].band, Band::LL);
  EXPECT_EQ(energies[0].level, levels);
  EXPECT_EQ(energies[1].band, Band::HL);
  EXPECT_EQ(energies.back().level, 1);
  EXPECT_EQ(energies.back().band, Band::HH);
  // White noise: each finest detail band holds about 1/4 of the energy.
  EXPECT_NEAR(energies.back().fraction, 0.25, 0.03);
}

TEST(WaveletSpectrum, OneBandSignal) {
  const int n = 32, levels = 2;
  std::vector<double> c(std::size_t(n) * n, 0.0);
  const auto r = wavelet::band_rect(n, 2, Band::LH);
  c[std::size_t(r.y0 + 1) * n + r.x0 + 2] = 3.0;
  const auto energies = wavelet::band_energies(c, n, levels);
  for (const auto& e : energies) {
    const bool hit = e.level == 2 && e.band == Band::LH;
    EXPECT_DOUBLE_EQ(e.energy, hit ? 9.0 : 0.0);
    EXPECT_DOUBLE_EQ(e.fraction, hit ? 1.0 : 0.0);
  }
}

TEST(WaveletSpectrum, PictureHasOnePanelPerChannelAndWritesPng) {
  const int n = 128;
  const auto x = test::ramp_bumps_signal(n, test::seed(2));
  std::vector<double> c(x.size());
  wavelet::dwt2_forward_cpu(c, x, n, {wavelet::Family::db3});
  wavelet::CoefficientPictureOptions options;
  options.panel_size = 64;  // max-pooled 2x
  const auto image = wavelet::coefficient_picture(c, n, 4, options);
  EXPECT_EQ(image.width(), 3 * (64 + 12) + 12);
  EXPECT_EQ(image.height(), 64 + 20 + 12);
  // The LL corner (largest magnitudes) is bright, deep inside HH of level 1 is darker.
  const auto ll = image.at(12, 20), hh = image.at(12 + 60, 20 + 60);
  EXPECT_GT(ll.r + ll.g + ll.b, hh.r + hh.g + hh.b);
  const auto dir = test::temp_dir("wavelet_picture");
  image.write_png(dir / "spectrum.png");
  std::ifstream in(dir / "spectrum.png", std::ios::binary);
  char sig[4] = {};
  in.read(sig, 4);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  EXPECT_THROW(wavelet::coefficient_picture(c, n, 9, options), InputError);
  EXPECT_THROW(wavelet::band_energies(std::vector<double>(10), n, 2), InputError);
}

}  // namespace
}  // namespace meshwave
