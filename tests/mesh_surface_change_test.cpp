// The damage measures of host/mesh/surface_change.h against hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numbers>
#include <vector>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/mesh/surface_change.h"

namespace meshwave {
namespace {

// Two triangles of the unit square in z = 0 and one interior-free fan.
Mesh two_triangles() {
  return {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}};
}

TEST(SurfaceChange, TurnedAndFoldedFacesByHand) {
  const Mesh m = two_triangles();
  std::vector<glm::dvec3> after = m.positions;
  // Lift vertex 1 so that face 0 turns by atan(2 / 1) = 63.4 degrees: turned, not folded.
  after[1] = {1, 0, 2};
  SurfaceChange c = measure_surface_change(m, after);
  EXPECT_EQ(c.faces, 2u);
  EXPECT_EQ(c.turned, 1u);
  EXPECT_EQ(c.folded, 0u);
  EXPECT_DOUBLE_EQ(c.turned_share, 0.5);
  EXPECT_NEAR(c.max_move, 2.0, 1e-15);
  EXPECT_NEAR(c.rms_move, std::sqrt(4.0 / 4.0), 1e-15);
  // Move vertex 3 across the diagonal: face 1 flips (folded, and turned).
  after = m.positions;
  after[3] = {1.5, -0.5, 0};
  c = measure_surface_change(m, after);
  EXPECT_EQ(c.folded, 1u);
  EXPECT_EQ(c.turned, 1u);
  // A face that collapses counts as folded.
  after = m.positions;
  after[3] = {0.5, 0.5, 0};
  c = measure_surface_change(m, after);
  EXPECT_EQ(c.folded, 1u);
  EXPECT_THROW(measure_surface_change(m, std::vector<glm::dvec3>(3)), InputError);
}

TEST(SurfaceChange, RoughnessIsTheNormalLaplacianEnergyOfInteriorVertices) {
  // A 3 x 3 grid of the unit square (one interior vertex, 4) lifted by h at
  // the centre: its neighbours' mean is h below it along the normal.
  Mesh m = generate::square_grid(3);
  ASSERT_EQ(m.positions.size(), 9u);
  EXPECT_NEAR(roughness(m), 0.0, 1e-30);
  const double h = 0.1;
  m.positions[4].z += h;
  // The centre's neighbours are all at z = 0; the normal at the (symmetric)
  // peak is z; so (mean - v) . n = -h exactly, whatever the valence.
  EXPECT_NEAR(roughness(m), h * h, 1e-15);
  const Mesh flat = generate::square_grid(3);
  const SurfaceChange c = measure_surface_change(flat, m.positions);
  EXPECT_TRUE(std::isinf(c.roughness_ratio));
  const SurfaceChange back = measure_surface_change(m, flat.positions);
  EXPECT_NEAR(back.roughness_ratio, 0.0, 1e-12);
}

// The curvature energy is 4 x the integral of H^2: 16 pi on any sphere (H =
// 1 / r), whatever its radius and its meshing; 0 on a plane.
TEST(SurfaceChange, CurvatureEnergyOfASphereIsSixteenPi) {
  EXPECT_NEAR(curvature_energy(generate::square_grid(9), vertex_adjacency(generate::square_grid(9))), 0.0,
              1e-24);
  for (const double radius : {0.01, 1.0, 70.0})
    for (const uint32_t rings : {24u, 48u}) {
      Mesh sphere = generate::uv_sphere(rings, 2 * rings);
      for (glm::dvec3& p : sphere.positions) p *= radius;
      const double energy = curvature_energy(sphere, vertex_adjacency(sphere));
      EXPECT_NEAR(energy, 16 * std::numbers::pi, 0.02 * 16 * std::numbers::pi)
          << "radius " << radius << ", " << rings << " rings";
    }
}

// A mesh graded toward a crease: the roughness counts the bend times the
// squared edge length, so moving the bend onto coarser rows raises it; the
// curvature energy does not depend on the rows' widths. A rounded step of
// the same profile, sampled with fine rows at the crease and with uniform
// rows, has about the same curvature energy and very different roughness.
TEST(SurfaceChange, CurvatureEnergyDoesNotDependOnTheRowsWidths) {
  // A cylinder of radius 1 over a quarter turn, as a strip of rows along its
  // axis (length 1): x = sin(a), z = cos(a).
  auto strip = [](const std::vector<double>& angles) {
    Mesh m;
    const uint32_t along = 9;
    for (double a : angles)
      for (uint32_t i = 0; i < along; ++i)
        m.positions.push_back({std::sin(a), double(i) / (along - 1), std::cos(a)});
    for (uint32_t r = 0; r + 1 < angles.size(); ++r)
      for (uint32_t i = 0; i + 1 < along; ++i) {
        const uint32_t a = r * along + i, b = a + along;
        m.triangles.push_back({a, b, b + 1});
        m.triangles.push_back({a, b + 1, a + 1});
      }
    return m;
  };
  std::vector<double> uniform, graded;
  const int rows = 33;
  for (int r = 0; r < rows; ++r) {
    const double t = double(r) / (rows - 1);
    uniform.push_back(0.5 * std::numbers::pi * t);
    graded.push_back(0.5 * std::numbers::pi * t * t);  // fine rows at a = 0
  }
  const Mesh a = strip(uniform), b = strip(graded);
  const double ea = curvature_energy(a, vertex_adjacency(a)), eb = curvature_energy(b, vertex_adjacency(b));
  EXPECT_NEAR(eb / ea, 1.0, 0.1);
  EXPECT_GT(roughness(b) / roughness(a), 2.0) << roughness(b) / roughness(a);
  std::printf("uniform rows: roughness %.4g, curvature energy %.4g; graded: %.4g, %.4g\n", roughness(a), ea,
              roughness(b), eb);
}

}  // namespace
}  // namespace meshwave
