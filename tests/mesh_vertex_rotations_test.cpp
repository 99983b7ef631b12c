// Per-vertex rotations between two placements of a mesh
// (host/mesh/vertex_rotations.h) against answers known another way: a rigid
// motion (with a uniform scale) gives its own rotation at every vertex, a
// mesh that did not move gives the identity, and a bent sheet gives the
// bend's local turn.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <vector>

#include "host/generate/generate.h"
#include "host/mesh/vertex_rotations.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

double matrix_distance(const glm::dmat3& a, const glm::dmat3& b) {
  double worst = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      const double e = std::abs(a[c][r] - b[c][r]);
      if (!(e <= worst)) worst = e;  // NaN sticks
    }
  return worst;
}

std::vector<glm::dmat3> rotations_of(const Mesh& mesh, const std::vector<glm::dvec3>& after) {
  std::vector<glm::dmat3> rotations(mesh.positions.size());
  vertex_rotations(rotations, mesh.triangles, mesh.positions, after);
  return rotations;
}

TEST(VertexRotations, AxisRotationTurnsTheBasisAsRodriguesSays) {
  const glm::dmat3 z = axis_rotation({0, 0, 1}, M_PI / 2);
  EXPECT_LE(glm::length(z * glm::dvec3(1, 0, 0) - glm::dvec3(0, 1, 0)), 1e-15);
  EXPECT_LE(glm::length(z * glm::dvec3(0, 1, 0) - glm::dvec3(-1, 0, 0)), 1e-15);
  const glm::dmat3 x = axis_rotation({1, 0, 0}, M_PI / 2);
  EXPECT_LE(glm::length(x * glm::dvec3(0, 1, 0) - glm::dvec3(0, 0, 1)), 1e-15);
}

TEST(VertexRotations, ARigidMotionGivesItsRotationAtEveryVertex) {
  const Mesh mesh = generate::bumpy_disc(12, 40, 5, test::seed(1));
  std::mt19937 rng(test::seed(2));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, M_PI);
  for (int trial = 0; trial < 4; ++trial) {
    const glm::dvec3 axis = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
    // Angles up to pi: the half turn of a normal (trial 3) is the hard case.
    const double turn = trial == 3 ? M_PI * (1 - 1e-9) : angle(rng);
    const glm::dmat3 q = axis_rotation(axis, turn);
    const glm::dvec3 shift(normal(rng), normal(rng), normal(rng));
    const double scale = 0.5 + trial * 0.5;
    std::vector<glm::dvec3> after(mesh.positions.size());
    for (std::size_t v = 0; v < after.size(); ++v) after[v] = scale * (q * mesh.positions[v]) + shift;
    const std::vector<glm::dmat3> rotations = rotations_of(mesh, after);
    double worst = 0;
    std::size_t at = 0;
    for (std::size_t v = 0; v < rotations.size(); ++v) {
      const double e = matrix_distance(rotations[v], q);
      if (!(e <= worst)) worst = e, at = v;
    }
    EXPECT_LE(worst, 1e-9) << "trial " << trial << " (angle " << turn << "): first worst vertex " << at;
  }
}

TEST(VertexRotations, AMeshThatDidNotMoveGivesTheIdentityExactly) {
  const Mesh mesh = generate::bumpy_disc(8, 24, 3, test::seed(3));
  for (const glm::dmat3& r : rotations_of(mesh, mesh.positions)) EXPECT_EQ(r, glm::dmat3(1.0));
}

// The unit sheet rolled about the y axis onto a cylinder of radius 1: the
// point at x turns by the angle x about y, so its neighbourhood's rotation is
// the turn by x about y, to the curvature over one cell (the cell is 1/32).
TEST(VertexRotations, ABentSheetTurnsEachVertexByTheBendsLocalAngle) {
  const Mesh sheet = generate::square_grid(33);
  std::vector<glm::dvec3> rolled(sheet.positions.size());
  for (std::size_t v = 0; v < rolled.size(); ++v) {
    const glm::dvec3& p = sheet.positions[v];
    rolled[v] = {std::sin(p.x), p.y, 1 - std::cos(p.x)};
  }
  const std::vector<glm::dmat3> rotations = rotations_of(sheet, rolled);
  double worst = 0;
  for (std::size_t v = 0; v < rolled.size(); ++v) {
    // Turning x towards z: about -y by the angle x.
    const glm::dmat3 expected = axis_rotation({0, -1, 0}, sheet.positions[v].x);
    worst = std::max(worst, matrix_distance(rotations[v], expected));
  }
  EXPECT_LE(worst, 2.0 / 32) << "the local turn of the bend";
  EXPECT_GT(matrix_distance(rotations.back(), glm::dmat3(1.0)), 0.5);
}

}  // namespace
}  // namespace meshwave
