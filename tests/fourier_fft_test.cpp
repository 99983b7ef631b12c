// The 2D FFT (host/fourier/fft.h): the GPU Stockham passes against the KISS
// FFT reference on fresh seeded data, forward and inverse, at several sizes;
// both against numpy.fft.fft2 (an external oracle, float64) on random data
// written to a file; the round trip; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/fourier/fft.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using fourier::FftDirection;
using Complex = std::complex<float>;

class FourierFftTest : public test::GpuTest {};

std::vector<Complex> random_grid(int n, int channels, uint32_t seed, bool real_only = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Complex> v(std::size_t(channels) * n * n);
  for (Complex& c : v) c = {u(rng), real_only ? 0.0f : u(rng)};
  return v;
}

// Max and mean |a - b| relative to max |b|; fails naming the first element
// beyond `tolerance`.
void expect_close(const std::vector<Complex>& a, const std::vector<Complex>& b, double tolerance,
                  const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  double peak = 0;
  for (const Complex& x : b) peak = std::max(peak, double(std::abs(x)));
  // Errors relative to the peak: an absolute tolerance of tolerance * peak.
  const double scale = std::max(peak, 1e-30);
  const test::Comparison d = test::compare(a, b, tolerance * scale);
  EXPECT_TRUE(d.ok()) << what << " (errors relative to the peak " << scale << "): " << d.describe();
  EXPECT_LE(d.mean_error / scale, tolerance / 4) << what << ": " << d.describe();
}

TEST_F(FourierFftTest, GpuMatchesKissFftForwardAndInverse) {
  uint32_t seed = test::seed(100);
  for (const int n : {2, 8, 64, 256}) {
    for (const FftDirection direction : {FftDirection::forward, FftDirection::inverse}) {
      const std::vector<Complex> in = random_grid(n, 3, seed++);
      std::vector<Complex> cpu(in.size()), gpu(in.size());
      fourier::fft2_cpu(cpu, in, n, 3, direction);
      fourier::fft2_gpu(test::gpu(), gpu, in, n, 3, direction);
      // float FFTs: error ~ log2(N) eps relative to the largest coefficient.
      expect_close(
          gpu, cpu, 2e-6 * std::log2(2.0 * n),
          "N = " + std::to_string(n) + (direction == FftDirection::forward ? " forward" : " inverse"));
    }
  }
}

TEST_F(FourierFftTest, RoundTripIsTheIdentity) {
  const int n = 128;
  const std::vector<Complex> in = random_grid(n, 3, test::seed(7));
  std::vector<Complex> spectrum(in.size()), back(in.size());
  fourier::fft2_gpu(test::gpu(), spectrum, in, n, 3, FftDirection::forward);
  fourier::fft2_gpu(test::gpu(), back, spectrum, n, 3, FftDirection::inverse);
  expect_close(back, in, 1e-5, "GPU round trip");
  fourier::fft2_cpu(spectrum, in, n, 3, FftDirection::forward);
  fourier::fft2_cpu(back, spectrum, n, 3, FftDirection::inverse);
  expect_close(back, in, 1e-5, "CPU round trip");
}

TEST_F(FourierFftTest, BothMatchNumpyFft2) {
  const auto dir = test::temp_dir("numpy_fft2");
  const int n = 64;
  const std::vector<Complex> in = random_grid(n, 1, test::seed(42));
  {
    std::ofstream f(dir / "in.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(in.data()), std::streamsize(in.size() * sizeof(Complex)));
  }
  std::ofstream(dir / "fft2.py") << "import sys\nimport numpy as np\n"
                                    "x = np.fromfile(sys.argv[1], dtype=np.complex64).astype(np.complex128)"
                                    ".reshape("
                                 << n << ", " << n
                                 << ")\n"
                                    "np.fft.fft2(x).astype(np.complex64).tofile(sys.argv[2])\n";
  const test::ToolResult r = test::run_shell(test::python() + " " + (dir / "fft2.py").string() + " " +
                                             (dir / "in.bin").string() + " " + (dir / "out.bin").string());
  ASSERT_EQ(r.exit_code, 0) << "python3 with numpy failed (install python3-numpy): " << r.err;
  std::vector<Complex> expected(in.size());
  {
    std::ifstream f(dir / "out.bin", std::ios::binary);
    f.read(reinterpret_cast<char*>(expected.data()), std::streamsize(expected.size() * sizeof(Complex)));
    ASSERT_TRUE(f) << "numpy wrote too little";
  }
  std::vector<Complex> cpu(in.size()), gpu(in.size());
  fourier::fft2_cpu(cpu, in, n, 1, FftDirection::forward);
  fourier::fft2_gpu(test::gpu(), gpu, in, n, 1, FftDirection::forward);
  expect_close(cpu, expected, 1e-5, "KISS FFT vs numpy");
  expect_close(gpu, expected, 1e-5, "GPU vs numpy");
}

TEST_F(FourierFftTest, RejectsBadSizes) {
  std::vector<Complex> v(9 * 3), w(9 * 3);
  EXPECT_THROW(fourier::fft2_cpu(w, v, 3, 3, FftDirection::forward), InputError);
  EXPECT_THROW(fourier::fft2_gpu(test::gpu(), w, v, 3, 3, FftDirection::forward), InputError);
  std::vector<Complex> short_out(4);
  std::vector<Complex> in(16);
  EXPECT_THROW(fourier::fft2_cpu(short_out, in, 4, 1, FftDirection::forward), InputError);
}

}  // namespace
}  // namespace meshwave
