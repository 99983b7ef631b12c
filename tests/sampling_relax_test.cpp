// The relaxation kernels (density, weights, finish, relax, unfold, locate,
// gather in one submission per chunk) against the CPU reference running the
// same Jacobi schedule, on fresh seeded surfaces and jittered start grids,
// for exactly 1, 10 and 100 iterations (epsilon 0, cap = K).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <random>

#include "host/sampling/relax.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

class SamplingRelaxTest : public test::GpuTest {};

struct Difference {
  double max = 0, mean = 0;
  std::size_t first_over = SIZE_MAX;
};

Difference compare(const std::vector<glm::vec2>& a, const std::vector<glm::vec2>& b, double tolerance) {
  Difference d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = std::max(std::abs(a[i].x - b[i].x), std::abs(a[i].y - b[i].y));
    d.max = std::max(d.max, e);
    d.mean += e;
    if (e > tolerance && d.first_over == SIZE_MAX) d.first_over = i;
  }
  d.mean /= double(a.size());
  return d;
}

// A jittered regular start grid (borders stay on their sides, corners fixed).
std::vector<glm::vec2> start_grid(uint32_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);
  std::vector<glm::vec2> u(std::size_t(n) * n);
  const float h = 1.0f / float(n - 1);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      glm::vec2 p(x * h, y * h);
      if (x > 0 && x + 1 < n) p.x += jitter(rng) * h;
      if (y > 0 && y + 1 < n) p.y += jitter(rng) * h;
      u[std::size_t(y) * n + x] = p;
    }
  return u;
}

// patch: the coarse-level patch density (area density of the 128^2 regular grid).
void run_and_compare(SamplingMode mode, uint32_t iterations, double tolerance, uint32_t seed,
                     bool patch = false) {
  SCOPED_TRACE(std::string(to_string(mode)) + (patch ? " (patch density)" : "") + ", " +
               std::to_string(iterations) + " iterations, seed " + std::to_string(seed));
  const SampledSurface surface = make_test_surface(TestSurface::bumpy, 29, seed, 0.5);
  SurfaceData data = prepare_surface(surface);
  if (patch) data.finest_area_density = regular_grid_area_density(data.index, data.vertex_values, 128);
  RelaxParameters p;
  p.patch_density = patch;
  p.n = 64;
  p.literal = mode == SamplingMode::adaptive_literal;
  p.zhou_target = mode == SamplingMode::zhou;
  p.epsilon = 0.0f;  // never stops on the criterion: exactly `iterations` steps
  p.step_tolerance = 0.0f;
  p.cap = iterations;
  p.check_every = 7;  // several submissions, one not full
  const std::vector<glm::vec2> start = start_grid(p.n, seed + 1);
  std::vector<glm::vec2> u_cpu = start, u_gpu = start;
  std::vector<float> w_cpu(start.size(), 0.0f), w_gpu = w_cpu;
  std::vector<Location> l_cpu(start.size(), Location{kNoTriangle, 0, 0, 0}), l_gpu = l_cpu;
  const RelaxResult cpu = relax_level_cpu(u_cpu, w_cpu, l_cpu, data, p);
  const RelaxResult gpu_result = relax_level_gpu(test::gpu(), u_gpu, w_gpu, l_gpu, data, p);
  EXPECT_EQ(cpu.iterations, iterations);
  EXPECT_EQ(gpu_result.iterations, iterations);
  EXPECT_EQ(cpu.status, 2u);
  EXPECT_EQ(gpu_result.status, 2u);
  const Difference d = compare(u_cpu, u_gpu, tolerance);
  std::printf("%-16s%s %3u iterations: uv max diff %.3g, mean %.3g; criterion cpu %.6f gpu %.6f\n",
              to_string(mode), patch ? " patch" : "", iterations, d.max, d.mean, cpu.error, gpu_result.error);
  EXPECT_LE(d.max, tolerance) << "first sample over: " << d.first_over;
  EXPECT_NEAR(cpu.error, gpu_result.error, 1e-3 + 0.02 * cpu.error);
  EXPECT_NEAR(cpu.first_error, gpu_result.first_error, 1e-5);
}

TEST_F(SamplingRelaxTest, GpuMatchesCpuAfter1And10Iterations) {
  std::random_device device;
  const uint32_t seed = device();
  for (SamplingMode mode : {SamplingMode::adaptive, SamplingMode::zhou, SamplingMode::adaptive_literal}) {
    run_and_compare(mode, 1, 1e-6, seed);
    run_and_compare(mode, 10, 1e-5, seed);
  }
  run_and_compare(SamplingMode::adaptive, 1, 1e-6, seed, true);
  run_and_compare(SamplingMode::adaptive, 10, 1e-5, seed, true);
}

// After 100 iterations the two still agree to ~1e-4 of the unit square:
// float rounding differences (exp/log/division ulps, sum order of the
// means) grow slowly through the integrating weights; they stay far below a
// cell (1/63).
TEST_F(SamplingRelaxTest, GpuStaysCloseToCpuAfter100Iterations) {
  std::random_device device;
  run_and_compare(SamplingMode::adaptive, 100, 1e-3, device());
}

TEST_F(SamplingRelaxTest, GpuAndCpuSampleTheSameGrid) {
  const SampledSurface surface = make_test_surface(TestSurface::cap, 33, 5, 0.3);
  SamplingOptions options;
  options.resolution = 64;
  const SamplingGrid cpu = sample(surface, options, Backend::cpu);
  const SamplingGrid gpu_grid = sample(surface, options, Backend::gpu);
  ASSERT_EQ(cpu.levels.size(), 3u);
  ASSERT_EQ(gpu_grid.levels.size(), 3u);
  double max_diff = 0;
  for (std::size_t i = 0; i < cpu.uv.size(); ++i)
    max_diff = std::max(max_diff, glm::length(cpu.uv[i] - gpu_grid.uv[i]));
  for (int l = 0; l < 3; ++l) {
    EXPECT_TRUE(cpu.levels[l].converged);
    EXPECT_TRUE(gpu_grid.levels[l].converged);
    // The stop may fall one iteration apart where the criterion crosses epsilon within rounding.
    EXPECT_NEAR(double(cpu.levels[l].iterations), double(gpu_grid.levels[l].iterations), 2.0)
        << "level " << l;
  }
  EXPECT_LE(max_diff, 1e-3);
}

}  // namespace
}  // namespace meshwave::sampling
