// Point-to-surface distances (host/render/surface_distance.h): the hierarchy
// against brute force on seeded random meshes and points, and known cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "host/common/errors.h"
#include "host/render/surface_distance.h"
#include "tests/support/test_support.h"

namespace meshwave::render {
namespace {

// A seeded random height-field grid over [0,1]^2 (n x n vertices).
Mesh random_grid(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> height(-0.2, 0.2);
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.positions.push_back({double(i) / (n - 1), double(j) / (n - 1), height(rng)});
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const uint32_t a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  return m;
}

TEST(SurfaceDistance, HierarchyMatchesBruteForce) {
  const uint64_t seed = test::seed(0);
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  const Mesh surface = random_grid(30, rng);
  std::uniform_real_distribution<double> coordinate(-0.5, 1.5);
  std::vector<glm::dvec3> points(2000);
  for (auto& p : points) p = {coordinate(rng), coordinate(rng), coordinate(rng) - 0.5};
  std::vector<double> fast(points.size()), slow(points.size());
  distances_to_surface(fast, points, surface);
  distances_to_surface_brute_force(slow, points, surface);
  double max_error = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double e = std::abs(fast[i] - slow[i]);
    ASSERT_LE(e, 1e-12) << "point " << i << ": " << fast[i] << " vs " << slow[i];
    max_error = std::max(max_error, e);
    sum += e;
  }
  EXPECT_LE(sum / points.size(), 1e-13);
}

TEST(SurfaceDistance, KnownCases) {
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  tri.triangles = {{0, 1, 2}};
  const std::vector<glm::dvec3> points = {
      {0.25, 0.25, 2.0},  // above the face
      {-3.0, -4.0, 0.0},  // nearest the corner (0,0,0)
      {0.5, -1.0, 0.0},   // nearest the edge y = 0
      {1.0, 1.0, 0.0},    // nearest the hypotenuse's midpoint
  };
  std::vector<double> d(points.size());
  distances_to_surface(d, points, tri);
  EXPECT_DOUBLE_EQ(d[0], 2.0);
  EXPECT_DOUBLE_EQ(d[1], 5.0);
  EXPECT_DOUBLE_EQ(d[2], 1.0);
  EXPECT_NEAR(d[3], std::sqrt(0.5), 1e-15);
  // A degenerate (collinear) triangle is a segment.
  Mesh line;
  line.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  line.triangles = {{0, 1, 2}};
  std::vector<glm::dvec3> q = {{1.5, 1.0, 0.0}, {3.0, 0.0, 0.0}};
  std::vector<double> e(2);
  distances_to_surface(e, q, line);
  EXPECT_DOUBLE_EQ(e[0], 1.0);
  EXPECT_DOUBLE_EQ(e[1], 1.0);
}

TEST(SurfaceDistance, BadInput) {
  Mesh empty;
  std::vector<glm::dvec3> points = {{0, 0, 0}};
  std::vector<double> d(1);
  EXPECT_THROW(distances_to_surface(d, points, empty), InputError);
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}};
  tri.triangles = {{0, 1, 2}};
  EXPECT_THROW(distances_to_surface(d, points, tri), InputError);
  std::vector<double> wrong(2);
  tri.positions.push_back({0, 1, 0});
  EXPECT_THROW(distances_to_surface(wrong, points, tri), InputError);
}

}  // namespace
}  // namespace meshwave::render
