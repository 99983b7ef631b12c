// The damage measures of host/mesh/surface_change.h against hand-computed answers.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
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

}  // namespace
}  // namespace meshwave
