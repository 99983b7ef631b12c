// Helpers shared by the wavelet tests: seeded signals, band extraction (the
// comparisons are tests/support/compare.h).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "host/wavelet/dwt.h"
#include "tests/support/compare.h"

namespace meshwave::test {

inline std::vector<double> random_signal(std::size_t count, std::uint32_t seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-scale, scale);
  std::vector<double> v(count);
  for (double& x : v) x = static_cast<double>(static_cast<float>(dist(rng)));  // float-representable
  return v;
}

// A geometry-image-like signal: x, y ramps across the square, z smooth bumps
// plus a little seeded noise (3 planar channels of N x N).
inline std::vector<double> ramp_bumps_signal(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
  const std::size_t plane = std::size_t(n) * n;
  std::vector<double> v(3 * plane);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double s = x / double(n - 1), t = y / double(n - 1);
      const std::size_t i = std::size_t(y) * n + x;
      v[i] = s + 0.05 * std::sin(3 * t);
      v[plane + i] = t + 0.05 * std::sin(2 * s);
      v[2 * plane + i] = 0.3 * std::exp(-40 * ((s - 0.3) * (s - 0.3) + (t - 0.6) * (t - 0.6))) +
                         0.1 * std::sin(12 * s) * std::cos(9 * t) + noise(rng);
    }
  return v;
}

// Extracts one band of one channel from a Mallat coefficient array.
template <class T>
std::vector<double> band_values(std::span<const T> coefficients, int n, int channel, int level,
                                wavelet::Band band) {
  const wavelet::BandRect r = wavelet::band_rect(n, level, band);
  std::vector<double> out;
  out.reserve(std::size_t(r.size) * r.size);
  const std::size_t base = std::size_t(channel) * n * n;
  for (int y = r.y0; y < r.y0 + r.size; ++y)
    for (int x = r.x0; x < r.x0 + r.size; ++x)
      out.push_back(double(coefficients[base + std::size_t(y) * n + x]));
  return out;
}

inline double max_abs(std::span<const double> v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace meshwave::test
