// The fold guard of inverse sampling (host/pipeline/fold_repair.h).
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <vector>

#include "host/generate/generate.h"
#include "host/mesh/surface_change.h"
#include "host/pipeline/fold_repair.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(FoldRepair, AnEditThatFoldsNothingIsLeftBitForBit) {
  const Mesh m = generate::square_grid(20);
  std::vector<glm::dvec3> after = m.positions;
  for (auto& p : after) p.z += 0.05 * std::sin(6 * p.x) * std::cos(5 * p.y);
  const std::vector<glm::dvec3> copy = after;
  const auto report = pipeline::repair_folds(after, m.positions, m, vertex_adjacency(m));
  EXPECT_EQ(report.turned_before, 0u);
  EXPECT_EQ(report.rounds, 0);
  for (std::size_t v = 0; v < after.size(); ++v) ASSERT_EQ(after[v], copy[v]) << "vertex " << v;
}

// A smooth lift plus a tangential jitter of a few vertices by more than
// their spacing (the aliased displacement of a too-coarse grid): the guard
// removes every fold and touches only the neighbourhood of the jitter.
TEST(FoldRepair, AliasedJitterIsUnfoldedLocally) {
  const uint32_t n = 40;
  const Mesh m = generate::square_grid(n);
  const double spacing = 1.0 / (n - 1);
  std::vector<glm::dvec3> after = m.positions;
  for (auto& p : after) p.z += 0.1 * std::sin(3 * p.x);
  std::mt19937 rng(test::seed(5));
  std::uniform_int_distribution<uint32_t> pick(n + 1, n * (n - 1) - 2);
  std::vector<uint32_t> jittered;
  for (int k = 0; k < 12; ++k) {
    const uint32_t v = pick(rng);
    after[v].x += 1.8 * spacing;
    jittered.push_back(v);
  }
  const std::vector<glm::dvec3> before_repair = after;
  ASSERT_GT(measure_surface_change(m, after).folded, 0u);
  const auto report = pipeline::repair_folds(after, m.positions, m, vertex_adjacency(m));
  EXPECT_GT(report.turned_before, 0u);
  EXPECT_EQ(report.turned_after, 0u);
  EXPECT_EQ(measure_surface_change(m, after).folded, 0u);
  // Far from every jittered vertex (more than 8 spacings) nothing changed.
  std::size_t far = 0;
  for (std::size_t v = 0; v < after.size(); ++v) {
    bool near = false;
    for (uint32_t j : jittered) near |= glm::length(m.positions[v] - m.positions[j]) < 8 * spacing;
    if (near) continue;
    ++far;
    ASSERT_EQ(after[v], before_repair[v]) << "vertex " << v;
  }
  EXPECT_GT(far, 100u);
}

}  // namespace
}  // namespace meshwave
