// Procedural test meshes (host/generate/generate.h): each is an oriented manifold disc,
// deterministic for a seed, with the shape its name promises.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/mesh/topology.h"

namespace meshwave {
namespace {

double min_angle_deg(const Mesh& m) {
  double best = 180.0;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 a = m.positions[t[k]], b = m.positions[t[(k + 1) % 3]],
                       c = m.positions[t[(k + 2) % 3]];
      const double cosv = glm::dot(glm::normalize(b - a), glm::normalize(c - a));
      best = std::min(best, std::acos(std::clamp(cosv, -1.0, 1.0)) * 180.0 / M_PI);
    }
  return best;
}

// Flat meshes: every triangle counter-clockwise seen from +z.
void expect_ccw_in_xy(const Mesh& m, const char* what) {
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::dvec3 a = m.positions[m.triangles[t].x], b = m.positions[m.triangles[t].y],
                     c = m.positions[m.triangles[t].z];
    ASSERT_GT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0.0) << what << " triangle " << t;
  }
}

TEST(Generate, EveryGeneratorGivesADisc) {
  const std::vector<std::pair<const char*, Mesh>> meshes = {
      {"square_grid", generate::square_grid(7)},
      {"spherical_cap", generate::spherical_cap(8, 40)},
      {"bump_disc", generate::bump_disc(8, 40)},
      {"thin_strip", generate::thin_strip(30, 3)},
      {"sliver_disc", generate::sliver_disc(8, 40, 10, 1)},
      {"corner_refined_square", generate::corner_refined_square(9)},
      {"bumpy_disc", generate::bumpy_disc(8, 40, 5, 2)},
  };
  for (const auto& [name, m] : meshes) {
    const TopologyReport r = topology(m);
    EXPECT_TRUE(r.is_disc) << name << ": " << describe(r);
    EXPECT_EQ(r.isolated_vertices, 0u) << name;
    EXPECT_EQ(r.degenerate_faces, 0u) << name;
  }
  expect_ccw_in_xy(generate::square_grid(7), "square_grid");
  expect_ccw_in_xy(generate::sliver_disc(8, 40, 10, 1), "sliver_disc");
  expect_ccw_in_xy(generate::corner_refined_square(9), "corner_refined_square");
  expect_ccw_in_xy(generate::bump_disc(8, 40), "bump_disc (projected)");
}

TEST(Generate, GridLayoutAndCounts) {
  const Mesh g = generate::square_grid(5);
  ASSERT_EQ(g.positions.size(), 25u);
  ASSERT_EQ(g.triangles.size(), 32u);
  EXPECT_EQ(g.positions[7], glm::dvec3(0.5, 0.25, 0.0));  // (i, j) = (2, 1)
  const Mesh s = generate::thin_strip(11, 3, 20.0);
  EXPECT_EQ(s.positions.back(), glm::dvec3(20.0, 1.0, 0.0));
  const Mesh r = generate::corner_refined_square(5, 2.0);
  EXPECT_DOUBLE_EQ(r.positions[1].x, 0.0625);  // (1/4)^2
}

TEST(Generate, ShapesAreWhatTheyClaim) {
  // Deep cap: all points on the unit sphere, reaching below the equator.
  const Mesh cap = generate::spherical_cap(10, 60, 0.75 * M_PI);
  double min_z = 1.0;
  for (const glm::dvec3& p : cap.positions) {
    ASSERT_NEAR(glm::length(p), 1.0, 1e-12);
    min_z = std::min(min_z, p.z);
  }
  EXPECT_NEAR(min_z, std::cos(0.75 * M_PI), 1e-12);
  // Tall bump: its apex at the given height, the rim flat.
  const Mesh bump = generate::bump_disc(10, 60, 3.0, 0.1);
  EXPECT_DOUBLE_EQ(bump.positions[0].z, 3.0);
  EXPECT_LT(bump.positions.back().z, 1e-12);
  // Sliver disc: angles far below a regular disc's.
  EXPECT_LT(min_angle_deg(generate::sliver_disc(10, 60, 20, 4)), 2.0);
  EXPECT_GT(min_angle_deg(generate::sliver_disc(10, 60, 0, 4)), 10.0);
}

TEST(Generate, SeededMeshesAreDeterministic) {
  EXPECT_EQ(generate::sliver_disc(8, 40, 10, 42).positions, generate::sliver_disc(8, 40, 10, 42).positions);
  EXPECT_NE(generate::sliver_disc(8, 40, 10, 42).positions, generate::sliver_disc(8, 40, 10, 43).positions);
  EXPECT_EQ(generate::bumpy_disc(8, 40, 4, 5).positions, generate::bumpy_disc(8, 40, 4, 5).positions);
  EXPECT_NE(generate::bumpy_disc(8, 40, 4, 5).positions, generate::bumpy_disc(8, 40, 4, 6).positions);
}

TEST(Generate, RejectsBadArguments) {
  EXPECT_THROW(generate::square_grid(1), InputError);
  EXPECT_THROW(generate::spherical_cap(4, 2), InputError);
  EXPECT_THROW(generate::spherical_cap(4, 20, 4.0), InputError);
  EXPECT_THROW(generate::bump_disc(0, 20), InputError);
  EXPECT_THROW(generate::thin_strip(1, 5), InputError);
  EXPECT_THROW(generate::corner_refined_square(5, 0.5), InputError);
}

}  // namespace
}  // namespace meshwave
