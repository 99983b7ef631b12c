// The AMG-preconditioned GMRES solver (host/param/amg.h): against UMFPACK on every generated
// disc kind through parameterize(), against Eigen's SparseLU on seeded random M-matrices,
// the fallback to UMFPACK when AMG is given too few iterations, and bad input.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/generate/generate.h"
#include "host/param/amg.h"
#include "host/param/parameterize.h"
#include "tests/param_test_checks.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave::param {
namespace {

struct Named {
  const char* name;
  Mesh mesh;
};

// A few thousand vertices of every kind the bench and the issue name.
std::vector<Named> discs() {
  return {
      {"grid", generate::square_grid(60)},
      {"bumpy_disc", generate::bumpy_disc(30, 190, 10, 3)},
      {"sliver_disc", generate::sliver_disc(30, 190, 60, 7)},
      {"spherical_cap", generate::spherical_cap(30, 190)},
      {"thin_strip", generate::thin_strip(400, 10, 40.0)},
      {"tall_bump", generate::bump_disc(30, 190, 2.0, 0.08)},
  };
}

// Largest uv distance between two maps, and the vertex where it is.
std::pair<double, size_t> max_uv_difference(const Parameterization& a, const Parameterization& b) {
  double worst = 0.0;
  size_t at = 0;
  for (size_t v = 0; v < a.uv.size(); ++v) {
    const double d = glm::length(a.uv[v] - b.uv[v]);
    if (d > worst) worst = d, at = v;
  }
  return {worst, at};
}

TEST(Amg, MatchesUmfpackOnEveryDiscKind) {
  for (const Named& d : discs()) {
    ParameterizeOptions amg, lu;
    amg.solver = Solver::amg;
    lu.solver = Solver::umfpack;
    const Parameterization pa = parameterize(d.mesh, amg), pl = parameterize(d.mesh, lu);
    test::expect_valid_square_map(d.mesh, pa, d.name);
    EXPECT_EQ(pa.solver, Solver::amg) << d.name << ": fell back to UMFPACK";
    EXPECT_FALSE(pa.solver_fell_back) << d.name;
    EXPECT_GT(pa.solver_iterations, 0) << d.name;
    EXPECT_LE(pa.solver_iterations, 30) << d.name;
    EXPECT_LE(pa.residual, 1e-12) << d.name;
    const auto [diff, at] = max_uv_difference(pa, pl);
    EXPECT_LE(diff, 1e-9) << d.name << ": first worst vertex " << at;
  }
}

// A disc large enough that its finest levels are smoothed in blocks on the host threads
// (kSmoothBlockRows in host/param/amg.cpp: levels of 65,536 rows or more) and that the Krylov
// vectors' sums run over many blocks: the same answer as UMFPACK, in as few iterations as
// plain Gauss-Seidel takes here (25, measured with the blocks switched off), and the same bits
// on one thread as on two.
TEST(Amg, BlockSmoothedLevelsMatchUmfpackAndDoNotDependOnThreads) {
  const Mesh mesh = generate::square_grid(380);  // 144,400 vertices, 142,884 interior
  ParameterizeOptions amg, lu;
  lu.solver = Solver::umfpack;
  set_host_threads(2);
  const Parameterization two = parameterize(mesh, amg);
  set_host_threads(1);
  const Parameterization one = parameterize(mesh, amg);
  set_host_threads(0);
  const Parameterization exact = parameterize(mesh, lu);
  test::expect_valid_square_map(mesh, two, "grid 380");
  EXPECT_EQ(two.solver, Solver::amg);
  EXPECT_LE(two.solver_iterations, 25);
  EXPECT_LE(two.residual, 1e-12);
  const auto [diff, at] = max_uv_difference(two, exact);
  EXPECT_LE(diff, 1e-9) << "first worst vertex " << at;
  size_t first = SIZE_MAX;
  for (size_t v = 0; v < one.uv.size() && first == SIZE_MAX; ++v)
    if (one.uv[v] != two.uv[v]) first = v;
  EXPECT_EQ(first, SIZE_MAX) << "one and two threads differ first at vertex " << first;
}

TEST(Amg, StretchAndUniformMatchUmfpack) {
  const Mesh mesh = generate::bumpy_disc(24, 150, 8, 5);
  for (Method method : {Method::stretch, Method::uniform}) {
    ParameterizeOptions amg, lu;
    amg.method = lu.method = method;
    amg.solver = Solver::amg;
    lu.solver = Solver::umfpack;
    const Parameterization pa = parameterize(mesh, amg), pl = parameterize(mesh, lu);
    EXPECT_EQ(pa.solver, Solver::amg) << to_string(method);
    EXPECT_EQ(pa.stretch_rounds, pl.stretch_rounds) << to_string(method);
    const auto [diff, at] = max_uv_difference(pa, pl);
    EXPECT_LE(diff, 1e-9) << to_string(method) << ": vertex " << at;
  }
}

TEST(Amg, TooFewIterationsFallsBackToUmfpack) {
  const Mesh mesh = generate::sliver_disc(30, 190, 60, 7);
  ParameterizeOptions amg, lu;
  amg.solver = Solver::amg;
  amg.amg.max_iterations = 1;
  lu.solver = Solver::umfpack;
  const Parameterization pa = parameterize(mesh, amg), pl = parameterize(mesh, lu);
  EXPECT_TRUE(pa.solver_fell_back);
  EXPECT_EQ(pa.solver, Solver::umfpack);
  EXPECT_EQ(pa.solver_iterations, 1);
  EXPECT_LE(pa.residual, 1e-12);
  EXPECT_LE(max_uv_difference(pa, pl).first, 1e-12);
}

TEST(Amg, CotangentAnswersAsUmfpackDoes) {
  // Cotangent rows need not be diagonally dominant; whether AMG converges or falls back,
  // the answer is UMFPACK's.
  const Mesh mesh = generate::sliver_disc(20, 120, 40, 3);
  ParameterizeOptions amg, lu;
  amg.method = lu.method = Method::cotangent;
  amg.solver = Solver::amg;
  lu.solver = Solver::umfpack;
  const Parameterization pa = parameterize(mesh, amg), pl = parameterize(mesh, lu);
  EXPECT_LE(pa.residual, 1e-12);
  EXPECT_LE(max_uv_difference(pa, pl).first, 1e-9);
}

// A seeded random non-symmetric M-matrix on an n x n grid graph (8 neighbours, some
// connections 1000x weaker than others: anisotropy), rows strictly dominant where a random
// draw says so, with two random right-hand sides.
struct RandomSystem {
  int n = 0;
  std::vector<int> row_start, column;
  std::vector<double> value, b_u, b_v;
};

RandomSystem random_m_matrix(int side, uint64_t seed) {
  uint64_t state = seed;
  auto uniform = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  RandomSystem s;
  s.n = side * side;
  s.row_start.push_back(0);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x;
      double diagonal = uniform() < 0.1 ? uniform() : 0.0;  // extra dominance on some rows
      const size_t diagonal_at = s.value.size();
      s.column.push_back(i), s.value.push_back(0.0);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy) continue;
          const int xx = x + dx, yy = y + dy;
          const double w = (dy == 0 ? 1.0 : 1e-3) * (0.5 + uniform());
          diagonal += w;  // off-grid neighbours act as Dirichlet boundary
          if (xx < 0 || yy < 0 || xx >= side || yy >= side) continue;
          s.column.push_back(yy * side + xx), s.value.push_back(-w);
        }
      s.value[diagonal_at] = diagonal;
      s.row_start.push_back(int(s.value.size()));
      s.b_u.push_back(uniform() - 0.5);
      s.b_v.push_back(uniform());
    }
  return s;
}

TEST(Amg, SolvesSeededRandomMMatricesAsSparseLuDoes) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    const RandomSystem s = random_m_matrix(50, test::seed(seed));
    const CsrMatrixView a{s.n, s.row_start, s.column, s.value};
    std::vector<double> xu(s.n, 0.0), xv(s.n, 0.0);
    const AmgReport report = amg_solve(xu, xv, a, s.b_u, s.b_v);
    EXPECT_TRUE(report.converged) << "seed " << seed << ": residual " << report.residual;
    EXPECT_LE(report.residual, 1e-14) << "seed " << seed;
    EXPECT_GE(report.levels, 2) << "seed " << seed;
    // Reference: Eigen SparseLU.
    Eigen::SparseMatrix<double, Eigen::RowMajor> rows(s.n, s.n);
    std::vector<Eigen::Triplet<double>> triplets;
    for (int i = 0; i < s.n; ++i)
      for (int e = s.row_start[i]; e < s.row_start[i + 1]; ++e)
        triplets.emplace_back(i, s.column[e], s.value[e]);
    rows.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SparseMatrix<double> cols = rows;
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(cols);
    ASSERT_EQ(lu.info(), Eigen::Success);
    const Eigen::VectorXd ru = lu.solve(Eigen::Map<const Eigen::VectorXd>(s.b_u.data(), s.n));
    const Eigen::VectorXd rv = lu.solve(Eigen::Map<const Eigen::VectorXd>(s.b_v.data(), s.n));
    // Both right-hand sides at once, as (u, v) pairs.
    std::vector<glm::dvec2> amg(s.n), reference(s.n);
    for (int i = 0; i < s.n; ++i) amg[i] = {xu[i], xv[i]}, reference[i] = {ru[i], rv[i]};
    const test::Comparison d = test::compare(reference, amg, 1e-9);
    EXPECT_TRUE(d.ok()) << "seed " << seed << ": " << d.describe();
    EXPECT_LE(d.mean_error, 1e-11) << "seed " << seed << ": " << d.describe();
  }
}

TEST(Amg, UnsortedRowsSolveAsSortedOnes) {
  RandomSystem s = random_m_matrix(40, test::seed(6));
  const CsrMatrixView sorted{s.n, s.row_start, s.column, s.value};
  std::vector<double> xu(s.n, 0.0), xv(s.n, 0.0);
  ASSERT_TRUE(amg_solve(xu, xv, sorted, s.b_u, s.b_v).converged);
  // Rows reversed (the diagonal last): the hierarchy works on a sorted copy.
  for (int i = 0; i < s.n; ++i) {
    std::reverse(s.column.begin() + s.row_start[i], s.column.begin() + s.row_start[i + 1]);
    std::reverse(s.value.begin() + s.row_start[i], s.value.begin() + s.row_start[i + 1]);
  }
  const CsrMatrixView reversed{s.n, s.row_start, s.column, s.value};
  std::vector<double> yu(s.n, 0.0), yv(s.n, 0.0);
  const AmgReport report = amg_solve(yu, yv, reversed, s.b_u, s.b_v);
  EXPECT_TRUE(report.converged) << report.residual;
  double worst = 0.0;
  int first_bad = -1;
  for (int i = 0; i < s.n; ++i) {
    const double e = std::max(std::abs(xu[i] - yu[i]), std::abs(xv[i] - yv[i]));
    if (e > 1e-10 && first_bad < 0) first_bad = i;
    worst = std::max(worst, e);
  }
  EXPECT_LE(worst, 1e-10) << "first index over 1e-10: " << first_bad;
}

TEST(Amg, NoStrongConnectionStillCoarsensAndReportsHonestly) {
  // A threshold no connection passes: aggregation retries with every connection strong, which
  // ignores this matrix's 1000:1 anisotropy, so it may not converge; what it reports must be
  // true either way.
  const RandomSystem s = random_m_matrix(40, test::seed(8));
  const CsrMatrixView a{s.n, s.row_start, s.column, s.value};
  AmgOptions options;
  options.strength_threshold = 1e9;
  std::vector<double> xu(s.n, 0.0), xv(s.n, 0.0);
  const AmgReport report = amg_solve(xu, xv, a, s.b_u, s.b_v, options);
  EXPECT_GE(report.levels, 2);
  EXPECT_TRUE(report.failure.empty()) << report.failure;
  double res = 0.0, a_norm = 0.0, x_norm = 0.0, b_norm = 0.0;
  for (int i = 0; i < s.n; ++i) {
    double ru = s.b_u[i], rv = s.b_v[i], row = 0.0;
    for (int e = s.row_start[i]; e < s.row_start[i + 1]; ++e) {
      ru -= s.value[e] * xu[s.column[e]];
      rv -= s.value[e] * xv[s.column[e]];
      row += std::abs(s.value[e]);
    }
    res = std::max({res, std::abs(ru), std::abs(rv)});
    a_norm = std::max(a_norm, row);
    x_norm = std::max({x_norm, std::abs(xu[i]), std::abs(xv[i])});
    b_norm = std::max({b_norm, std::abs(s.b_u[i]), std::abs(s.b_v[i])});
  }
  const double recomputed = res / (a_norm * x_norm + b_norm);
  EXPECT_NEAR(recomputed, report.residual, 1e-3 * report.residual + 1e-17);
  if (report.converged) {
    EXPECT_LE(report.residual, options.tolerance);
  }
}

TEST(Amg, InitialGuessIsUsed) {
  const RandomSystem s = random_m_matrix(40, test::seed(9));
  const CsrMatrixView a{s.n, s.row_start, s.column, s.value};
  std::vector<double> xu(s.n, 0.0), xv(s.n, 0.0);
  const AmgReport first = amg_solve(xu, xv, a, s.b_u, s.b_v);
  ASSERT_TRUE(first.converged);
  const AmgReport again = amg_solve(xu, xv, a, s.b_u, s.b_v);  // from the answer: nothing to do
  EXPECT_TRUE(again.converged);
  EXPECT_EQ(again.iterations, 0);
}

TEST(Amg, ReportsNotConvergedWhenOutOfIterations) {
  const RandomSystem s = random_m_matrix(40, test::seed(4));
  const CsrMatrixView a{s.n, s.row_start, s.column, s.value};
  std::vector<double> xu(s.n, 0.0), xv(s.n, 0.0);
  AmgOptions options;
  options.max_iterations = 2;
  const AmgReport report = amg_solve(xu, xv, a, s.b_u, s.b_v, options);
  EXPECT_FALSE(report.converged);
  EXPECT_EQ(report.iterations, 2);
  EXPECT_GT(report.residual, options.tolerance);
}

TEST(Amg, RejectsBadInput) {
  const RandomSystem s = random_m_matrix(10, test::seed(1));
  const CsrMatrixView a{s.n, s.row_start, s.column, s.value};
  std::vector<double> xu(s.n, 0.0), xv(s.n, 0.0), short_x(s.n - 1, 0.0);
  EXPECT_THROW(amg_solve(short_x, xv, a, s.b_u, s.b_v), InputError);
  std::vector<double> value = s.value;
  value[s.row_start[7]] = 0.0;  // row 7's diagonal (stored first in each row)
  const CsrMatrixView zero_diagonal{s.n, s.row_start, s.column, value};
  try {
    amg_solve(xu, xv, zero_diagonal, s.b_u, s.b_v);
    FAIL() << "a zero diagonal was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 7"), std::string::npos) << e.what();
  }
  std::vector<int> column = s.column;
  column[3] = s.n;  // out of range
  const CsrMatrixView bad_column{s.n, s.row_start, column, s.value};
  EXPECT_THROW(amg_solve(xu, xv, bad_column, s.b_u, s.b_v), InputError);
  AmgOptions no_restart;
  no_restart.restart = 0;
  EXPECT_THROW(amg_solve(xu, xv, a, s.b_u, s.b_v, no_restart), InputError);
}

}  // namespace
}  // namespace meshwave::param
