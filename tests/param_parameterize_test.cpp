// Parameterization onto the square (host/param/parameterize.h) on generated discs:
// bijectivity (no flipped uv triangle), uv area 1, corners and boundary on the square,
// the identity on a flat grid, solver agreement, ears, stretch, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/param/parameterize.h"
#include "tests/param_test_checks.h"

namespace meshwave::param {
namespace {

using test::expect_valid_square_map;

struct Named {
  const char* name;
  Mesh mesh;
};

std::vector<Named> generated_discs() {
  return {
      {"square_grid", generate::square_grid(21)},
      {"deep_cap", generate::spherical_cap(20, 120)},
      {"tall_bump", generate::bump_disc(24, 140, 2.0, 0.08)},
      {"thin_strip", generate::thin_strip(200, 6, 40.0)},
      {"sliver_disc", generate::sliver_disc(16, 96, 40, 7)},
      {"corner_refined", generate::corner_refined_square(30, 4.0)},
      {"bumpy_disc", generate::bumpy_disc(20, 120, 8, 11)},
  };
}

TEST(Parameterize, GridMeanValueIsIdentity) {
  const uint32_t n = 17;
  const Mesh grid = generate::square_grid(n);
  const Parameterization p = parameterize(grid);
  expect_valid_square_map(grid, p, "grid");
  EXPECT_EQ(p.corners, (std::array<uint32_t, 4>{0, n - 1, n * n - 1, n * (n - 1)}));
  double worst = 0.0;
  size_t worst_v = 0;
  for (size_t v = 0; v < grid.positions.size(); ++v) {
    const double e = glm::length(p.uv[v] - glm::dvec2(grid.positions[v]));
    if (e > worst) worst = e, worst_v = v;
  }
  EXPECT_LT(worst, 1e-9) << "vertex " << worst_v;
}

TEST(Parameterize, GeneratedDiscsAllMethodsAreValid) {
  for (const Named& d : generated_discs()) {
    for (Method m : {Method::mean_value, Method::uniform}) {
      ParameterizeOptions o;
      o.method = m;
      expect_valid_square_map(d.mesh, parameterize(d.mesh, o), std::string(d.name) + "/" + to_string(m));
    }
  }
}

TEST(Parameterize, CotangentFlipsAreCountedNotHidden) {
  // Cotangent weights are negative across the slivers' obtuse angles; whatever it gives,
  // the reported count must be the true one.
  for (const Named& d : generated_discs()) {
    ParameterizeOptions o;
    o.method = Method::cotangent;
    const Parameterization p = parameterize(d.mesh, o);
    int flipped = 0;
    for (const glm::uvec3& t : d.mesh.triangles) flipped += signed_uv_area(p.uv, t) > 0.0 ? 0 : 1;
    EXPECT_EQ(p.flipped, flipped) << d.name;
  }
}

TEST(Parameterize, UmfpackAndSparseLuAgree) {
  const Mesh mesh = generate::bumpy_disc(30, 180, 10, 3);
  ParameterizeOptions a, b;
  a.solver = Solver::umfpack;  // the default is AMG (tests/param_amg_test.cpp)
  b.solver = Solver::eigen_sparse_lu;
  const Parameterization pa = parameterize(mesh, a), pb = parameterize(mesh, b);
  double worst = 0.0;
  for (size_t v = 0; v < pa.uv.size(); ++v) worst = std::max(worst, glm::length(pa.uv[v] - pb.uv[v]));
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(pb.residual, 1e-12);
}

// UMFPACK's two orderings (AMD, METIS nested dissection) and Eigen's SparseLU give the same
// map on every generated disc kind, for every weighting (stretch re-solves with a kept
// symbolic analysis; cotangent rows are not diagonally dominant).
TEST(Parameterize, OrderingsAndSolversAgree) {
  for (const Named& d : generated_discs()) {
    for (Method method : {Method::mean_value, Method::cotangent, Method::stretch}) {
      ParameterizeOptions amd, nd, lu;
      amd.method = nd.method = lu.method = method;
      amd.solver = nd.solver = Solver::umfpack;
      amd.ordering = Ordering::amd;
      nd.ordering = Ordering::nested_dissection;
      lu.solver = Solver::eigen_sparse_lu;
      const Parameterization pa = parameterize(d.mesh, amd), pn = parameterize(d.mesh, nd),
                             pl = parameterize(d.mesh, lu);
      double worst = 0.0;
      size_t worst_v = 0;
      for (size_t v = 0; v < pa.uv.size(); ++v) {
        const double e = std::max(glm::length(pa.uv[v] - pn.uv[v]), glm::length(pa.uv[v] - pl.uv[v]));
        if (e > worst) worst = e, worst_v = v;
      }
      const std::string what = std::string(d.name) + "/" + to_string(method);
      EXPECT_LT(worst, 1e-11) << what << ": vertex " << worst_v;
      EXPECT_LT(pa.residual, 1e-12) << what;
      EXPECT_LT(pn.residual, 1e-12) << what;
      EXPECT_EQ(pa.flipped, pn.flipped) << what;
      EXPECT_NEAR(pa.stretch_l2, pn.stretch_l2, 1e-9 * pa.stretch_l2) << what;
    }
  }
}

TEST(Parameterize, GivenCornersRotateTheMap) {
  const uint32_t n = 9;
  const Mesh grid = generate::square_grid(n);
  ParameterizeOptions o;
  o.corners = std::array<uint32_t, 4>{n - 1, n * n - 1, n * (n - 1), 0};
  const Parameterization p = parameterize(grid, o);
  expect_valid_square_map(grid, p, "rotated grid");
  // (x, y) -> (y, 1 - x): a quarter turn.
  for (size_t v = 0; v < grid.positions.size(); ++v) {
    ASSERT_NEAR(p.uv[v].x, grid.positions[v].y, 1e-9) << v;
    ASSERT_NEAR(p.uv[v].y, 1.0 - grid.positions[v].x, 1e-9) << v;
  }
}

// A grid with one ear glued under its bottom side, away from the corners: the ear's two
// base vertices are joined by an interior edge and would fall on one side of the square.
Mesh grid_with_ear(uint32_t n, uint32_t at) {
  Mesh m = generate::square_grid(n);
  const uint32_t tip = uint32_t(m.positions.size());
  m.positions.push_back({(at + 0.5) / (n - 1), -0.3 / (n - 1), 0.0});
  m.triangles.push_back({at, tip, at + 1});
  return m;
}

TEST(Parameterize, EarTipBecomesACorner) {
  const Mesh m = grid_with_ear(12, 5);
  const Parameterization p = parameterize(m);
  expect_valid_square_map(m, p, "ear");
  EXPECT_GE(p.corners_moved, 1);
  EXPECT_NE(std::find(p.corners.begin(), p.corners.end(), uint32_t(m.positions.size() - 1)), p.corners.end())
      << "the ear's tip should be a corner";
}

TEST(Parameterize, GivenCornersLeavingAnEarAreRejected) {
  const uint32_t n = 12;
  const Mesh m = grid_with_ear(n, 5);
  ParameterizeOptions o;
  o.corners = std::array<uint32_t, 4>{0, n - 1, n * n - 1, n * (n - 1)};
  try {
    parameterize(m, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(5, 6)"), std::string::npos) << e.what();
  }
}

TEST(Parameterize, StretchDoesNotIncreaseL2Stretch) {
  for (const Mesh& mesh : {generate::spherical_cap(16, 96), generate::bump_disc(20, 120, 1.0, 0.15)}) {
    ParameterizeOptions o;
    o.method = Method::stretch;
    const Parameterization p = parameterize(mesh, o);
    expect_valid_square_map(mesh, p, "stretch");
    EXPECT_GE(p.stretch_rounds, 1);
    EXPECT_LT(p.stretch_l2, p.stretch_l2_initial);
    EXPECT_NEAR(p.stretch_l2, sander_l2_stretch(mesh, p.uv), 1e-12);
    EXPECT_GE(p.stretch_l2, 1.0 - 1e-12);  // 1 is the lower bound
  }
}

TEST(Parameterize, SanderStretchOfAnIsometryIsOne) {
  const Mesh grid = generate::square_grid(5);
  std::vector<glm::dvec2> uv;
  for (const glm::dvec3& p : grid.positions) uv.push_back({p.x, p.y});
  EXPECT_NEAR(sander_l2_stretch(grid, uv), 1.0, 1e-12);
}

template <class E>
std::string error_of(const Mesh& mesh, const ParameterizeOptions& o = {}) {
  try {
    parameterize(mesh, o);
  } catch (const E& e) {
    return e.what();
  }
  return "no error";
}

TEST(Parameterize, RejectsNonDiscs) {
  // Two separate grids: 2 components, 2 boundary loops.
  Mesh two = generate::square_grid(3);
  const Mesh other = generate::square_grid(3);
  const uint32_t off = uint32_t(two.positions.size());
  for (glm::dvec3 p : other.positions) two.positions.push_back(p + glm::dvec3(2, 0, 0));
  for (glm::uvec3 t : other.triangles) two.triangles.push_back(t + glm::uvec3(off));
  EXPECT_NE(error_of<TopologyError>(two).find("component"), std::string::npos)
      << error_of<TopologyError>(two);
  // A closed tetrahedron: no boundary.
  const Mesh tet{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
  EXPECT_NE(error_of<TopologyError>(tet), "no error");
  // A single triangle: 3 boundary vertices.
  const Mesh tri{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  EXPECT_NE(error_of<TopologyError>(tri).find("at least 4"), std::string::npos)
      << error_of<TopologyError>(tri);
  // An isolated vertex.
  Mesh isolated = generate::square_grid(3);
  isolated.positions.push_back({5, 5, 5});
  EXPECT_NE(error_of<TopologyError>(isolated), "no error");
}

TEST(Parameterize, RejectsBadCorners) {
  const uint32_t n = 5;
  const Mesh grid = generate::square_grid(n);
  ParameterizeOptions o;
  o.corners = std::array<uint32_t, 4>{0, n - 1, 12 /* interior */, n * (n - 1)};
  EXPECT_NE(error_of<InputError>(grid, o).find("not on the boundary"), std::string::npos);
  o.corners = std::array<uint32_t, 4>{0, n * n - 1, n - 1, n * (n - 1)};
  EXPECT_NE(error_of<InputError>(grid, o).find("out of order"), std::string::npos);
  o.corners = std::array<uint32_t, 4>{0, n - 1, n * n - 1, 999};
  EXPECT_NE(error_of<InputError>(grid, o).find("has 25 vertices"), std::string::npos);
  o.corners = std::array<uint32_t, 4>{0, 0, n * n - 1, n * (n - 1)};
  EXPECT_NE(error_of<InputError>(grid, o).find("out of order"), std::string::npos);
}

}  // namespace
}  // namespace meshwave::param
