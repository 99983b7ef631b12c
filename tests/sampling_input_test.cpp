// Bad input to the sampling stage: clear errors, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>

#include "host/common/errors.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SamplingInput, ResolutionMustBeAPowerOfTwoIn64To4096) {
  const SampledSurface s = make_test_surface(TestSurface::cap, 5);
  for (uint32_t n : {0u, 32u, 100u, 8192u}) {
    SamplingOptions options;
    options.resolution = n;
    const std::string message = error_of([&] { validate(s, options); });
    EXPECT_NE(message.find("power of two in [64, 4096]"), std::string::npos) << n << ": " << message;
  }
}

TEST(SamplingInput, RejectsFlippedParameterization) {
  SampledSurface s = make_test_surface(TestSurface::cap, 5);
  std::swap(s.triangles[7][1], s.triangles[7][2]);
  const std::string message = error_of([&] { validate(s, SamplingOptions{}); });
  EXPECT_NE(message.find("flipped"), std::string::npos) << message;
  EXPECT_NE(message.find("triangle 7"), std::string::npos) << message;
}

TEST(SamplingInput, RejectsBadArrays) {
  SampledSurface s = make_test_surface(TestSurface::cap, 5);
  SampledSurface outside = s;
  outside.uv[3] = {1.5, 0.2};
  EXPECT_NE(error_of([&] { validate(outside, SamplingOptions{}); }).find("vertex 3"), std::string::npos);
  SampledSurface nan = s;
  nan.positions[4].z = std::nan("");
  EXPECT_NE(error_of([&] { validate(nan, SamplingOptions{}); }).find("vertex 4"), std::string::npos);
  SampledSurface index = s;
  index.triangles[2][0] = 999;
  EXPECT_NE(error_of([&] { validate(index, SamplingOptions{}); }).find("triangle 2"), std::string::npos);
  SampledSurface sizes = s;
  sizes.uv.pop_back();
  EXPECT_FALSE(error_of([&] { validate(sizes, SamplingOptions{}); }).empty());
  SampledSurface empty = s;
  empty.triangles.clear();
  EXPECT_FALSE(error_of([&] { validate(empty, SamplingOptions{}); }).empty());
  SamplingOptions bad;
  bad.relax.lambda = 0;
  EXPECT_FALSE(error_of([&] { validate(s, bad); }).empty());
}

TEST(SamplingInput, RejectsBadScheduleOptions) {
  const SampledSurface s = make_test_surface(TestSurface::cap, 5);
  SamplingOptions options;
  options.resolution = 64;
  options.relax.levels = 13;
  EXPECT_NE(error_of([&] { validate(s, options); }).find("levels 13"), std::string::npos);
  options.relax.levels = 0;  // automatic: 16, 32, 64
  EXPECT_EQ(level_count(options), 3u);
  options.resolution = 512;
  EXPECT_EQ(level_count(options), 6u);
  options.relax.patch_samples = 0;
  EXPECT_NE(error_of([&] { validate(s, options); }).find("patch samples 0"), std::string::npos);
  options.relax.patch_samples = 2;
  options.relax.coarse_stall_improvement = 1.5;
  EXPECT_NE(error_of([&] { validate(s, options); }).find("stall improvement"), std::string::npos);
}

// A relaxation that cannot converge within its cap reports it with its figures.
TEST(SamplingInput, CapReachedIsAWarningWithTheFigures) {
  const SampledSurface s = make_test_surface(TestSurface::bump, 21, 1, 0.0);
  SamplingOptions options;
  options.resolution = 64;
  options.flow = false;  // the relaxation's cap
  options.relax.iteration_cap = 3;
  const SamplingGrid grid = sample(s, options, Backend::cpu);
  EXPECT_FALSE(grid.converged);
  ASSERT_FALSE(grid.warnings.empty());
  EXPECT_NE(grid.warnings[0].find("did not converge within 3 iterations"), std::string::npos)
      << grid.warnings[0];
  EXPECT_NE(grid.warnings[0].find("criterion"), std::string::npos) << grid.warnings[0];
  EXPECT_EQ(grid.levels[0].iterations, 3u);
}

// A grid rebuilt from kept samples (the prepare cache's form) gathers at the kept locations
// exactly, and agrees with the grid whose samples are located again; a kept location that
// names no triangle of the surface is refused with the sample's index.
TEST(SamplingInput, KeptGridLocationsRebuildTheGridAndBadOnesAreRefused) {
  const SampledSurface s = make_test_surface(TestSurface::cap, 24);
  SamplingOptions options;
  options.resolution = 64;
  const SamplingGrid grid = sample(s, options, Backend::cpu);
  const GridSamples kept = keep_grid(grid, options, Backend::cpu);
  ASSERT_EQ(kept.locations.size(), kept.uv.size());
  const SamplingGrid rebuilt = grid_from_samples(s, kept, options, Backend::cpu);
  ASSERT_EQ(rebuilt.positions.size(), grid.positions.size());
  for (std::size_t i = 0; i < grid.positions.size(); ++i)
    ASSERT_EQ(rebuilt.positions[i], grid.positions[i]) << "first differing sample " << i;

  GridSamples unlocated = kept;
  unlocated.locations.clear();
  const SamplingGrid relocated = grid_from_samples(s, unlocated, options, Backend::cpu);
  double worst = 0, sum = 0;
  std::size_t first_bad = SIZE_MAX;
  for (std::size_t i = 0; i < grid.positions.size(); ++i) {
    const double d = glm::length(relocated.positions[i] - grid.positions[i]);
    if (d > 1e-6 && first_bad == SIZE_MAX) first_bad = i;
    worst = std::max(worst, d), sum += d;
  }
  EXPECT_LE(worst, 1e-6) << "first sample over 1e-6: " << first_bad;
  EXPECT_LE(sum / double(grid.positions.size()), 1e-7);

  GridSamples bad = kept;
  bad.locations[77].triangle = uint32_t(s.triangles.size());
  const std::string message = error_of([&] { grid_from_samples(s, bad, options, Backend::cpu); });
  EXPECT_NE(message.find("sample 77"), std::string::npos) << message;
  bad = kept;
  bad.locations.resize(10);
  EXPECT_NE(error_of([&] { grid_from_samples(s, bad, options, Backend::cpu); }).find("10 locations"),
            std::string::npos);
}

}  // namespace
}  // namespace meshwave::sampling
