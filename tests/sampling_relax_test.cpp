// The relaxation kernels (density, weights, finish, and per colour relax with its
// re-locate, in one submission per chunk) against the CPU reference running the
// same colour-by-colour schedule, on fresh seeded surfaces and jittered start grids,
// for exactly 1, 10 and 100 iterations (epsilon 0, cap = K).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <random>

#include "host/sampling/kernels.h"
#include "host/sampling/relax.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

class SamplingRelaxTest : public test::GpuTest {};

// The seed of the surface and start grid (printed with every comparison):
// test::seed(0), so MESHWAVE_TEST_SEED=S runs seed S and MESHWAVE_TEST_SEED=random
// a fresh one.
uint32_t fresh_seed() {
  return test::seed(0);
}

// The GPU's small-grid variant (RelaxOptions::fused_finish_max_samples and
// inline_cells_max_samples: reductions finished in the last subgroup, cell areas inline) or its
// large-grid one (finish and cell-area dispatches).
enum class Finish { fused, dispatched };

// patch: the coarse-level patch density (area density of the 128^2 regular grid); n: grid side.
// step_control: the finest level's per-sample step control (RelaxOptions::step_shrink).
void run_and_compare(SamplingMode mode, uint32_t iterations, double tolerance, uint32_t seed,
                     bool patch = false, uint32_t n = 64, Finish finish = Finish::fused,
                     bool step_control = false) {
  SCOPED_TRACE(std::string(to_string(mode)) + (patch ? " (patch density)" : "") +
               (step_control ? " (step control)" : "") + ", n = " + std::to_string(n) +
               (finish == Finish::fused ? ", fused" : ", dispatched") + " finish, " +
               std::to_string(iterations) + " iterations, seed " + std::to_string(seed));
  const SampledSurface surface = make_test_surface(TestSurface::bumpy, 29, seed, 0.5);
  SurfaceData data = prepare_surface(surface);
  if (patch) data.finest_area_density = regular_grid_area_density(data.index, data.vertex_values, 128);
  // One level: a coarse one with the patch density, else the finest (with or without the step
  // control); no criterion, stall or budget stop, so exactly `iterations` steps.
  RelaxOptions options;
  options.fused_finish_max_samples = finish == Finish::fused ? n * n : 0;
  options.inline_cells_max_samples = finish == Finish::fused ? n * n : 0;
  options.literal_step_tolerance = 0.0;
  options.iteration_cap = iterations;
  options.coarse_iteration_cap = 0;
  options.coarse_stall_window = 0;
  options.check_every = 7;  // several submissions, one not full
  if (step_control)
    options.step_control_after = 2;  // (default 10) so that it acts within the 10-iteration comparison
  else
    options.step_shrink = 0.0;
  RelaxLevel level;
  level.n = n;
  level.literal = mode == SamplingMode::adaptive_literal;
  level.zhou_target = mode == SamplingMode::zhou;
  level.coarse = patch;
  level.epsilon = 0.0;  // never stops on the criterion
  const std::vector<glm::vec2> start = jittered_sampling_grid(n, seed + 1, 0.2f);
  std::vector<glm::vec2> u_cpu = start, u_gpu = start;
  std::vector<float> w_cpu(start.size(), 0.0f), w_gpu = w_cpu;
  std::vector<Location> l_cpu(start.size(), Location{kNoTriangle, 0, 0, 0}), l_gpu = l_cpu;
  const RelaxResult cpu = relax_level_cpu(u_cpu, w_cpu, l_cpu, data, options, level);
  const RelaxResult gpu_result = relax_level_gpu(test::gpu(), u_gpu, w_gpu, l_gpu, data, options, level);
  EXPECT_EQ(cpu.iterations, iterations);
  EXPECT_EQ(gpu_result.iterations, iterations);
  EXPECT_EQ(cpu.status, 2u);
  EXPECT_EQ(gpu_result.status, 2u);
  const test::Comparison d = test::compare(u_cpu, u_gpu, tolerance);
  // The locations the relax passes left (each moved sample re-located in its pass): the same
  // triangle, except a sample on an edge within float rounding, which either side may hold; and
  // barycentrics as close as the uv allow (triangles ~1/28 wide: a uv difference d moves them by
  // ~28 d; measured up to 1.1e-5 at d ~ 1e-7, 2.6e-2 at the literal tie's d = 3.5e-4).
  std::size_t other_triangle = 0;
  double barycentric_max = 0;
  for (std::size_t i = 0; i < l_cpu.size(); ++i) {
    if (l_cpu[i].triangle != l_gpu[i].triangle) {
      ++other_triangle;
      continue;
    }
    barycentric_max =
        std::max({barycentric_max, double(std::abs(l_cpu[i].b0 - l_gpu[i].b0)),
                  double(std::abs(l_cpu[i].b1 - l_gpu[i].b1)), double(std::abs(l_cpu[i].b2 - l_gpu[i].b2))});
  }
  std::printf(
      "%-16s%s%s n=%u %s %3u iterations: uv max diff %.3g (sample %zu, %zu over %.0e), mean %.3g; "
      "locations: %zu in another triangle, barycentrics max diff %.3g; criterion cpu %.6f gpu %.6f; "
      "seed %u\n",
      to_string(mode), patch ? " patch" : "", step_control ? " step-control" : "", n,
      finish == Finish::fused ? "fused" : "dispatched", iterations, d.max_error, d.argmax, d.failures,
      tolerance, d.mean_error, other_triangle, barycentric_max, cpu.error, gpu_result.error, seed);
  if (iterations == 1) {
    EXPECT_TRUE(d.ok()) << d.describe();
  } else {
    // J_T, the Jacobian of the triangle of M that holds u_i, enters the step (the literal mode's
    // Eq. 9 step J_T^+ (vbar - v_i); the corrected modes' rho): a sample that lands on an edge of
    // M within float rounding (~1e-7) can be located in different triangles by the two backends,
    // and its next step, then its neighbours', differ. Measured over 200 runs (fresh seeds): the
    // corrected modes' max 9.7e-6, never over 1e-5 but close; adaptive-literal over 1e-5 in 2 % of
    // the runs, at most 42 samples of 37^2 and 1e-4 apart (seed 1146232116: 3.5e-4). Every other
    // sample must agree to the tolerance, and none by more than a fraction of a cell.
    EXPECT_LE(d.failures, std::max<std::size_t>(2, u_cpu.size() / 16)) << d.describe();
    EXPECT_LE(d.max_error, 2e-3) << d.describe();
  }
  EXPECT_LE(other_triangle, 2u);
  EXPECT_LE(barycentric_max, 1e-4 + 100 * d.max_error);
  if (step_control && iterations > 1) {
    // The control is at work: without it the grid ends elsewhere (the first step never scales:
    // there is no previous step to reverse).
    RelaxOptions off = options;
    off.step_shrink = 0.0;
    std::vector<glm::vec2> u_off = start;
    std::vector<float> w_off(start.size(), 0.0f);
    std::vector<Location> l_off(start.size(), Location{kNoTriangle, 0, 0, 0});
    relax_level_cpu(u_off, w_off, l_off, data, off, level);
    const double changed = test::compare(u_cpu, u_off, tolerance).max_error;
    std::printf("  step control moved the grid by up to %.3g against no control\n", changed);
    EXPECT_GT(changed, 2e-5);
  }
  EXPECT_NEAR(cpu.error, gpu_result.error, 1e-3 + 0.02 * cpu.error);
  EXPECT_NEAR(cpu.first_error, gpu_result.first_error, 1e-5);
}

// The colour passes' packing (shaders/sampling_common.glsl colour_sample, mirrored on the host):
// the three passes together visit every sample exactly once, each pass only its colour.
TEST(SamplingColourPasses, EveryGridSampleOnceInItsColour) {
  for (uint32_t n : {2u, 3u, 16u, 17u, 37u, 64u, 512u}) {
    std::vector<int> visits(std::size_t(n) * n, 0);
    for (uint32_t colour = 0; colour < 3; ++colour)
      for (uint32_t k = 0; k < detail::colour_sample_count(n); ++k) {
        const uint32_t i = detail::colour_sample(k, n, colour);
        if (i == detail::kNoSample) continue;
        ASSERT_LT(i, n * n) << "n " << n << " colour " << colour << " invocation " << k;
        EXPECT_EQ((i % n + i / n) % 3, colour) << "n " << n << " sample " << i;
        ++visits[i];
      }
    for (std::size_t i = 0; i < visits.size(); ++i) ASSERT_EQ(visits[i], 1) << "n " << n << " sample " << i;
  }
}

TEST_F(SamplingRelaxTest, GpuMatchesCpuAfter1And10Iterations) {
  const uint32_t seed = fresh_seed();
  for (SamplingMode mode : {SamplingMode::adaptive, SamplingMode::zhou, SamplingMode::adaptive_literal}) {
    run_and_compare(mode, 1, 1e-6, seed);
    run_and_compare(mode, 10, 1e-5, seed);
  }
  run_and_compare(SamplingMode::adaptive, 1, 1e-6, seed, true);
  run_and_compare(SamplingMode::adaptive, 10, 1e-5, seed, true);
  // With the step control (no 1-iteration run: the first step has no previous one to turn from).
  for (SamplingMode mode : {SamplingMode::adaptive, SamplingMode::zhou})
    run_and_compare(mode, 10, 1e-5, seed, false, 64, Finish::fused, true);
  run_and_compare(SamplingMode::adaptive, 10, 1e-5, seed, false, 64, Finish::dispatched, true);
}

// Both GPU variants (small grid: reductions finished by the last subgroup of the dispatch, cell
// areas inline; large grid: finish and cell-area dispatches), on a grid whose sample count is no multiple of
// the workgroup (37^2 = 5 x 256 + 89) nor of a subgroup, and on a 64^2 one.
TEST_F(SamplingRelaxTest, GpuMatchesCpuWithEitherFinishAndPartialWorkgroups) {
  const uint32_t seed = fresh_seed();
  for (Finish finish : {Finish::fused, Finish::dispatched}) {
    run_and_compare(SamplingMode::adaptive, 10, 1e-5, seed, false, 37, finish);
    run_and_compare(SamplingMode::zhou, 10, 1e-5, seed, true, 37, finish);
    run_and_compare(SamplingMode::adaptive_literal, 10, 1e-5, seed, false, 37, finish);
  }
  run_and_compare(SamplingMode::adaptive, 10, 1e-5, seed, false, 64, Finish::dispatched);
}

// After 100 iterations the two still agree to ~1e-4 of the unit square:
// float rounding differences (exp/log/division ulps, sum order of the
// means) grow slowly through the integrating weights; they stay far below a
// cell (1/63).
TEST_F(SamplingRelaxTest, GpuStaysCloseToCpuAfter100Iterations) {
  const uint32_t seed = fresh_seed();
  run_and_compare(SamplingMode::adaptive, 100, 1e-3, seed);
  run_and_compare(SamplingMode::adaptive, 100, 1e-3, seed, false, 64, Finish::fused, true);
}

TEST_F(SamplingRelaxTest, GpuAndCpuSampleTheSameGrid) {
  const SampledSurface surface = make_test_surface(TestSurface::cap, 33, 5, 0.3);
  SamplingOptions options;
  options.resolution = 64;
  options.flow = false;                  // the relaxation's kernels
  options.relax.gpu_min_resolution = 0;  // every level on the GPU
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

// RelaxOptions::gpu_min_resolution: the GPU backend runs the levels below it on the CPU
// reference (the same function), and says so per level.
TEST_F(SamplingRelaxTest, GpuBackendRunsLevelsBelowItsMinimumOnTheCpu) {
  const SampledSurface surface = make_test_surface(TestSurface::cap, 33, 5, 0.3);
  SamplingOptions options;
  options.resolution = 64;
  options.flow = false;  // the relaxation's levels
  options.relax.gpu_min_resolution = 32;
  const SamplingGrid hybrid = sample(surface, options, Backend::gpu);
  options.relax.gpu_min_resolution = 0;
  const SamplingGrid gpu_only = sample(surface, options, Backend::gpu);
  ASSERT_EQ(hybrid.levels.size(), 3u);
  ASSERT_EQ(gpu_only.levels.size(), 3u);
  EXPECT_EQ(hybrid.levels[0].backend, Backend::cpu);
  EXPECT_EQ(hybrid.levels[1].backend, Backend::gpu);
  EXPECT_EQ(hybrid.levels[2].backend, Backend::gpu);
  for (const auto& level : gpu_only.levels) EXPECT_EQ(level.backend, Backend::gpu);
  EXPECT_EQ(hybrid.backend, Backend::gpu);
  double max_diff = 0;
  for (std::size_t i = 0; i < hybrid.uv.size(); ++i)
    max_diff = std::max(max_diff, glm::length(hybrid.uv[i] - gpu_only.uv[i]));
  EXPECT_LE(max_diff, 1e-3);
  EXPECT_TRUE(hybrid.converged);
}

}  // namespace
}  // namespace meshwave::sampling
