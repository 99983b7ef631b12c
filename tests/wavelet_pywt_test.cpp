// The CPU reference and the GPU transform against PyWavelets:
// pywt.wavedec2(x, family, mode='periodization', level=L) band by band, every
// orthogonal family, N in {64, 256, 1024}, on fresh random data written to a
// temporary file. A missing python3 or pywt fails the test (CI installs
// python3-pywt). Also: cdf97 against pywt's bior4.4 (the same 9/7 filter
// bank, up to a shift and the sign of the highpass).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "host/wavelet/dwt.h"
#include "host/wavelet/dwt_gpu.h"
#include "tests/support/test_support.h"
#include "tests/wavelet_test_util.h"

namespace meshwave {
namespace {

using wavelet::Band;
using wavelet::Family;

class WaveletPywtTest : public test::GpuTest {};

// Reads a whole file of float64 values.
std::vector<double> read_doubles(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<double> v(std::filesystem::file_size(path) / 8);
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(v.size() * 8));
  return v;
}

// Writes float32 samples; returns them widened to double.
std::vector<double> write_random_floats(const std::filesystem::path& path, std::size_t count,
                                        std::uint32_t seed) {
  const std::vector<double> v = test::random_signal(count, seed);
  std::vector<float> f(v.begin(), v.end());
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(f.data()), std::streamsize(f.size() * 4));
  return v;
}

// The python side: for each job "wavelet N levels in out [shift-sign]" computes
// wavedec2 in float64 of the float32 input and writes the Mallat array.
constexpr const char* kScript = R"PY(
import sys, warnings
import numpy as np
import pywt
warnings.simplefilter("ignore")
for job in open(sys.argv[1]).read().split("\n"):
    if not job.strip():
        continue
    name, n, levels, src, dst = job.split()
    n, levels = int(n), int(levels)
    x = np.fromfile(src, dtype=np.float32).astype(np.float64).reshape(n, n)
    c = pywt.wavedec2(x, name, mode="periodization", level=levels)
    a = np.zeros((n, n))
    h = n >> levels
    a[:h, :h] = c[0]
    for (cH, cV, cD) in c[1:]:
        h = cH.shape[0]
        a[:h, h:2 * h] = cV
        a[h:2 * h, :h] = cH
        a[h:2 * h, h:2 * h] = cD
    a.tofile(dst)
)PY";

void run_pywt(const std::filesystem::path& dir, const std::string& jobs) {
  { std::ofstream(dir / "wavedec2.py") << kScript; }
  { std::ofstream(dir / "jobs.txt") << jobs; }
  const test::ToolResult r = test::run_shell(test::python() + " " + (dir / "wavedec2.py").string() + " " +
                                             (dir / "jobs.txt").string());
  ASSERT_EQ(r.exit_code, 0) << "python3 with PyWavelets failed (install python3-pywt): " << r.err;
}

TEST_F(WaveletPywtTest, OrthogonalFamiliesMatchWavedec2BandByBand) {
  const auto dir = test::temp_dir("wavelet_pywt");
  const Family families[] = {Family::haar, Family::db2, Family::db3, Family::db4};
  const int sizes[] = {64, 256, 1024};
  std::string jobs;
  std::vector<std::vector<double>> inputs;
  std::uint32_t seed = test::seed(20261213);
  for (int n : sizes) {
    const auto path = dir / ("x" + std::to_string(n) + ".f32");
    inputs.push_back(write_random_floats(path, std::size_t(n) * n, seed++));
    for (Family f : families) {
      const int levels = wavelet::resolve_levels(n, {f});
      jobs += std::string(wavelet::to_string(f)) + " " + std::to_string(n) + " " + std::to_string(levels) +
              " " + path.string() + " " +
              (dir / (std::string(wavelet::to_string(f)) + std::to_string(n) + ".f64")).string() + "\n";
    }
  }
  run_pywt(dir, jobs);
  if (HasFatalFailure()) return;

  for (std::size_t si = 0; si < std::size(sizes); ++si) {
    const int n = sizes[si];
    const std::vector<double>& x = inputs[si];
    const std::vector<float> xf(x.begin(), x.end());
    for (Family f : families) {
      SCOPED_TRACE(std::string(wavelet::to_string(f)) + " N=" + std::to_string(n));
      const wavelet::DwtOptions options{f};
      const int levels = wavelet::resolve_levels(n, options);
      const auto expected =
          read_doubles(dir / (std::string(wavelet::to_string(f)) + std::to_string(n) + ".f64"));
      ASSERT_EQ(expected.size(), x.size());
      std::vector<double> cpu(x.size());
      wavelet::dwt2_forward_cpu(cpu, x, n, options);
      std::vector<float> gpu(x.size());
      wavelet::dwt2_forward_gpu(test::gpu(), gpu, xf, n, options);
      for (int level = levels; level >= 1; --level)
        for (Band band : {Band::LL, Band::HL, Band::LH, Band::HH}) {
          if (band == Band::LL && level != levels) continue;
          SCOPED_TRACE(std::string("level ") + std::to_string(level) + " band " + wavelet::to_string(band));
          const auto e = test::band_values<double>(expected, n, 0, level, band);
          const auto c = test::band_values<double>(cpu, n, 0, level, band);
          const auto g = test::band_values<float>(gpu, n, 0, level, band);
          const double scale = std::max(test::max_abs(e), 1e-30);
          // CPU in double: rounding only. GPU in float32: relative error <= 1e-5 of the band's peak.
          const auto sc = test::compare<double, double>(e, c, 1e-10 * scale);
          EXPECT_LT(sc.first_failure, 0) << "CPU: " << sc.describe();
          const auto sg = test::compare<double, double>(e, g, 1e-5 * scale);
          EXPECT_LT(sg.first_failure, 0) << "GPU: " << sg.describe();
        }
    }
  }
}

// cdf97 (lifting) equals pywt's bior4.4 filter bank one level deep, up to a
// circular shift of each band and the sign of the highpass.
TEST_F(WaveletPywtTest, Cdf97IsBior44UpToShiftAndSign) {
  const auto dir = test::temp_dir("wavelet_bior");
  const int n = 64;
  const auto x = write_random_floats(dir / "x.f32", std::size_t(n) * n, test::seed(99));
  run_pywt(dir, "bior4.4 64 1 " + (dir / "x.f32").string() + " " + (dir / "b.f64").string() + "\n");
  if (HasFatalFailure()) return;
  const auto expected = read_doubles(dir / "b.f64");
  std::vector<double> ours(x.size());
  wavelet::dwt2_forward_cpu(ours, x, n, {Family::cdf97, wavelet::Mode::periodization, 1});
  for (Band band : {Band::LL, Band::HL, Band::LH, Band::HH}) {
    SCOPED_TRACE(wavelet::to_string(band));
    const auto e = test::band_values<double>(expected, n, 0, 1, band);
    const auto o = test::band_values<double>(ours, n, 0, 1, band);
    const int h = n / 2;
    const double sign = (band == Band::HL || band == Band::LH) ? -1.0 : 1.0;
    double best = INFINITY;
    for (int sy = -2; sy <= 2; ++sy)
      for (int sx = -2; sx <= 2; ++sx) {
        double err = 0.0;
        for (int y = 0; y < h; ++y)
          for (int xx = 0; xx < h; ++xx) {
            const int yy = ((y + sy) % h + h) % h, xs = ((xx + sx) % h + h) % h;
            err = std::max(err, std::abs(sign * o[y * h + xx] - e[yy * h + xs]));
          }
        best = std::min(best, err);
      }
    EXPECT_LT(best, 1e-9 * test::max_abs(e)) << "no shift of our band matches bior4.4";
  }
}

}  // namespace
}  // namespace meshwave
