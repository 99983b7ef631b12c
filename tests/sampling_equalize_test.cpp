// The density-equalizing flow (host/sampling/equalize.h): its Poisson solver against the
// 5-point Neumann Laplacian it inverts, and the grid it finds against the equal-area grid
// known in closed form for a separable map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <numbers>
#include <random>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/generate/generate.h"
#include "host/pipeline/surface_source.h"
#include "host/sampling/equalize.h"
#include "host/sampling/fold_guard.h"
#include "host/sampling/measures.h"
#include "host/sampling/sample.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

TEST(SamplingEqualizeTest, PoissonInvertsTheNeumannLaplacian) {
  std::mt19937 rng(test::seed(1));
  std::uniform_real_distribution<double> value(0.0, 4.0);
  for (uint32_t r : {2u, 8u, 64u}) {
    std::vector<double> rhs(std::size_t(r) * r), psi(rhs.size());
    double mean = 0;
    for (double& v : rhs) mean += (v = value(rng));
    mean /= double(rhs.size());
    solve_neumann_poisson(psi, rhs, r);
    double psi_mean = 0, max_error = 0;
    std::size_t first_bad = SIZE_MAX;
    for (uint32_t y = 0; y < r; ++y)
      for (uint32_t x = 0; x < r; ++x) {
        auto at = [&](int xx, int yy) {
          xx = std::clamp(xx, 0, int(r) - 1);  // ghost cells mirror the border (zero flux)
          yy = std::clamp(yy, 0, int(r) - 1);
          return psi[std::size_t(yy) * r + xx];
        };
        const double laplacian = (at(x + 1, y) + at(x - 1, y) + at(x, y + 1) + at(x, y - 1) - 4 * at(x, y)) *
                                 double(r) * double(r);
        const double error = std::abs(laplacian - (rhs[std::size_t(y) * r + x] - mean));
        if (error > 1e-8 && first_bad == SIZE_MAX) first_bad = std::size_t(y) * r + x;
        max_error = std::max(max_error, error);
        psi_mean += at(x, y);
      }
    EXPECT_LT(max_error, 1e-8) << "r = " << r << ", first cell over: " << first_bad;
    EXPECT_NEAR(psi_mean / double(rhs.size()), 0.0, 1e-12) << "r = " << r;
  }
  std::vector<double> bad(12), out(12);
  EXPECT_THROW(solve_neumann_poisson(out, bad, 3), InputError);
}

// A plane over the square whose map compresses one axis: x = phi(u), y = v, phi(t) =
// (e^{k t} - 1) / (e^k - 1) sampled at the mesh's vertices (piecewise linear in between). The
// surface area per uv area is phi'(u), so the equal-area grid is known: node (i, j) at
// (phi^-1(i / (N-1)), j / (N-1)), phi^-1 of the piecewise linear phi. (With both axes
// compressed the equal-area grid is not unique: the flow finds another than the separable one.)
struct SeparableSheet {
  SampledSurface surface;
  std::vector<double> knots;  // phi at the mesh's vertex coordinates t_k = k / (side - 1)
  double inverse(double value) const {
    const std::size_t side = knots.size();
    const auto it = std::upper_bound(knots.begin(), knots.end(), value);
    const std::size_t k = std::clamp<std::size_t>(std::size_t(it - knots.begin()), 1, side - 1) - 1;
    const double t = (value - knots[k]) / (knots[k + 1] - knots[k]);
    return (double(k) + t) / double(side - 1);
  }
};

SeparableSheet separable_sheet(uint32_t side, double k) {
  SeparableSheet sheet;
  for (uint32_t i = 0; i < side; ++i) {
    const double t = double(i) / double(side - 1);
    sheet.knots.push_back((std::exp(k * t) - 1) / (std::exp(k) - 1));
  }
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      sheet.surface.uv.push_back({double(x) / (side - 1), double(y) / (side - 1)});
      sheet.surface.positions.push_back({sheet.knots[x], double(y) / (side - 1), 0.0});
    }
  for (uint32_t y = 0; y + 1 < side; ++y)
    for (uint32_t x = 0; x + 1 < side; ++x) {
      const uint32_t a = y * side + x, b = a + 1, c = a + side + 1, d = a + side;
      sheet.surface.triangles.push_back({a, b, c});
      sheet.surface.triangles.push_back({a, c, d});
    }
  return sheet;
}

TEST(SamplingEqualizeTest, FlowFindsTheKnownEqualAreaGrid) {
  const SeparableSheet sheet = separable_sheet(48, 3.0);  // phi' spans 20x: cells of 1/20 the area at u = 0
  SamplingOptions options;
  options.resolution = 64;
  const SamplingGrid regular = [&] {
    SamplingOptions o = options;
    o.mode = SamplingMode::regular;
    return sample(sheet.surface, o, Backend::cpu);
  }();
  const SamplingGrid grid = sample(sheet.surface, options, Backend::cpu);
  const uint32_t n = options.resolution;
  const SamplingMeasures m = measure(sheet.surface, grid, false);
  const SamplingMeasures m_regular = measure(sheet.surface, regular, false);
  std::printf("separable sheet N = %u: uniformity regular %.4f, flow %.4f, %u rounds and sweeps\n", n,
              m_regular.uniformity, m.uniformity, grid.iterations());
  EXPECT_TRUE(grid.converged);
  EXPECT_GT(m_regular.uniformity, 0.3);
  EXPECT_LE(m.uniformity, options.epsilon);
  EXPECT_EQ(m.folded_cells, 0u);
  ASSERT_FALSE(grid.levels.empty());
  EXPECT_EQ(grid.levels.front().method, LevelMethod::flow);
  // Every node within a tenth of a cell of the known grid; border nodes on their side.
  const double cell = 1.0 / double(n - 1);
  double max_error = 0;
  std::size_t worst = 0;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const std::size_t i = std::size_t(y) * n + x;
      const glm::dvec2 expected(sheet.inverse(x * cell), y * cell);
      const double error = std::max(std::abs(grid.uv[i].x - expected.x), std::abs(grid.uv[i].y - expected.y));
      if (error > max_error) max_error = error, worst = i;
      if (x == 0) {
        EXPECT_EQ(grid.uv[i].x, 0.0) << i;
      }
      if (x == n - 1) {
        EXPECT_EQ(grid.uv[i].x, 1.0) << i;
      }
      if (y == 0) {
        EXPECT_EQ(grid.uv[i].y, 0.0) << i;
      }
      if (y == n - 1) {
        EXPECT_EQ(grid.uv[i].y, 1.0) << i;
      }
    }
  std::printf("largest distance from the known grid: %.3f cells at node %zu\n", max_error / cell, worst);
  EXPECT_LT(max_error, 0.1 * cell) << "node " << worst;
}

// The grid sampled with 1 and with 3 host threads, bit for bit (first differing sample named).
void expect_same_grid_for_1_and_3_threads(const SampledSurface& surface, const SamplingOptions& options) {
  setenv("MESHWAVE_THREADS", "1", 1);
  const SamplingGrid one = sample(surface, options, Backend::cpu);
  setenv("MESHWAVE_THREADS", "3", 1);
  const SamplingGrid three = sample(surface, options, Backend::cpu);
  unsetenv("MESHWAVE_THREADS");
  ASSERT_EQ(one.uv.size(), three.uv.size());
  std::size_t first = SIZE_MAX;
  for (std::size_t i = 0; i < one.uv.size() && first == SIZE_MAX; ++i)
    if (one.uv[i] != three.uv[i]) first = i;
  EXPECT_EQ(first, SIZE_MAX) << "first differing sample " << first;
}

TEST(SamplingEqualizeTest, SameGridForEveryThreadCount) {
  const SeparableSheet sheet = separable_sheet(40, 2.0);
  SamplingOptions options;
  options.resolution = 128;
  expect_same_grid_for_1_and_3_threads(sheet.surface, options);
}

// g = a / mean(a) of a grid's chord quads: its smallest and largest value.
std::pair<double, double> density_ratio_range(const SamplingGrid& grid) {
  const uint32_t n = grid.resolution;
  std::vector<double> area;
  double mean = 0;
  for (uint32_t y = 0; y + 1 < n; ++y)
    for (uint32_t x = 0; x + 1 < n; ++x) {
      const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
      const glm::dvec3 ac = grid.positions[c] - grid.positions[a], bd = grid.positions[d] - grid.positions[b];
      mean += area.emplace_back(0.5 * glm::length(glm::cross(ac, bd)));
    }
  mean /= double(area.size());
  const auto [lo, hi] = std::minmax_element(area.begin(), area.end());
  return {*lo / mean, *hi / mean};
}

// Issue #18's kind of surface without shared data: a sphere cut open at a small hole (a cap of
// 0.95 pi, "closed-ish"). Its mean-value map puts the hole's rim on the square's border and
// squeezes the rest of the sphere into the middle, so g = a / mean(a) spans more than four
// decades on the regular grid (0.0106..159 at N = 128), as on a cut closed scan. The flow's full
// rounds fold and its damped ones raise the criterion at every step, so before the hard rounds
// (EqualizeOptions::fold_clip) it kept none (0.774 at N = 128, then the relaxation ran).
TEST(SamplingEqualizeTest, FlowEqualizesASurfaceWhoseDensitySpansDecades) {
  const SampledSurface surface =
      pipeline::parameterized_surface(generate::spherical_cap(48, 96, 0.95 * std::numbers::pi));
  for (uint32_t n : {128u, 256u, 512u}) {
    SamplingOptions options;
    options.resolution = n;
    options.flow_options.fold_clip = 8.0;  // the hard rounds (the default, kept here)
    SamplingOptions regular_options = options;
    regular_options.mode = SamplingMode::regular;
    const SamplingGrid regular = sample(surface, regular_options, Backend::cpu);
    const auto [lo, hi] = density_ratio_range(regular);
    StageTimes times;
    const SamplingGrid grid = sample(surface, options, Backend::cpu, &times);
    const SamplingMeasures m = measure(surface, grid, false);
    const SamplingMeasures m_regular = measure(surface, regular, false);
    std::printf(
        "cap 0.95 pi N = %u: g %.4g..%.4g, uniformity regular %.4f, flow %.4f, %u rounds and sweeps, %.0f "
        "ms\n",
        n, lo, hi, m_regular.uniformity, m.uniformity, grid.iterations(), times.ms("sample"));
    EXPECT_GT(hi / lo, 1e3) << "N = " << n;
    ASSERT_FALSE(grid.levels.empty());
    EXPECT_EQ(grid.levels.back().method, LevelMethod::flow) << "N = " << n << ": the relaxation ran";
    EXPECT_TRUE(grid.converged) << "N = " << n;
    EXPECT_LE(m.uniformity, options.epsilon) << "N = " << n;
    EXPECT_LT(m.uniformity, m_regular.uniformity) << "N = " << n;
    EXPECT_EQ(m.folded_cells, 0u) << "N = " << n;
  }
}

// An upsampled map that folds is untangled from the map itself (untangle_from_map): a grid
// packed towards one side as the mean-value map packs a cut scan's ears, x' = (e^{20x} - 1) /
// (e^20 - 1) (the first columns' cells 1e-11 of the square, below the relaxation guard's floor),
// with six nodes thrown across a neighbour, comes back fold-free; every node more than the
// rings' reach from a thrown one keeps its place bit for bit, and a fold-free grid is left as
// it is. untangle_grid, which starts from the regular grid and keeps its guard's floor, cannot
// reach the packed columns and leaves many nodes off the map.
TEST(SamplingEqualizeTest, UntangleFromTheMapMovesOnlyNodesNearItsFolds) {
  const uint32_t n = 65;
  std::vector<glm::vec2> packed(std::size_t(n) * n);
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const double s = double(x) / (n - 1), t = double(y) / (n - 1);
      packed[std::size_t(y) * n + x] =
          glm::vec2(float(x == n - 1 ? 1.0 : std::expm1(20 * s) / std::expm1(20.0)),
                    float(t + 0.02 * std::sin(std::numbers::pi * t) * std::sin(2 * std::numbers::pi * s)));
    }
  auto fold_count = [&](const std::vector<glm::vec2>& u) {
    uint32_t count = 0;
    auto area = [&](std::size_t a, std::size_t b, std::size_t c) {
      const glm::dvec2 pa(u[a]), pb(u[b]), pc(u[c]);
      return (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    };
    for (uint32_t y = 0; y + 1 < n; ++y)
      for (uint32_t x = 0; x + 1 < n; ++x) {
        const std::size_t a = std::size_t(y) * n + x, b = a + 1, c = a + n + 1, d = a + n;
        count += !(area(a, b, c) > 0) + !(area(a, c, d) > 0);
      }
    return count;
  };
  ASSERT_EQ(fold_count(packed), 0u);
  std::vector<glm::vec2> same = packed;
  EXPECT_TRUE(untangle_from_map(same, n));
  EXPECT_EQ(same, packed) << "a fold-free grid was changed";

  std::mt19937 rng(test::seed(7));
  std::uniform_int_distribution<int> coordinate(6, int(n) - 7);
  std::vector<glm::ivec2> thrown;
  std::vector<glm::vec2> tangled = packed;
  while (thrown.size() < 6) {
    const glm::ivec2 p(coordinate(rng), coordinate(rng));
    bool apart = true;
    for (const glm::ivec2& q : thrown)
      apart = apart && std::max(std::abs(p.x - q.x), std::abs(p.y - q.y)) > 12;
    if (!apart) continue;
    thrown.push_back(p);
    const std::size_t i = std::size_t(p.y) * n + p.x;
    // Across its right-hand neighbour, and a little up: its star turns over.
    tangled[i] = tangled[i + 1] + 0.5f * (tangled[i + 1] - tangled[i]) + glm::vec2(0, 0.3f / float(n - 1));
  }
  const uint32_t folds_before = fold_count(tangled);
  ASSERT_GT(folds_before, 0u);
  std::vector<glm::vec2> untangled = tangled;
  ASSERT_TRUE(untangle_from_map(untangled, n));
  EXPECT_EQ(fold_count(untangled), 0u);
  const int reach = 5;  // max_rings (4) and the folded triangles' own nodes
  uint32_t moved = 0;
  std::size_t first_far_move = SIZE_MAX;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x) {
      const std::size_t i = std::size_t(y) * n + x;
      if (untangled[i] == tangled[i]) continue;
      ++moved;
      int nearest = INT32_MAX;
      for (const glm::ivec2& q : thrown)
        nearest = std::min(nearest, std::max(std::abs(int(x) - q.x), std::abs(int(y) - q.y)));
      if (nearest > reach && first_far_move == SIZE_MAX) first_far_move = i;
    }
  EXPECT_EQ(first_far_move, SIZE_MAX) << "node " << first_far_move << " moved, far from every fold";
  EXPECT_GT(moved, 0u);
  std::vector<glm::vec2> from_regular = tangled;
  untangle_grid(from_regular, n);
  uint32_t regular_moved = 0;
  for (std::size_t i = 0; i < tangled.size(); ++i) regular_moved += from_regular[i] != tangled[i];
  std::printf("%u folded triangles; untangle_from_map moved %u nodes, untangle_grid %u\n", folds_before,
              moved, regular_moved);
  EXPECT_LT(moved, regular_moved);
}

// The hard rounds (clipped fields, the fold guard) give the same grid for every thread count too.
TEST(SamplingEqualizeTest, SameGridForEveryThreadCountWhereTheDensitySpansDecades) {
  const SampledSurface surface =
      pipeline::parameterized_surface(generate::spherical_cap(48, 96, 0.95 * std::numbers::pi));
  SamplingOptions options;
  options.resolution = 128;
  options.flow_options.fold_clip = 8.0;  // the hard rounds (the default, kept here)
  expect_same_grid_for_1_and_3_threads(surface, options);
}

TEST(SamplingEqualizeTest, RejectsMismatchedSizes) {
  const SeparableSheet sheet = separable_sheet(8, 1.0);
  const SurfaceData data = prepare_surface(sheet.surface);
  std::vector<glm::vec2> u(10);
  std::vector<Location> locations(10);
  EXPECT_THROW(equalize_density(u, locations, data, 4, EqualizeOptions{}), InputError);
}

}  // namespace
}  // namespace meshwave::sampling
