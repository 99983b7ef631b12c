// Topology report on small meshes whose answers are known by construction,
// welding, and angle-weighted normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <random>

#include "host/common/errors.h"
#include "host/mesh/normals.h"
#include "host/mesh/topology.h"
#include "host/mesh/weld.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

// n x n vertex grid on [0,1]^2 (z = 0), CCW seen from +z.
Mesh grid(int n) {
  Mesh m;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) m.positions.push_back({x / double(n - 1), y / double(n - 1), 0.0});
  for (int y = 0; y + 1 < n; ++y)
    for (int x = 0; x + 1 < n; ++x) {
      const unsigned a = y * n + x, b = a + 1, c = a + n, d = c + 1;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

// Torus of u x v quads with the grid's wrap-around identified: genus 1, closed.
Mesh torus(int u, int v) {
  Mesh m;
  for (int j = 0; j < v; ++j)
    for (int i = 0; i < u; ++i) {
      const double a = 2 * M_PI * i / u, b = 2 * M_PI * j / v;
      m.positions.push_back({(2 + std::cos(b)) * std::cos(a), (2 + std::cos(b)) * std::sin(a), std::sin(b)});
    }
  for (int j = 0; j < v; ++j)
    for (int i = 0; i < u; ++i) {
      const unsigned a = j * u + i, b = j * u + (i + 1) % u, c = ((j + 1) % v) * u + i,
                     d = ((j + 1) % v) * u + (i + 1) % u;
      m.triangles.push_back({a, b, d});
      m.triangles.push_back({a, d, c});
    }
  return m;
}

Mesh tetrahedron() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return m;
}

double signed_area_xy(const Mesh& m, const std::vector<std::uint32_t>& loop) {
  double area = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const glm::dvec3 p = m.positions[loop[i]], q = m.positions[loop[(i + 1) % loop.size()]];
    area += p.x * q.y - q.x * p.y;
  }
  return area / 2;
}

TEST(MeshTopology, GridIsADiscWithACounterClockwiseBoundary) {
  const Mesh m = grid(5);
  const TopologyReport r = topology(m);
  EXPECT_EQ(r.vertices, 25u);
  EXPECT_EQ(r.faces, 32u);
  EXPECT_EQ(r.edges, 56u);  // 2*4*5 axis edges + 16 diagonals
  EXPECT_EQ(r.euler, 1);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_loops, 1u);
  EXPECT_EQ(r.boundary_edges, 16u);
  ASSERT_TRUE(r.genus.has_value());
  EXPECT_EQ(*r.genus, 0);
  EXPECT_TRUE(r.is_disc);
  ASSERT_EQ(r.boundary_loop_vertices.size(), 1u);
  EXPECT_EQ(r.boundary_loop_vertices[0].size(), 16u);
  EXPECT_NEAR(signed_area_xy(m, r.boundary_loop_vertices[0]), 1.0, 1e-12) << "boundary must run CCW";
  EXPECT_NO_THROW(require_disc(r, "grid"));
}

TEST(MeshTopology, ClosedSurfacesHaveTheirGenus) {
  const TopologyReport tet = topology(tetrahedron());
  EXPECT_EQ(tet.boundary_loops, 0u);
  EXPECT_EQ(tet.euler, 2);
  EXPECT_EQ(tet.genus.value_or(-1), 0);
  EXPECT_FALSE(tet.is_disc);
  EXPECT_THROW(require_disc(tet, "tetrahedron"), TopologyError);
  const TopologyReport t = topology(torus(8, 6));
  EXPECT_EQ(t.vertices, 48u);
  EXPECT_EQ(t.faces, 96u);
  EXPECT_EQ(t.edges, 144u);
  EXPECT_EQ(t.euler, 0);
  EXPECT_EQ(t.boundary_loops, 0u);
  EXPECT_EQ(t.genus.value_or(-1), 1);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  try {
    require_disc(t, "torus");
    FAIL() << "a torus is not a disc";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("torus: not a manifold disc: it is closed"), std::string::npos)
        << e.what();
  }
}

TEST(MeshTopology, AnnulusAndTwoComponentsAreNotDiscs) {
  // A grid with its centre quad removed: one component, two boundary loops.
  Mesh annulus = grid(4);
  annulus.triangles.erase(annulus.triangles.begin() + 8, annulus.triangles.begin() + 10);  // quad (1,1)
  const TopologyReport a = topology(annulus);
  EXPECT_EQ(a.boundary_loops, 2u);
  EXPECT_EQ(a.genus.value_or(-1), 0);
  EXPECT_FALSE(a.is_disc);
  ASSERT_EQ(a.boundary_loop_vertices.size(), 2u);
  EXPECT_EQ(a.boundary_loop_vertices[0].size(), 12u);  // longest first
  EXPECT_GT(signed_area_xy(annulus, a.boundary_loop_vertices[0]), 0.0);
  EXPECT_LT(signed_area_xy(annulus, a.boundary_loop_vertices[1]), 0.0) << "a hole runs clockwise";
  Mesh two = grid(3);
  const Mesh other = grid(3);
  for (const glm::dvec3& p : other.positions) two.positions.push_back(p + glm::dvec3(5, 0, 0));
  for (const glm::uvec3& t : other.triangles) two.triangles.push_back(t + glm::uvec3(9));
  const TopologyReport r = topology(two);
  EXPECT_EQ(r.components, 2u);
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_FALSE(r.is_disc);
}

TEST(MeshTopology, NonManifoldEdgesVerticesAndOrientation) {
  // Three triangles on one edge.
  Mesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const TopologyReport f = topology(fin);
  EXPECT_EQ(f.non_manifold_edges, 1u);
  EXPECT_FALSE(f.genus.has_value());
  EXPECT_FALSE(f.is_disc);
  // Two triangles touching at one vertex (a bow tie).
  Mesh bow;
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  const TopologyReport b = topology(bow);
  EXPECT_EQ(b.non_manifold_vertices, 1u);
  EXPECT_EQ(b.non_manifold_edges, 0u);
  EXPECT_EQ(b.components, 1u);
  EXPECT_FALSE(b.is_disc);
  EXPECT_TRUE(b.boundary_loop_vertices.empty()) << "loop order is ambiguous at a bow-tie vertex";
  // A Moebius strip: 1 boundary loop but not orientable.
  Mesh moebius;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const glm::dvec3 c(std::cos(a), std::sin(a), 0),
        up(std::cos(a / 2) * c.x, std::cos(a / 2) * c.y, std::sin(a / 2));
    moebius.positions.push_back(c * 3.0 + up * 0.5);
    moebius.positions.push_back(c * 3.0 - up * 0.5);
  }
  for (int i = 0; i < n; ++i) {
    unsigned a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % n), d = 2 * ((i + 1) % n) + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    moebius.triangles.push_back({a, b, d});
    moebius.triangles.push_back({a, d, c});
  }
  const TopologyReport mo = topology(moebius);
  EXPECT_FALSE(mo.orientable);
  EXPECT_EQ(mo.boundary_loops, 1u);
  EXPECT_FALSE(mo.genus.has_value());
  EXPECT_FALSE(mo.is_disc);
  // A disc with one triangle flipped: orientable, but its edges disagree.
  Mesh flipped = grid(3);
  std::swap(flipped.triangles[3].y, flipped.triangles[3].z);
  const TopologyReport fl = topology(flipped);
  EXPECT_TRUE(fl.orientable);
  EXPECT_EQ(fl.inconsistent_edges, 3u);
}

TEST(MeshTopology, DegenerateFacesAndBadIndices) {
  Mesh m = grid(3);
  m.triangles.push_back({0, 0, 1});  // repeated index: left out of the counts
  m.positions.push_back({0.25, 0, 0});
  m.triangles.push_back({0, 9, 1});  // collinear: zero area, counted
  const TopologyReport r = topology(m);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_EQ(r.faces, 9u);
  Mesh bad = grid(2);
  bad.triangles.push_back({0, 1, 7});
  EXPECT_THROW(topology(bad), InputError);
}

TEST(MeshWeld, ExactWeldMergesSignedZerosAndKeepsFirstPosition) {
  const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {-0.0, 0, 0}, {1, 0, 0}, {1, 1e-12, 0}};
  std::vector<glm::dvec3> welded;
  const auto map = weld_positions(p, 0.0, welded);
  EXPECT_EQ(welded.size(), 3u);
  EXPECT_EQ(map, (std::vector<std::uint32_t>{0, 1, 0, 1, 2}));
  const auto loose = weld_positions(p, 1e-9, welded);
  EXPECT_EQ(welded.size(), 2u);
  EXPECT_EQ(loose[4], 1u);
  EXPECT_THROW(weld_positions(p, -1.0, welded), InputError);
}

// The exact weld (an open-addressing table, probes fetched ahead) against a std::map of the
// positions' bits: many points drawn from a small pool, so most weld; -0.0 welds to +0.0;
// every NaN stays its own vertex.
TEST(MeshWeld, ExactWeldMatchesAMapOfTheBits) {
  std::mt19937 rng(test::seed(11));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<glm::dvec3> pool(1500);
  for (auto& x : pool) x = {u(rng), u(rng), u(rng)};
  pool[7] = {0.0, 0.5, 0.0};
  std::vector<glm::dvec3> p(20000);
  std::uniform_int_distribution<std::size_t> pick(0, pool.size() - 1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = pool[pick(rng)];
    if (i % 97 == 0) p[i] = {-0.0, 0.5, -0.0};  // pool[7] with negative zeros
    if (i % 331 == 0) p[i] = {std::nan(""), 0.0, 0.0};
  }
  std::vector<glm::dvec3> welded;
  const auto map = weld_positions(p, 0.0, welded);
  std::map<std::array<double, 3>, std::uint32_t> first;
  std::uint32_t clusters = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::uint32_t expect;
    if (std::isnan(p[i].x)) {
      expect = clusters++;
    } else {
      const std::array<double, 3> key = {p[i].x + 0.0, p[i].y + 0.0, p[i].z + 0.0};  // -0.0 + 0.0 = +0.0
      const auto [it, fresh] = first.emplace(key, clusters);
      if (fresh) ++clusters;
      expect = it->second;
    }
    ASSERT_EQ(map[i], expect) << "first differing vertex " << i;
  }
  EXPECT_EQ(welded.size(), clusters);
  EXPECT_LT(clusters, 1600u) << "the test should weld most points";
}

TEST(MeshWeld, ToleranceWeldMatchesBruteForceOnRandomPoints) {
  std::mt19937 rng(test::seed(7));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<glm::dvec3> p(2000);
  for (auto& x : p) x = {u(rng), u(rng), u(rng) * 0.01};
  const double tol = 0.01;
  std::vector<glm::dvec3> welded;
  const auto map = weld_positions(p, tol, welded);
  // Brute force of the same rule: clusters are the connected components of
  // "closer than tol" (all pairs), numbered by their first vertex.
  std::vector<std::uint32_t> component(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) component[i] = static_cast<std::uint32_t>(i);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        if (glm::length(p[i] - p[j]) <= tol && component[i] != component[j]) {
          component[i] = component[j] = std::min(component[i], component[j]);
          changed = true;
        }
  }
  std::vector<std::uint32_t> number(p.size(), UINT32_MAX);
  std::uint32_t clusters = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (number[component[i]] == UINT32_MAX) number[component[i]] = clusters++;
    ASSERT_EQ(map[i], number[component[i]]) << "first differing vertex " << i;
  }
  EXPECT_EQ(welded.size(), clusters);
  EXPECT_GT(p.size() - clusters, 100u) << "the test should weld a good share of the points";
}

// Tolerance welding is transitive and independent of vertex order: a chain
// of points each 0.6 tolerance from the next is one vertex in any order.
TEST(MeshWeld, ToleranceWeldingIsTransitiveAndOrderIndependent) {
  const double tolerance = 1e-3;
  std::vector<glm::dvec3> chain;
  for (int i = 0; i < 5; ++i) chain.push_back({0.6e-3 * i, 0.0, 0.0});
  chain.push_back({1.0, 0.0, 0.0});  // far away: its own vertex
  std::vector<std::size_t> order = {0, 1, 2, 3, 4, 5};
  std::mt19937 rng(test::seed(7));
  for (int trial = 0; trial < 20; ++trial) {
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<glm::dvec3> points;
    for (std::size_t i : order) points.push_back(chain[i]);
    std::vector<glm::dvec3> welded;
    const std::vector<std::uint32_t> map = weld_positions(points, tolerance, welded);
    ASSERT_EQ(welded.size(), 2u) << "trial " << trial;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const bool far = order[k] == 5;
      EXPECT_EQ(map[k] == map[std::find(order.begin(), order.end(), 5) - order.begin()], far)
          << "trial " << trial << " point " << order[k];
    }
    // Clusters are numbered by their first vertex, represented by it.
    EXPECT_EQ(map[0], 0u);
    EXPECT_EQ(welded[0], points[0]);
  }
}

TEST(MeshNormals, AngleWeightedNormalsOfATetrahedronAndAGrid) {
  const std::vector<glm::dvec3> n = angle_weighted_normals(tetrahedron());
  // Vertex 0 at the origin sees three right angles on the three coordinate planes.
  EXPECT_NEAR(glm::length(n[0] - glm::normalize(glm::dvec3(-1, -1, -1))), 0.0, 1e-12);
  for (const glm::dvec3& x : angle_weighted_normals(grid(4)))
    EXPECT_NEAR(glm::length(x - glm::dvec3(0, 0, 1)), 0.0, 1e-12);
  // Angle weighting is independent of how a flat fan is triangulated.
  Mesh fan;
  fan.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.1, 0}, {0, 1, 0}, {0, 0, 1}};
  fan.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {0, 3, 4}};
  Mesh coarse = fan;
  coarse.triangles = {{0, 1, 3}, {0, 4, 1}, {0, 3, 4}};
  EXPECT_NEAR(glm::length(angle_weighted_normals(fan)[0] - angle_weighted_normals(coarse)[0]), 0.0, 1e-12);
}

}  // namespace
}  // namespace meshwave
