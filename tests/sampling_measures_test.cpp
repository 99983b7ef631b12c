// The measures of a sampling grid (host/sampling/measures.h) against answers
// worked out by hand on 2 x 2 and 3 x 3 grids: every quality threshold of the
// sampling, the flow and the real-data tests rests on them.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "host/sampling/measures.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

// A 3 x 3 planar grid with columns at x = 0, 1, 3 and rows at y = 0, 1, 2:
// quads of area 1, 2 (bottom row) and 1, 2 (top row).
std::vector<glm::dvec3> uneven_grid() {
  const double xs[3] = {0, 1, 3}, ys[3] = {0, 1, 2};
  std::vector<glm::dvec3> v;
  for (double y : ys)
    for (double x : xs) v.push_back({x, y, 0});
  return v;
}

// Hand computation for uneven_grid(): total area 6 over 4 quads, so the
// density is quads / (their area) x 1.5: 1.5 in the left column (quads of
// area 1), 1 in the middle (areas 1 + 2 per row), 0.75 on the right (area 2).
// Mean 9.75 / 9; |D - mean| sums to 3 (5/12 + 1/12 + 4/12) = 2.5, so the
// uniformity is (2.5 / 9) / (9.75 / 9) = 10 / 39.
TEST(SamplingMeasures, UniformityOfAnUnevenGridIsTheHandComputedValue) {
  const std::vector<glm::dvec3> v = uneven_grid();
  const std::vector<double> d = quad_density(v, 3);
  const double expected_density[9] = {1.5, 1, 0.75, 1.5, 1, 0.75, 1.5, 1, 0.75};
  ASSERT_EQ(d.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(d[i], expected_density[i], 1e-12) << "sample " << i;
  EXPECT_NEAR(uniformity(v, 3), 10.0 / 39.0, 1e-12);
  const double areas[4] = {1, 2, 1, 2};
  EXPECT_NEAR(uniformity_of_areas(areas, 3), 10.0 / 39.0, 1e-12);
  // Scale, rotation and translation in 3D change nothing (the density is relative).
  std::vector<glm::dvec3> moved = v;
  for (auto& p : moved) p = glm::dvec3(7 + 2.5 * p.y, -3.0, 1 + 2.5 * p.x);
  EXPECT_NEAR(uniformity(moved, 3), 10.0 / 39.0, 1e-12);
}

TEST(SamplingMeasures, UniformGridsHaveUniformityZero) {
  // 2 x 2: one quad; 3 x 3: four unit quads; a tent (centre lifted) has four equal chord quads.
  const std::vector<glm::dvec3> one = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {2, 3, 1}};
  EXPECT_NEAR(uniformity(one, 2), 0.0, 1e-15);
  std::vector<glm::dvec3> tent;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) tent.push_back({x, y, x == 1 && y == 1 ? 0.7 : 0.0});
  EXPECT_NEAR(uniformity(tent, 3), 0.0, 1e-15);
  // Lifting a corner instead makes one chord quad larger: quad (0,0) spans
  // diagonals (1,1,-h) and (-1,1,0), area 0.5 sqrt(4 + 2 h^2); the others 1.
  std::vector<glm::dvec3> corner = tent;
  corner[4].z = 0;
  const double h = 2.0;
  corner[0].z = h;
  const double a = 0.5 * std::sqrt(4 + 2 * h * h);  // sqrt(3) for h = 2
  const double areas[4] = {a, 1, 1, 1};
  const double scale = (a + 3) / 4;
  // Densities by hand: corner 1/a, the two edge samples next to it 2/(a+1),
  // the centre 4/(a+3), the rest 1 (edge samples 2/2, far corners 1/1), all x scale.
  const double d[9] = {1 / a, 2 / (a + 1), 1, 2 / (a + 1), 4 / (a + 3), 1, 1, 1, 1};
  double mean = 0, spread = 0;
  for (double x : d) mean += x * scale / 9;
  for (double x : d) spread += std::abs(x * scale - mean) / 9;
  EXPECT_NEAR(uniformity(corner, 3), spread / mean, 1e-12);
  EXPECT_NEAR(uniformity_of_areas(areas, 3), spread / mean, 1e-12);
  EXPECT_GT(spread / mean, 0.05);  // the case is not a near-zero one
}

// uneven_grid()'s 12 axis edges: nine of length 1, three of length 2: mean
// 15/12, mean square 21/12, so std / mean = sqrt(0.1875) / 1.25 = sqrt(3) / 5.
TEST(SamplingMeasures, EdgeCvOfAnUnevenGridIsTheHandComputedValue) {
  EXPECT_NEAR(edge_cv(uneven_grid(), 3), std::sqrt(3.0) / 5.0, 1e-12);
  std::vector<glm::dvec3> square;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) square.push_back({0.5 * x, 0.5 * y, 0});
  EXPECT_NEAR(edge_cv(square, 3), 0.0, 1e-12);
}

TEST(SamplingMeasures, FoldedCellsCountsEveryTriangleWithoutPositiveArea) {
  std::vector<glm::dvec2> uv = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  EXPECT_EQ(folded_cells(uv, 2), 0u);
  std::swap(uv[2], uv[3]);  // (a, c, d) turns clockwise, (a, b, c) stays counter-clockwise
  EXPECT_EQ(folded_cells(uv, 2), 1u);
  // Grid triangles are (a, b, c) = (0, 1, 3) and (a, c, d) = (0, 3, 2).
  // Sample 3 at (0.5, 0.5): both keep a positive area.
  uv = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0.5}};
  EXPECT_EQ(folded_cells(uv, 2), 0u);
  // c = (2, 2), d = (1, 1): (a, b, c) stays positive, (a, c, d) has area 0, which counts as folded.
  uv = {{0, 0}, {1, 0}, {1, 1}, {2, 2}};
  EXPECT_EQ(folded_cells(uv, 2), 1u);
}

// A flat unit square of two triangles as the surface, and a 2 x 2 grid on
// its corners: the grid reproduces it (fidelity 0) until a grid position is
// moved. Lifting sample 1 by h: M's four vertices, located in R, are off by
// (0, h, 0, 0); the centroids of R's triangles (0, 1, 3) and (0, 3, 2) by h/3
// and 0. Relative to M's diagonal sqrt(2): max h / sqrt(2), RMS
// sqrt((h^2 + h^2 / 9) / 6) / sqrt(2).
TEST(SamplingMeasures, FidelityOfALiftedSampleIsTheHandComputedValue) {
  SampledSurface surface;
  surface.uv = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  for (const auto& u : surface.uv) surface.positions.push_back({u.x, u.y, 0});
  surface.triangles = {{0, 1, 3}, {0, 3, 2}};
  SamplingGrid grid;
  grid.resolution = 2;
  grid.mode = SamplingMode::regular;
  grid.uv = surface.uv;
  grid.positions = surface.positions;
  grid.locations = {Location{0, 1, 0, 0}, Location{0, 0, 1, 0}, Location{1, 0, 0, 1}, Location{0, 0, 0, 1}};
  SamplingMeasures m = measure(surface, grid, true);
  EXPECT_NEAR(m.fidelity_max, 0.0, 1e-7);
  EXPECT_NEAR(m.fidelity_rms, 0.0, 1e-7);
  EXPECT_NEAR(m.uniformity, 0.0, 1e-12);
  EXPECT_EQ(m.folded_cells, 0u);
  const double h = 0.3, diagonal = std::sqrt(2.0);
  grid.positions[1].z = h;
  m = measure(surface, grid, true);
  EXPECT_NEAR(m.fidelity_max, h / diagonal, 1e-6);
  EXPECT_NEAR(m.fidelity_rms, std::sqrt((h * h + h * h / 9) / 6) / diagonal, 1e-6);
  // Moving every sample by the same t gives t / diagonal everywhere.
  grid.positions = surface.positions;
  for (auto& p : grid.positions) p += glm::dvec3(0, 0.1, 0.2);
  m = measure(surface, grid, true);
  const double t = std::sqrt(0.05);
  EXPECT_NEAR(m.fidelity_max, t / diagonal, 1e-6);
  EXPECT_NEAR(m.fidelity_rms, t / diagonal, 1e-6);
}

}  // namespace
}  // namespace meshwave::sampling
