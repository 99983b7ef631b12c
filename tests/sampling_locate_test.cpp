// locate and gather: GPU kernels against their CPU references on fresh seeded
// inputs, and the CPU reference against a brute-force search in double.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <random>

#include "host/common/errors.h"
#include "host/sampling/locate.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

class SamplingLocateTest : public test::GpuTest {};

std::vector<glm::vec2> random_points(std::size_t count, uint32_t seed, float lo, float hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(lo, hi);
  std::vector<glm::vec2> p(count);
  for (auto& x : p) x = {dist(rng), dist(rng)};
  return p;
}

// Smallest barycentric coordinate of p in triangle t, in double.
double min_barycentric(const SampledSurface& s, uint32_t t, glm::dvec2 p) {
  const glm::dvec2 a = s.uv[s.triangles[t][0]], b = s.uv[s.triangles[t][1]], c = s.uv[s.triangles[t][2]];
  auto cross = [](glm::dvec2 u, glm::dvec2 v) { return u.x * v.y - u.y * v.x; };
  const double area = cross(b - a, c - a);
  return std::min({cross(b - p, c - p) / area, cross(c - p, a - p) / area, cross(a - p, b - p) / area});
}

TEST_F(SamplingLocateTest, CpuFindsTheContainingTriangle) {
  const SampledSurface s = make_test_surface(TestSurface::bumpy, 23, 11, 0.5);
  const LocateIndex index = build_locate_index(s.uv, s.triangles);
  const auto points = random_points(5000, test::seed(5), 0.0f, 1.0f);
  std::vector<Location> loc(points.size(), Location{kNoTriangle, 0, 0, 0});
  locate_cpu(loc, points, index, false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_NE(loc[i].triangle, kNoTriangle) << "point " << i;
    ASSERT_GE(min_barycentric(s, loc[i].triangle, glm::dvec2(points[i])), -1e-5) << "point " << i;
    ASSERT_NEAR(loc[i].b0 + loc[i].b1 + loc[i].b2, 1.0, 1e-5) << "point " << i;
  }
}

TEST_F(SamplingLocateTest, OutsidePointsGoToTheNearestTriangleClamped) {
  const SampledSurface s = make_test_surface(TestSurface::bumpy, 9, 3, 0.5);
  const LocateIndex index = build_locate_index(s.uv, s.triangles);
  const std::vector<glm::vec2> points = {{-0.2f, 0.5f}, {1.3f, 1.3f}, {0.5f, -0.01f}};
  std::vector<Location> loc(points.size(), Location{kNoTriangle, 0, 0, 0});
  locate_cpu(loc, points, index, false);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_NE(loc[i].triangle, kNoTriangle);
    EXPECT_GE(std::min({loc[i].b0, loc[i].b1, loc[i].b2}), 0.0f) << "point " << i;
    EXPECT_NEAR(loc[i].b0 + loc[i].b1 + loc[i].b2, 1.0f, 1e-6f) << "point " << i;
  }
  // (1.3, 1.3) clamps onto the corner vertex (1, 1).
  const std::vector<glm::dvec3> p = gather(loc, s.triangles, s.positions);
  EXPECT_NEAR(p[1].x, 1.0, 1e-6);
  EXPECT_NEAR(p[1].y, 1.0, 1e-6);
}

TEST_F(SamplingLocateTest, GpuMatchesCpuWithAndWithoutWalk) {
  const uint32_t seed = test::seed(0);
  SCOPED_TRACE("seed " + std::to_string(seed));
  const SampledSurface s = make_test_surface(TestSurface::bumpy, 37, seed, 0.5);
  validate(s, SamplingOptions{});  // a valid triangulation: no flipped triangle
  const LocateIndex index = build_locate_index(s.uv, s.triangles);
  auto points = random_points(20000, seed + 1, -0.02f, 1.02f);
  std::vector<Location> cpu(points.size(), Location{kNoTriangle, 0, 0, 0}), gpu_loc = cpu;
  locate_cpu(cpu, points, index, false);
  locate_gpu(test::gpu(), gpu_loc, points, index, false);
  // Move the points a little and walk from the previous triangles.
  std::mt19937 rng(seed + 2);
  std::uniform_real_distribution<float> nudge(-0.03f, 0.03f);
  for (auto& p : points) p += glm::vec2(nudge(rng), nudge(rng));
  std::vector<Location> cpu_walk = cpu, gpu_walk = gpu_loc,
                        cpu_fresh(points.size(), Location{kNoTriangle, 0, 0, 0});
  locate_cpu(cpu_walk, points, index, true);
  locate_gpu(test::gpu(), gpu_walk, points, index, true);
  locate_cpu(cpu_fresh, points, index, false);
  std::vector<glm::vec4> attribute(s.positions.size());
  for (std::size_t i = 0; i < attribute.size(); ++i)
    attribute[i] = glm::vec4(glm::vec3(s.positions[i]), float(i % 7));
  struct Pair {
    const char* name;
    const std::vector<Location>* a;
    const std::vector<Location>* b;
  };
  for (const Pair& pair :
       {Pair{"gpu vs cpu", &gpu_loc, &cpu}, Pair{"gpu walk vs cpu walk", &gpu_walk, &cpu_walk},
        Pair{"cpu walk vs cpu buckets", &cpu_walk, &cpu_fresh}}) {
    std::vector<glm::vec4> va(points.size()), vb(points.size());
    gather_cpu(va, *pair.a, index, attribute);
    gather_cpu(vb, *pair.b, index, attribute);
    // Positions are continuous across edges: compare xyz (w jumps between triangles).
    const test::Comparison d = test::compare(va, vb, 1e-5, [](const glm::vec4& a, const glm::vec4& b) {
      return test::EuclideanDistance{}(glm::vec3(a), glm::vec3(b));
    });
    EXPECT_TRUE(d.ok()) << pair.name << ": " << d.describe();
    EXPECT_LE(d.mean_error, 1e-6) << pair.name << ": " << d.describe();
    std::size_t same_triangle = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      same_triangle += (*pair.a)[i].triangle == (*pair.b)[i].triangle;
    // Only points within float rounding of an edge may differ in triangle.
    EXPECT_GE(same_triangle, points.size() - points.size() / 200) << pair.name;
  }
}

TEST_F(SamplingLocateTest, GatherGpuMatchesCpu) {
  const uint32_t seed = test::seed(0);
  SCOPED_TRACE("seed " + std::to_string(seed));
  const SampledSurface s = make_test_surface(TestSurface::bumpy, 31, seed, 0.5);
  const LocateIndex index = build_locate_index(s.uv, s.triangles);
  const auto points = random_points(30000, seed + 3, 0.0f, 1.0f);
  std::vector<Location> loc(points.size(), Location{kNoTriangle, 0, 0, 0});
  locate_cpu(loc, points, index, false);
  std::mt19937 rng(seed + 4);
  std::uniform_real_distribution<float> dist(-10.0f, 10.0f);
  std::vector<glm::vec4> attribute(s.uv.size());
  for (auto& a : attribute) a = {dist(rng), dist(rng), dist(rng), dist(rng)};
  std::vector<glm::vec4> cpu(points.size()), gpu_values(points.size());
  gather_cpu(cpu, loc, index, attribute);
  gather_gpu(test::gpu(), gpu_values, loc, index, attribute);
  // |values| <= 10: a few float ulps.
  const test::Comparison d = test::compare(cpu, gpu_values, 1e-5);
  EXPECT_TRUE(d.ok()) << d.describe();
  EXPECT_LE(d.mean_error, 1e-6) << d.describe();
}

TEST_F(SamplingLocateTest, LocatesInTheSamplingGridsOwnTriangulation) {
  // Inverse sampling: original vertices located in R's triangulation.
  const SampledSurface s = make_test_surface(TestSurface::cap, 17, 1, 0.3);
  SamplingOptions options;
  options.resolution = 64;
  const SamplingGrid grid = sample(s, options, Backend::cpu);
  const std::vector<Location> cpu = locate(s.uv, grid.uv, grid.triangles(), Backend::cpu);
  const std::vector<Location> gpu_loc = locate(s.uv, grid.uv, grid.triangles(), Backend::gpu);
  const auto a = gather(cpu, grid.triangles(), grid.positions);
  const auto b = gather(gpu_loc, grid.triangles(), grid.positions);
  for (std::size_t i = 0; i < s.uv.size(); ++i) {
    ASSERT_LE(glm::length(a[i] - b[i]), 1e-5) << "vertex " << i;
    // The grid's surface passes within the sampling error of each original vertex.
    ASSERT_LE(glm::length(a[i] - s.positions[i]), 0.02) << "vertex " << i;
  }
}

// The walk's adjacency: across the edge opposite each corner, against an edge map built here.
TEST(SamplingLocateIndex, AdjacencyLinksTheTwoTrianglesOfEachEdge) {
  const SampledSurface s = make_test_surface(TestSurface::bumpy, 9, 3, 0.5);
  const LocateIndex index = build_locate_index(s.uv, s.triangles);
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edge_triangles;
  for (uint32_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = s.triangles[t][(k + 1) % 3], c = s.triangles[t][(k + 2) % 3];
      edge_triangles[{std::min(a, c), std::max(a, c)}].push_back(t);
    }
  for (uint32_t t = 0; t < s.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = s.triangles[t][(k + 1) % 3], c = s.triangles[t][(k + 2) % 3];
      const std::vector<uint32_t>& on_edge = edge_triangles.at({std::min(a, c), std::max(a, c)});
      const int32_t expected = on_edge.size() == 2 ? int32_t(on_edge[0] == t ? on_edge[1] : on_edge[0]) : -1;
      ASSERT_EQ(index.adjacency[3 * t + k], expected) << "triangle " << t << " corner " << k;
    }
  // A non-manifold edge (0, 1) in three triangles: the first two are linked, the third is not.
  const std::vector<glm::dvec2> uv = {{0, 0}, {1, 0}, {0, 1}, {1, -1}, {0.5, 0.5}};
  const LocateIndex fan = build_locate_index(uv, std::vector<glm::uvec3>{{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  EXPECT_EQ(fan.adjacency[2], 1);
  EXPECT_EQ(fan.adjacency[3 + 2], 0);
  EXPECT_EQ(fan.adjacency[6 + 2], -1);
  for (int corner : {0, 1, 3, 4, 6, 7}) EXPECT_EQ(fan.adjacency[corner], -1) << "corner " << corner;
  // A closed fan of 3000 triangles around vertex 0 (the lower end of every spoke): each spoke
  // joins two consecutive triangles.
  const uint32_t spokes = 3000;
  std::vector<glm::dvec2> wheel(spokes + 1, glm::dvec2(0.5));
  std::vector<glm::uvec3> around;
  for (uint32_t k = 0; k < spokes; ++k) {
    const double angle = 2.0 * 3.14159265358979 * k / spokes;
    wheel[k + 1] = glm::dvec2(0.5 + 0.5 * std::cos(angle), 0.5 + 0.5 * std::sin(angle));
    around.push_back({0, k + 1, (k + 1) % spokes + 1});
  }
  const LocateIndex hub = build_locate_index(wheel, around);
  for (uint32_t t = 0; t < spokes; ++t) {
    ASSERT_EQ(hub.adjacency[3 * t + 1], int32_t((t + 1) % spokes)) << "triangle " << t;  // spoke (0, t + 2)
    ASSERT_EQ(hub.adjacency[3 * t + 2], int32_t((t + spokes - 1) % spokes))
        << "triangle " << t;                                  // (0, t + 1)
    ASSERT_EQ(hub.adjacency[3 * t], -1) << "triangle " << t;  // the rim
  }
}

TEST(SamplingLocateInput, RejectsBadTriangulations) {
  const std::vector<glm::dvec2> uv = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_THROW(build_locate_index(uv, std::vector<glm::uvec3>{}), InputError);
  EXPECT_THROW(build_locate_index(uv, std::vector<glm::uvec3>{{0, 1, 3}}), InputError);
  const std::vector<glm::dvec2> bad = {{0, 0}, {1, std::nan("")}, {0, 1}};
  EXPECT_THROW(build_locate_index(bad, std::vector<glm::uvec3>{{0, 1, 2}}), InputError);
  const LocateIndex index = build_locate_index(uv, std::vector<glm::uvec3>{{0, 1, 2}});
  std::vector<Location> loc(2);
  const std::vector<glm::vec2> points(3);
  EXPECT_THROW(locate_cpu(loc, points, index, false), InputError);
}

}  // namespace
}  // namespace meshwave::sampling
