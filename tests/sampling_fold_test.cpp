// The fold guard (host/sampling/fold_guard.h, DESIGN.md §4): steps applied colour by colour
// never fold the grid, on either backend, even with steps far too long; and a folded grid
// (a bilinear upsample can fold) is untangled into a fold-free one that keeps every sample
// away from the fold where it was.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "host/sampling/fold_guard.h"
#include "host/sampling/relax.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

TEST(SamplingFoldGuard, CountsTheSamplesOfAFold) {
  const uint32_t n = 16;
  std::vector<glm::vec2> u = jittered_sampling_grid(n, test::seed(3), 0.2f);
  EXPECT_EQ(grid_samples_on_folds(u, n), 0u);
  // Push sample (7,7) past its right neighbour: its triangles and theirs fold.
  u[7 * n + 7].x = u[7 * n + 9].x;
  const uint32_t folded = grid_samples_on_folds(u, n);
  EXPECT_GE(folded, 3u);
  EXPECT_LE(folded, 13u);  // the samples of the folded triangles only
}

TEST(SamplingFoldGuard, UntangleRemovesFoldsAndKeepsTheRest) {
  const uint32_t seed = test::seed(0), n = 32;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  const std::vector<glm::vec2> fold_free = jittered_sampling_grid(n, seed, 0.2f);
  std::vector<glm::vec2> target = fold_free;
  // Three folds at random interior places, apart from each other.
  const uint32_t centres[3][2] = {{6 + uint32_t(rng() % 4), 6 + uint32_t(rng() % 4)},
                                  {20 + uint32_t(rng() % 4), 8 + uint32_t(rng() % 4)},
                                  {12 + uint32_t(rng() % 4), 22 + uint32_t(rng() % 4)}};
  for (const auto& c : centres) {
    const uint32_t i = c[1] * n + c[0];
    target[i] = target[i + 2 * n + 2];  // onto a sample two rows and columns away
  }
  ASSERT_GT(grid_samples_on_folds(target, n), 0u);
  std::vector<glm::vec2> u = target;
  const uint32_t off = untangle_grid(u, n);
  EXPECT_EQ(grid_samples_on_folds(u, n), 0u);
  EXPECT_GT(off, 0u);
  // Samples more than 4 rows or columns from every fold reach their position exactly.
  std::size_t first_wrong = SIZE_MAX, wrong = 0;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      bool near = false;
      for (const auto& c : centres)
        near = near || (std::abs(int(x) - int(c[0])) <= 4 + 2 && std::abs(int(y) - int(c[1])) <= 4 + 2);
      const std::size_t i = std::size_t(y) * n + x;
      if (!near && u[i] != target[i]) {
        if (first_wrong == SIZE_MAX) first_wrong = i;
        ++wrong;
      }
    }
  EXPECT_EQ(wrong, 0u) << "first sample away from the folds that moved: " << first_wrong;
  std::printf("untangled: %u of %u samples left off their position\n", off, n * n);
}

TEST(SamplingFoldGuard, UntangleLeavesAFoldFreeGridAsItIs) {
  const uint32_t n = 32;
  const std::vector<glm::vec2> fold_free = jittered_sampling_grid(n, test::seed(11), 0.2f);
  std::vector<glm::vec2> u = fold_free;
  EXPECT_EQ(untangle_grid(u, n), 0u);
  EXPECT_EQ(u, fold_free);
}

// Steps twice as long as DESIGN.md's step (lambda 2) in zhou and the literal mode, from a
// jittered start: the colour passes keep every grid triangle positive.
class SamplingFoldRelaxTest : public test::GpuTest {};

TEST_F(SamplingFoldRelaxTest, LongStepsNeverFoldTheGrid) {
  const uint32_t seed = test::seed(0);
  SCOPED_TRACE("seed " + std::to_string(seed));
  const SampledSurface surface = make_test_surface(TestSurface::bumpy, 29, seed, 0.5);
  const SurfaceData data = prepare_surface(surface);
  for (SamplingMode mode : {SamplingMode::zhou, SamplingMode::adaptive_literal, SamplingMode::adaptive}) {
    for (Backend backend : {Backend::cpu, Backend::gpu}) {
      SCOPED_TRACE(std::string(to_string(mode)) + (backend == Backend::gpu ? " gpu" : " cpu"));
      RelaxOptions options;
      options.lambda = 2.0;
      options.literal_step_tolerance = 0.0;
      options.step_shrink = 0.0;  // the plain steps
      options.iteration_cap = 10;
      options.check_every = 5;
      RelaxLevel level;
      level.n = 32;
      level.literal = mode == SamplingMode::adaptive_literal;
      level.zhou_target = mode == SamplingMode::zhou;
      level.epsilon = 0.0;
      std::vector<glm::vec2> u = jittered_sampling_grid(level.n, seed + 1, 0.24f);
      ASSERT_EQ(grid_samples_on_folds(u, level.n), 0u);
      std::vector<float> log_weight(u.size(), 0.0f);
      std::vector<Location> locations(u.size(), Location{kNoTriangle, 0, 0, 0});
      for (int round = 0; round < 4; ++round) {
        if (backend == Backend::gpu)
          relax_level_gpu(test::gpu(), u, log_weight, locations, data, options, level);
        else
          relax_level_cpu(u, log_weight, locations, data, options, level);
        ASSERT_EQ(grid_samples_on_folds(u, level.n), 0u) << "after " << 10 * (round + 1) << " iterations";
      }
    }
  }
}

}  // namespace
}  // namespace meshwave::sampling
