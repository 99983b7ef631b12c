// Quality the sampling must show (issues 4 and 18), on generated surfaces with
// strongly varying stretch at N = 64: adaptive reaches uniformity <= 0.01,
// no higher than zhou's or regular's, lower wherever those are above 0.01;
// every mode has 0 folded cells; the relaxed modes stop on their criterion; and
// adaptive at N = 128, 256 and 512.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>

#include "host/common/progress.h"
#include "host/sampling/measures.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

class SamplingQualityTest : public test::GpuTest, public ::testing::WithParamInterface<TestSurface> {};

TEST_P(SamplingQualityTest, AdaptiveIsUniformAndNeverWorse) {
  const TestSurface kind = GetParam();
  const SampledSurface surface = make_test_surface(kind, 41, 7, 0.0);
  std::map<SamplingMode, SamplingMeasures> measures;
  for (SamplingMode mode :
       {SamplingMode::regular, SamplingMode::zhou, SamplingMode::adaptive, SamplingMode::adaptive_literal}) {
    SamplingOptions options;
    options.mode = mode;
    options.resolution = 64;
    // zhou and adaptive-literal do not reach their criterion on these surfaces
    // (Eq. 2's border bias in zhou's target; the paper's step-size stop): a
    // lower cap keeps the suite fast and changes their uniformity by < 0.01.
    if (mode == SamplingMode::zhou || mode == SamplingMode::adaptive_literal)
      options.relax.iteration_cap = 300;
    // The CPU reference is faster than lavapipe's dispatch overhead at N = 64; the
    // default mode runs on the GPU.
    const Backend backend = mode == SamplingMode::adaptive ? Backend::gpu : Backend::cpu;
    if (std::getenv("MESHWAVE_PROGRESS")) set_progress_enabled(true);
    const SamplingGrid grid = sample(surface, options, backend);
    const SamplingMeasures m = measure(surface, grid, false);
    measures[mode] = m;
    std::printf("%-15s %-17s uniformity %.4f  edge_cv %.3f  folded %llu  iterations", to_string(kind),
                to_string(mode), m.uniformity, m.edge_cv, (unsigned long long)m.folded_cells);
    for (const auto& l : grid.levels)
      std::printf(" %u%s", l.iterations,
                  l.stalled     ? "(stall)"
                  : l.budget    ? "(budget)"
                  : l.converged ? ""
                                : "(cap)");
    std::printf("\n");
    EXPECT_EQ(m.folded_cells, 0u) << to_string(mode);
    if (mode == SamplingMode::adaptive) {
      EXPECT_TRUE(grid.converged) << to_string(mode) << " stopped on its cap";
      // The finest level on the criterion; coarse levels on it, their stall stop or their budget.
      EXPECT_LT(grid.levels.back().error, options.epsilon);
      EXPECT_FALSE(grid.levels.back().stalled);
    }
  }
  const double adaptive = measures[SamplingMode::adaptive].uniformity;
  EXPECT_LE(adaptive, 0.01);
  for (SamplingMode other : {SamplingMode::regular, SamplingMode::zhou}) {
    const double u = measures[other].uniformity;
    EXPECT_LE(adaptive, u + 1e-3) << "adaptive worse than " << to_string(other);
    if (u > 0.01) {
      EXPECT_LT(adaptive, u) << to_string(other);
    }
  }
}

// Issue #18's bar at working resolutions on the same generated kinds (a tall narrow bump, a
// deep cap, a mesh graded towards a corner, an exponentially stretched strip): adaptive stops
// on its criterion at N = 128, 256 and 512, below regular where regular is above 0.01, with no
// folded cell (the real discs are in sampling_realdata_test.cpp).
TEST_P(SamplingQualityTest, AdaptiveConvergesAtWorkingResolutions) {
  const TestSurface kind = GetParam();
  const SampledSurface surface = make_test_surface(kind, 81, 7, 0.3);
  for (uint32_t n : {128u, 256u, 512u}) {
    SamplingOptions options;
    options.resolution = n;
    const SamplingGrid grid = sample(surface, options, Backend::gpu);
    const SamplingMeasures m = measure(surface, grid, false);
    SamplingOptions regular_options = options;
    regular_options.mode = SamplingMode::regular;
    const SamplingMeasures regular = measure(surface, sample(surface, regular_options, Backend::gpu), false);
    std::printf("%-15s N = %3u adaptive %.4f (regular %.4f), folded %llu, %u rounds and sweeps\n",
                to_string(kind), n, m.uniformity, regular.uniformity, (unsigned long long)m.folded_cells,
                grid.iterations());
    EXPECT_TRUE(grid.converged) << "N = " << n;
    ASSERT_FALSE(grid.levels.empty()) << "N = " << n;
    EXPECT_EQ(grid.levels.back().method, LevelMethod::flow)
        << "N = " << n << ": the relaxation's grid was kept";
    EXPECT_LE(m.uniformity, 0.01) << "N = " << n;
    if (regular.uniformity > 0.01) EXPECT_LT(m.uniformity, regular.uniformity) << "N = " << n;
    EXPECT_EQ(m.folded_cells, 0u) << "N = " << n;
  }
}

INSTANTIATE_TEST_SUITE_P(Surfaces, SamplingQualityTest,
                         ::testing::Values(TestSurface::bump, TestSurface::cap, TestSurface::corner_refined,
                                           TestSurface::strip),
                         [](const auto& info) {
                           std::string name = to_string(info.param);
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace meshwave::sampling
