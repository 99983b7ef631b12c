#include "host/param/parameterize.h"

#include <metis.h>
#include <umfpack.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/mesh/topology.h"
#include "host/param/amg.h"
#include "host/param/huge_pages.h"

namespace meshwave::param {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using memory::HugeVector;

double angle_half_tan(const glm::dvec3& e1, const glm::dvec3& e2) {
  // tan(theta/2) = |e1 x e2| / (|e1||e2| + e1.e2), stable for every angle in (0, pi).
  const double s = glm::length(glm::cross(e1, e2));
  const double c = glm::length(e1) * glm::length(e2) + glm::dot(e1, e2);
  return c > 0.0 ? s / c : std::numeric_limits<double>::infinity();
}

double cotangent(const glm::dvec3& e1, const glm::dvec3& e2) {
  const double s = glm::length(glm::cross(e1, e2));
  return s > 0.0 ? glm::dot(e1, e2) / s : 0.0;
}

// Row i of the Tutte system for every interior vertex i, in compressed-row form over all
// vertices: the neighbours j of i (ascending, each once) and the accumulated weights w_ij.
// Boundary vertices have empty rows (their uv is fixed).
struct TutteRows {
  HugeVector<uint32_t> offset;     // n + 1 row starts into neighbour/weight
  HugeVector<uint32_t> neighbour;  // j
  HugeVector<double> weight;       // w_ij
};

// Accumulates the per-triangle-corner weights w_ij (row i of the Tutte system) into rows:
// a counting sort by row, then each row's entries sorted by neighbour and duplicates (an
// interior edge is seen from both of its triangles) summed. O(F) apart from the small
// per-row sorts; no triplet list and no global sort.
TutteRows mean_value_rows(const Mesh& mesh, const std::vector<uint8_t>& on_boundary);

TutteRows tutte_rows(const Mesh& mesh, Method method, const std::vector<uint8_t>& on_boundary) {
  if (method == Method::mean_value || method == Method::stretch) return mean_value_rows(mesh, on_boundary);
  const uint32_t n = uint32_t(mesh.positions.size());
  // Pass 1: entries per row (with duplicates): two per triangle corner.
  HugeVector<uint32_t> start(n + 1, 0);
  for (const glm::uvec3& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      if (method == Method::cotangent) {
        ++start[tri[k] + 1];
        ++start[tri[(k + 1) % 3] + 1];
      } else {
        start[tri[k] + 1] += 2;
      }
    }
  for (uint32_t v = 0; v < n; ++v) {
    if (on_boundary[v]) start[v + 1] = 0;
    start[v + 1] += start[v];
  }
  // Pass 2: scatter each corner's weights into their rows (triangle order within a row).
  HugeVector<uint32_t> cursor(start.begin(), start.end() - 1);
  HugeVector<std::pair<uint32_t, double>> entries(start[n]);
  auto emit = [&](uint32_t row, uint32_t neighbour, double w) {
    if (!on_boundary[row]) entries[cursor[row]++] = {neighbour, w};
  };
  for (uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = tri[k], j = tri[(k + 1) % 3], l = tri[(k + 2) % 3];
      switch (method) {
        case Method::uniform:
          // Each undirected interior edge is seen from two triangles: 0.5 each.
          emit(i, j, 0.5);
          emit(i, l, 0.5);
          break;
        case Method::cotangent: {
          // The angle at l is opposite edge (i, j): contributes to w_ij and w_ji.
          if (on_boundary[i] && on_boundary[j]) break;
          const glm::dvec3 xl = mesh.positions[l];
          const double c = 0.5 * cotangent(mesh.positions[i] - xl, mesh.positions[j] - xl);
          emit(i, j, c);
          emit(j, i, c);
          break;
        }
        case Method::mean_value:
        case Method::stretch: {
          // tan(angle at i / 2) contributes to w_ij and w_il, each divided by the edge length.
          const glm::dvec3 xi = mesh.positions[i];
          const glm::dvec3 eij = mesh.positions[j] - xi, eil = mesh.positions[l] - xi;
          const double lij = glm::length(eij), lil = glm::length(eil);
          if (!(lij > 0.0) || !(lil > 0.0))
            throw TopologyError("parameterize: triangle " + std::to_string(t) +
                                " has a zero-length edge (duplicate vertex positions); weld the mesh first");
          if (on_boundary[i]) break;
          const double h = angle_half_tan(eij, eil);
          emit(i, j, h / lij);
          emit(i, l, h / lil);
          break;
        }
      }
    }
  }
  // Pass 3: per row, sort by neighbour (stable: equal neighbours keep triangle order) and sum.
  TutteRows rows;
  rows.offset.assign(n + 1, 0);
  rows.neighbour.reserve(start[n] / 2 + n);
  rows.weight.reserve(start[n] / 2 + n);
  for (uint32_t v = 0; v < n; ++v) {
    auto first = entries.begin() + start[v], last = entries.begin() + start[v + 1];
    if (last - first <= 32) {  // insertion sort (stable) for the usual short rows
      for (auto it = first + (first != last); it < last; ++it)
        for (auto back = it; back != first && (back - 1)->first > back->first; --back)
          std::iter_swap(back, back - 1);
    } else {
      std::stable_sort(first, last, [](const auto& a, const auto& b) { return a.first < b.first; });
    }
    for (auto it = first; it != last; ++it) {
      if (rows.neighbour.size() > rows.offset[v] && rows.neighbour.back() == it->first)
        rows.weight.back() += it->second;
      else
        rows.neighbour.push_back(it->first), rows.weight.push_back(it->second);
    }
    rows.offset[v + 1] = uint32_t(rows.neighbour.size());
  }
  return rows;
}

// Mean-value rows straight from each vertex's triangles (ascending, so every w_ij sums its two
// triangles' terms in the same order as tutte_rows' scatter-and-sort): no 16-byte entry per
// triangle corner (192 MB at 1M vertices, whose first touch was a tenth of parameterize()).
TutteRows mean_value_rows(const Mesh& mesh, const std::vector<uint8_t>& on_boundary) {
  const uint32_t n = uint32_t(mesh.positions.size());
  const uint32_t faces = uint32_t(mesh.triangles.size());
  for (uint32_t t = 0; t < faces; ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    const glm::dvec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
    if (!(glm::length(b - a) > 0.0) || !(glm::length(c - a) > 0.0) || !(glm::length(c - b) > 0.0))
      throw TopologyError("parameterize: triangle " + std::to_string(t) +
                          " has a zero-length edge (duplicate vertex positions); weld the mesh first");
  }
  HugeVector<uint32_t> incident_start(size_t(n) + 1, 0);
  for (const glm::uvec3& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (!on_boundary[tri[k]]) ++incident_start[tri[k] + 1];
  for (uint32_t v = 0; v < n; ++v) incident_start[v + 1] += incident_start[v];
  HugeVector<uint32_t> incident(incident_start[n]);
  {
    HugeVector<uint32_t> fill(incident_start.begin(), incident_start.end() - 1);
    for (uint32_t t = 0; t < faces; ++t)
      for (int k = 0; k < 3; ++k)
        if (!on_boundary[mesh.triangles[t][k]]) incident[fill[mesh.triangles[t][k]]++] = t << 2 | uint32_t(k);
  }
  // Two passes over the rows on the host threads, each row depending only on its own
  // triangles: the distinct neighbours of each row (its length), then the weights written in
  // place. The same rows for every thread count, and no second copy of them.
  auto row_of = [&](uint32_t i, std::vector<std::pair<uint32_t, double>>& row, bool weights) {
    row.clear();
    auto add = [&](uint32_t j, double w) {
      for (auto& entry : row)
        if (entry.first == j) {
          entry.second += w;
          return;
        }
      row.emplace_back(j, w);
    };
    for (uint32_t e = incident_start[i]; e < incident_start[i + 1]; ++e) {
      const glm::uvec3 tri = mesh.triangles[incident[e] >> 2];
      const int k = int(incident[e] & 3u);
      const uint32_t j = tri[(k + 1) % 3], l = tri[(k + 2) % 3];
      if (!weights) {
        add(j, 0.0), add(l, 0.0);
        continue;
      }
      // tan(angle at i / 2) contributes to w_ij and w_il, each divided by the edge length.
      const glm::dvec3 xi = mesh.positions[i];
      const glm::dvec3 eij = mesh.positions[j] - xi, eil = mesh.positions[l] - xi;
      const double h = angle_half_tan(eij, eil);
      add(j, h / glm::length(eij));
      add(l, h / glm::length(eil));
    }
  };
  TutteRows rows;
  rows.offset.assign(size_t(n) + 1, 0);
  parallel_for(
      n,
      [&](std::size_t begin, std::size_t end) {
        std::vector<std::pair<uint32_t, double>> row;
        for (std::size_t i = begin; i < end; ++i) {
          row_of(uint32_t(i), row, false);
          rows.offset[i + 1] = uint32_t(row.size());
        }
      },
      4096);
  for (uint32_t v = 0; v < n; ++v) rows.offset[v + 1] += rows.offset[v];
  rows.neighbour.resize(rows.offset[n]);
  rows.weight.resize(rows.offset[n]);
  parallel_for(
      n,
      [&](std::size_t begin, std::size_t end) {
        std::vector<std::pair<uint32_t, double>> row;
        for (std::size_t i = begin; i < end; ++i) {
          row_of(uint32_t(i), row, true);
          std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
          uint32_t at = rows.offset[i];
          for (const auto& [j, w] : row) rows.neighbour[at] = j, rows.weight[at] = w, ++at;
        }
      },
      4096);
  return rows;
}

// The interior system A x = b over the unknowns (interior vertices, numbered in vertex
// order), in compressed-row form: row r is vertex i's equation
//   (sum_j w_ij) u_i - sum_{j interior} w_ij u_j = sum_{j boundary} w_ij u_j,
// each row's columns ascending. Its pattern is the interior graph's (symmetric), so the
// same arrays read as compressed columns are A^T.
struct InteriorSystem {
  int count = 0;
  HugeVector<int> row_start;  // count + 1
  HugeVector<int> column;
  HugeVector<double> value;
  HugeVector<double> rhs_u, rhs_v;  // b, one per uv coordinate
};

// `vertex_scale` (may be empty) divides w_ij by vertex_scale[j] (Yoshizawa's reweighting).
InteriorSystem interior_system(const TutteRows& rows, const std::vector<int>& unknown, int count,
                               const std::vector<double>& vertex_scale, const std::vector<glm::dvec2>& uv) {
  InteriorSystem s;
  s.count = count;
  s.row_start.resize(size_t(count) + 1, 0);
  s.column.reserve(rows.neighbour.size() + size_t(count));
  s.value.reserve(rows.neighbour.size() + size_t(count));
  s.rhs_u.assign(count, 0.0);
  s.rhs_v.assign(count, 0.0);
  const uint32_t n = uint32_t(unknown.size());
  for (uint32_t i = 0; i < n; ++i) {
    const int r = unknown[i];
    if (r < 0) continue;
    double diagonal = 0.0;
    size_t diagonal_at = SIZE_MAX;
    for (uint32_t e = rows.offset[i]; e < rows.offset[i + 1]; ++e) {
      const uint32_t j = rows.neighbour[e];
      const double w = vertex_scale.empty() ? rows.weight[e] : rows.weight[e] / vertex_scale[j];
      diagonal += w;
      if (j > i && diagonal_at == SIZE_MAX) {
        diagonal_at = s.value.size();
        s.column.push_back(r), s.value.push_back(0.0);
      }
      if (unknown[j] >= 0) {
        s.column.push_back(unknown[j]), s.value.push_back(-w);
      } else {
        s.rhs_u[r] += w * uv[j].x;
        s.rhs_v[r] += w * uv[j].y;
      }
    }
    if (diagonal_at == SIZE_MAX) {
      diagonal_at = s.value.size();
      s.column.push_back(r), s.value.push_back(0.0);
    }
    s.value[diagonal_at] = diagonal;
    s.row_start[r + 1] = int(s.value.size());
  }
  return s;
}

// Relative max-norm residual |A X - B| / (|A| |X| + |B|) of the solution X = (xu, xv).
double relative_residual(const InteriorSystem& s, const HugeVector<double>& xu,
                         const HugeVector<double>& xv) {
  double res = 0.0, a_norm = 0.0, x_norm = 0.0, b_norm = 0.0;
  for (int r = 0; r < s.count; ++r) {
    double au = 0.0, av = 0.0, row_abs = 0.0;
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e) {
      au += s.value[e] * xu[s.column[e]];
      av += s.value[e] * xv[s.column[e]];
      row_abs += std::abs(s.value[e]);
    }
    res = std::max({res, std::abs(au - s.rhs_u[r]), std::abs(av - s.rhs_v[r])});
    a_norm = std::max(a_norm, row_abs);
    x_norm = std::max({x_norm, std::abs(xu[r]), std::abs(xv[r])});
    b_norm = std::max({b_norm, std::abs(s.rhs_u[r]), std::abs(s.rhs_v[r])});
  }
  return res / (a_norm * x_norm + b_norm + 1e-300);
}

// METIS nested-dissection ordering of the interior graph (the pattern of A without its
// diagonal; symmetric): order[k] = the unknown eliminated k-th.
HugeVector<int> nested_dissection_order(const InteriorSystem& s) {
  HugeVector<idx_t> xadj(size_t(s.count) + 1, 0), adjncy;
  adjncy.reserve(s.value.size());
  for (int r = 0; r < s.count; ++r) {
    for (int e = s.row_start[r]; e < s.row_start[r + 1]; ++e)
      if (s.column[e] != r) adjncy.push_back(s.column[e]);
    xadj[r + 1] = idx_t(adjncy.size());
  }
  idx_t nvtxs = s.count;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_NUMBERING] = 0;
  HugeVector<idx_t> perm(s.count), iperm(s.count);
  const int status =
      METIS_NodeND(&nvtxs, xadj.data(), adjncy.data(), nullptr, options, perm.data(), iperm.data());
  if (status != METIS_OK)
    throw SolverError("parameterize: METIS could not order the " + std::to_string(s.count) +
                      "-unknown Tutte system (status " + std::to_string(status) + ")");
  return HugeVector<int>(perm.begin(), perm.end());
}

// UMFPACK's symbolic analysis (ordering) of the interior pattern, kept across solves with
// the same pattern (the stretch rounds change the weights, never the pattern).
class UmfpackSolver {
 public:
  explicit UmfpackSolver(Ordering ordering) {
    memory::route_suitesparse_allocations();
    umfpack_di_defaults(control_);
    // Nested dissection: METIS_NodeND called here and given to UMFPACK as its initial column
    // order (UMFPACK's own METIS path goes through CHOLMOD for the same ordering).
    nested_dissection_ = ordering == Ordering::nested_dissection;
    control_[UMFPACK_ORDERING] = nested_dissection_ ? UMFPACK_ORDERING_GIVEN : UMFPACK_ORDERING_AMD;
    // The pattern is symmetric and (mean-value, uniform weights) every row of A is diagonally
    // dominant: the symmetric strategy (ordering of A + A^T, diagonal pivots preferred) fits it;
    // it took half the flops of the unsymmetric one (COLAMD) here.
    control_[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    control_[UMFPACK_IRSTEP] = 0;  // no iterative refinement (the residual is checked instead)
  }
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;
  ~UmfpackSolver() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  }

  // Solves A x = b for both uv coordinates. UMFPACK is given the compressed-row A as the
  // compressed columns of A^T (no transpose copy) and solves with A = (A^T)^T.
  void solve(const InteriorSystem& s, HugeVector<double>& xu, HugeVector<double>& xv) {
    double info[UMFPACK_INFO];
    const int* ap = s.row_start.data();
    const int* ai = s.column.data();
    const double* ax = s.value.data();
    if (!symbolic_) {
      HugeVector<int> order;
      if (nested_dissection_) order = nested_dissection_order(s);
      const int status = umfpack_di_qsymbolic(
          s.count, s.count, ap, ai, ax, order.empty() ? nullptr : order.data(), &symbolic_, control_, info);
      if (status != UMFPACK_OK)
        throw SolverError("parameterize: UMFPACK's analysis of the " + std::to_string(s.count) +
                          "-unknown Tutte system failed (status " + std::to_string(status) + ")");
    }
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    const int status = umfpack_di_numeric(ap, ai, ax, symbolic_, &numeric_, control_, info);
    if (status != UMFPACK_OK)
      throw SolverError("parameterize: UMFPACK could not factor the " + std::to_string(s.count) +
                        "-unknown Tutte system (status " + std::to_string(status) +
                        (status == UMFPACK_WARNING_singular_matrix
                             ? ": singular, a degenerate or disconnected interior?)"
                             : ")"));
    xu.resize(s.count);
    xv.resize(s.count);
    HugeVector<int> wi(s.count);
    HugeVector<double> w(size_t(s.count) * 5);  // 5n covers every IRSTEP
    for (auto [x, b] : {std::pair{&xu, &s.rhs_u}, std::pair{&xv, &s.rhs_v}}) {
      const int st = umfpack_di_wsolve(UMFPACK_At, ap, ai, ax, x->data(), b->data(), numeric_, control_, info,
                                       wi.data(), w.data());
      if (st != UMFPACK_OK)
        throw SolverError("parameterize: UMFPACK's solve failed (status " + std::to_string(st) + ")");
    }
  }

 private:
  double control_[UMFPACK_CONTROL];
  bool nested_dissection_ = false;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
};

// What one interior solve did.
struct SolveInfo {
  double residual = 0.0;
  Solver solver = Solver::umfpack;  // the solver that produced the answer
  int iterations = 0;               // AMG: GMRES iterations
  bool fell_back = false;           // AMG did not converge; UMFPACK solved it
};

// Solves the Tutte system for the interior vertices with the boundary uv fixed. uv holds the
// initial guess of the interior (AMG only; zero: none) and the answer on return.
SolveInfo solve_interior(const TutteRows& rows, const std::vector<int>& unknown, int count,
                         const std::vector<double>& vertex_scale, const ParameterizeOptions& options,
                         std::unique_ptr<UmfpackSolver>& umfpack, std::vector<glm::dvec2>& uv) {
  SolveInfo info;
  if (count == 0) return info;
  const InteriorSystem s = interior_system(rows, unknown, count, vertex_scale, uv);
  HugeVector<double> xu, xv;
  Solver solver_kind = options.solver;
  double amg_residual = 0.0;
  if (solver_kind == Solver::amg) {
    xu.assign(count, 0.0);
    xv.assign(count, 0.0);
    for (uint32_t v = 0; v < unknown.size(); ++v)
      if (unknown[v] >= 0) xu[unknown[v]] = uv[v].x, xv[unknown[v]] = uv[v].y;
    const CsrMatrixView a{count, std::span(s.row_start.data(), s.row_start.size()),
                          std::span(s.column.data(), s.column.size()),
                          std::span(s.value.data(), s.value.size())};
    AmgReport amg;
    try {
      amg = amg_solve(std::span(xu.data(), xu.size()), std::span(xv.data(), xv.size()), a,
                      std::span(s.rhs_u.data(), s.rhs_u.size()), std::span(s.rhs_v.data(), s.rhs_v.size()),
                      options.amg);
    } catch (const InputError& e) {  // e.g. a non-positive diagonal (cotangent weights)
      amg.converged = false;
      amg.failure = e.what();
    }
    info.iterations = amg.iterations;
    amg_residual = amg.residual;  // the same relative max-norm residual as relative_residual()
    if (amg.converged) {
      info.solver = Solver::amg;
    } else {
      if (!amg.failure.empty()) {
        progress("param", "AMG: " + amg.failure + "; falling back to UMFPACK");
      } else {
        char text[200];
        std::snprintf(text, sizeof text,
                      "AMG did not reach residual %.1e in %d iterations (%.1e); falling back to UMFPACK",
                      options.amg.tolerance, amg.iterations, amg.residual);
        progress("param", text);
      }
      info.fell_back = true;
      solver_kind = Solver::umfpack;
    }
  }
  info.solver = solver_kind == Solver::amg ? Solver::amg : solver_kind;
  if (solver_kind == Solver::umfpack) {
    if (!umfpack) umfpack = std::make_unique<UmfpackSolver>(options.ordering);
    umfpack->solve(s, xu, xv);
  } else if (solver_kind == Solver::eigen_sparse_lu) {
    using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
    const Eigen::Map<const RowMatrix> rows_view(count, count, int(s.value.size()), s.row_start.data(),
                                                s.column.data(), s.value.data());
    const SparseMatrix a = rows_view;  // column-major copy for SparseLU
    Eigen::SparseLU<SparseMatrix> lu;
    lu.compute(a);
    if (lu.info() != Eigen::Success)
      throw SolverError("parameterize: SparseLU could not factor the " + std::to_string(count) +
                        "-unknown Tutte system: " + lu.lastErrorMessage());
    Eigen::MatrixXd rhs(count, 2);
    rhs.col(0) = Eigen::Map<const Eigen::VectorXd>(s.rhs_u.data(), count);
    rhs.col(1) = Eigen::Map<const Eigen::VectorXd>(s.rhs_v.data(), count);
    const Eigen::MatrixXd x = lu.solve(rhs);
    xu.assign(x.col(0).data(), x.col(0).data() + count);
    xv.assign(x.col(1).data(), x.col(1).data() + count);
  }
  for (int r = 0; r < count; ++r)
    if (!std::isfinite(xu[r]) || !std::isfinite(xv[r]))
      throw SolverError("parameterize: the Tutte solve returned non-finite uv");
  for (uint32_t v = 0; v < unknown.size(); ++v)
    if (unknown[v] >= 0) uv[v] = {xu[unknown[v]], xv[unknown[v]]};
  info.residual = info.solver == Solver::amg ? amg_residual : relative_residual(s, xu, xv);
  return info;
}

// Is loop position p strictly inside the forward arc (s, e) of a loop of n positions?
bool strictly_inside(uint32_t p, uint32_t s, uint32_t e, uint32_t n) {
  const uint32_t len = (e + n - s) % n, off = (p + n - s) % n;
  return off > 0 && off < len;
}

// A forward loop arc (s, e) that needs a corner strictly inside it.
struct Arc {
  uint32_t s, e;
  uint32_t a, b;  // the chord's vertices
};

// Every arc of every chord: an interior edge whose two vertices are both on the boundary
// (not consecutive on the loop, so not a boundary edge), one arc per direction.
std::vector<Arc> chord_arcs(const Mesh& mesh, const std::vector<int>& loop_pos, uint32_t nb) {
  std::vector<std::pair<uint32_t, uint32_t>> chords;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b || loop_pos[a] < 0 || loop_pos[b] < 0) continue;  // each undirected edge once (a < b)
      const uint32_t pa = uint32_t(loop_pos[a]), pb = uint32_t(loop_pos[b]);
      if ((pa + 1) % nb == pb || (pb + 1) % nb == pa) continue;  // a boundary edge
      chords.emplace_back(a, b);
    }
  std::sort(chords.begin(), chords.end());
  chords.erase(std::unique(chords.begin(), chords.end()), chords.end());
  std::vector<Arc> arcs;
  for (const auto& [a, b] : chords) {
    const uint32_t pa = uint32_t(loop_pos[a]), pb = uint32_t(loop_pos[b]);
    arcs.push_back({pa, pb, a, b});
    arcs.push_back({pb, pa, b, a});
  }
  return arcs;
}

std::optional<Arc> first_unsplit_arc(const std::vector<Arc>& arcs, const std::array<uint32_t, 4>& corner_pos,
                                     uint32_t n) {
  for (const Arc& arc : arcs) {
    bool has = false;
    for (uint32_t c : corner_pos) has = has || strictly_inside(c, arc.s, arc.e, n);
    if (!has) return arc;
  }
  return std::nullopt;
}

glm::dvec2 perimeter_point(int side, double t) {
  switch (side) {
    case 0:
      return {t, 0.0};
    case 1:
      return {1.0, t};
    case 2:
      return {1.0 - t, 1.0};
    default:
      return {0.0, 1.0 - t};
  }
}

}  // namespace

const char* to_string(Method method) {
  return name_of<Method>(kMethodNames, method);
}

const char* to_string(Solver solver) {
  return name_of<Solver>(kSolverNames, solver);
}

double signed_uv_area(std::span<const glm::dvec2> uv, const glm::uvec3& t) {
  const glm::dvec2 a = uv[t.x], b = uv[t.y], c = uv[t.z];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

double sander_l2_stretch(const Mesh& mesh, std::span<const glm::dvec2> uv) {
  double area3 = 0.0, area2 = 0.0, weighted = 0.0;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 q1 = mesh.positions[t.x], q2 = mesh.positions[t.y], q3 = mesh.positions[t.z];
    const glm::dvec2 p1 = uv[t.x], p2 = uv[t.y], p3 = uv[t.z];
    const double a2 = signed_uv_area(uv, t);
    if (!(a2 > 0.0)) return std::numeric_limits<double>::infinity();
    const double a3 = 0.5 * glm::length(glm::cross(q2 - q1, q3 - q1));
    // Sander 2001: S_s, S_t are the partial derivatives of the inverse map uv -> 3D.
    const glm::dvec3 ss = (q1 * (p2.y - p3.y) + q2 * (p3.y - p1.y) + q3 * (p1.y - p2.y)) / (2.0 * a2);
    const glm::dvec3 st = (q1 * (p3.x - p2.x) + q2 * (p1.x - p3.x) + q3 * (p2.x - p1.x)) / (2.0 * a2);
    // L2(T)^2 = (a + c)/2 with a = Ss.Ss, c = St.St, weighted by the 3D area A'(T).
    weighted += a3 * 0.5 * (glm::dot(ss, ss) + glm::dot(st, st));
    area3 += a3;
    area2 += a2;
  }
  if (!(area3 > 0.0)) return std::numeric_limits<double>::infinity();
  // Sander: L2 = sqrt(sum A' L2(T)^2 / sum A'), normalized by sqrt(sum A / sum A') so that 1 is optimal.
  return std::sqrt(weighted / area3) * std::sqrt(area2 / area3);
}

Parameterization parameterize(const Mesh& mesh, const ParameterizeOptions& options, StageTimes* times) {
  Stopwatch clock;
  // MESHWAVE_PARAM_PROFILE=1: wall time of each step on stderr.
  const bool profile = std::getenv("MESHWAVE_PARAM_PROFILE") != nullptr;
  double last_mark = 0.0;
  auto mark = [&](const char* step) {
    if (!profile) return;
    const double now = clock.ms();
    char text[120];
    std::snprintf(text, sizeof text, "%-10s %8.1f ms", step, now - last_mark);
    progress("param", text);
    last_mark = now;
  };
  const TopologyReport topo = topology(mesh);
  mark("topology");
  require_disc(topo, "parameterize");
  if (topo.isolated_vertices > 0)
    throw TopologyError("parameterize: " + std::to_string(topo.isolated_vertices) +
                        " vertices are referenced by no triangle (they would get no uv); drop them first");
  if (topo.degenerate_faces > 0)
    throw TopologyError("parameterize: the mesh has " + std::to_string(topo.degenerate_faces) +
                        " degenerate triangles (repeated index or zero area); weld or clean it first");
  const uint32_t n = uint32_t(mesh.positions.size());
  const std::vector<uint32_t>& loop0 = topo.boundary_loop_vertices.at(0);
  const uint32_t nb = uint32_t(loop0.size());
  if (nb < 4)
    throw TopologyError("parameterize: the boundary has " + std::to_string(nb) +
                        " vertices; the square needs at least 4 (one per corner)");
  std::vector<int> loop_pos(n, -1);
  for (uint32_t p = 0; p < nb; ++p) loop_pos[loop0[p]] = int(p);

  // Arc length along the loop (starting at loop0[0]).
  std::vector<double> arc(nb + 1, 0.0);
  for (uint32_t p = 0; p < nb; ++p)
    arc[p + 1] = arc[p] + glm::length(mesh.positions[loop0[(p + 1) % nb]] - mesh.positions[loop0[p]]);
  const double perimeter = arc[nb];

  const std::vector<Arc> arcs = chord_arcs(mesh, loop_pos, nb);
  std::array<uint32_t, 4> corner_pos{};
  Parameterization result;
  result.method = options.method;
  if (options.corners) {
    for (int k = 0; k < 4; ++k) {
      const uint32_t v = (*options.corners)[k];
      if (v >= n)
        throw InputError("parameterize: corner " + std::to_string(k) + " is vertex " + std::to_string(v) +
                         ", but the mesh has " + std::to_string(n) + " vertices");
      if (loop_pos[v] < 0)
        throw InputError("parameterize: corner " + std::to_string(k) + " (vertex " + std::to_string(v) +
                         ") is not on the boundary");
      corner_pos[k] = uint32_t(loop_pos[v]);
    }
    // In boundary order: going forward from corner 0, the others come in sequence.
    for (int k = 1; k < 4; ++k) {
      const uint32_t prev = (corner_pos[k - 1] + nb - corner_pos[0]) % nb,
                     cur = (corner_pos[k] + nb - corner_pos[0]) % nb;
      if (cur <= prev)
        throw InputError(
            "parameterize: corners must be 4 distinct boundary vertices in counter-clockwise boundary "
            "order; corner " +
            std::to_string(k) + " (vertex " + std::to_string((*options.corners)[k]) + ") is out of order");
    }
    if (auto bad = first_unsplit_arc(arcs, corner_pos, nb))
      throw InputError(
          "parameterize: with these corners the interior edge (" + std::to_string(bad->a) + ", " +
          std::to_string(bad->b) +
          ") joins two boundary vertices on one side of the square, so the "
          "triangles between it and the boundary would have zero uv area (an ear); make a vertex "
          "between them a corner, or let the corners be chosen automatically");
  } else {
    // Four arcs of equal length from loop position 0 (the lowest-index boundary vertex).
    corner_pos[0] = 0;
    for (uint32_t k = 1; k < 4; ++k) {
      const double target = perimeter * k / 4.0;
      uint32_t best = corner_pos[k - 1] + 1;
      for (uint32_t p = best; p + (4 - k) <= nb; ++p)
        if (std::abs(arc[p] - target) < std::abs(arc[best] - target)) best = p;
      corner_pos[k] = std::min(best, nb - (4 - k));
    }
    // Ears: move the nearest corner into every chord arc that has none strictly inside.
    for (int round = 0; round < 16; ++round) {
      const auto bad = first_unsplit_arc(arcs, corner_pos, nb);
      if (!bad) break;
      const uint32_t len = (bad->e + nb - bad->s) % nb;
      const uint32_t target = (bad->s + len / 2) % nb;
      int nearest = 0;
      uint32_t nearest_dist = nb;
      for (int k = 0; k < 4; ++k) {
        const uint32_t d = std::min((corner_pos[k] + nb - target) % nb, (target + nb - corner_pos[k]) % nb);
        if (d < nearest_dist) nearest_dist = d, nearest = k;
      }
      corner_pos[nearest] = target;
      ++result.corners_moved;
      std::array<uint32_t, 4> sorted = corner_pos;
      // Keep cyclic order starting from the first corner.
      std::sort(sorted.begin(), sorted.end());
      corner_pos = sorted;
    }
    if (auto bad = first_unsplit_arc(arcs, corner_pos, nb))
      throw TopologyError(
          "parameterize: the interior edge (" + std::to_string(bad->a) + ", " + std::to_string(bad->b) +
          ") joins two boundary vertices and no choice of 4 corners keeps every such edge off a "
          "single side of the square (too many ears); give corners with --corners");
    for (int k = 1; k < 4; ++k)
      if (corner_pos[k] == corner_pos[k - 1])
        throw TopologyError("parameterize: could not place 4 distinct corners on the " + std::to_string(nb) +
                            "-vertex boundary without leaving an ear on one side");
  }

  // The loop rotated to start at corner 0.
  result.boundary.resize(nb);
  for (uint32_t p = 0; p < nb; ++p) result.boundary[p] = loop0[(corner_pos[0] + p) % nb];
  for (int k = 0; k < 4; ++k) result.corners[k] = loop0[corner_pos[k]];

  // Boundary uv: each side by arc length between its two corners.
  result.uv.assign(n, glm::dvec2(0.0));
  std::vector<uint8_t> on_boundary(n, 0);
  for (uint32_t v : loop0) on_boundary[v] = 1;
  for (int side = 0; side < 4; ++side) {
    const uint32_t s = corner_pos[side], e = corner_pos[(side + 1) % 4];
    const uint32_t len = (e + nb - s) % nb;
    auto arc_at = [&](uint32_t off) {
      const uint32_t p = s + off;  // unwrapped position
      return p <= nb ? arc[p] : perimeter + arc[p - nb];
    };
    const double total = arc_at(len) - arc_at(0);
    for (uint32_t off = 0; off < len; ++off) {
      const double t = total > 0.0 ? (arc_at(off) - arc_at(0)) / total : double(off) / len;
      result.uv[loop0[(s + off) % nb]] = perimeter_point(side, off == 0 ? 0.0 : t);
    }
  }

  // Interior.
  const Method base = options.method == Method::stretch ? Method::mean_value : options.method;
  mark("boundary");
  const TutteRows rows = tutte_rows(mesh, base, on_boundary);
  mark("weights");
  std::vector<int> unknown(n, -1);
  int count = 0;
  for (uint32_t v = 0; v < n; ++v)
    if (!on_boundary[v]) unknown[v] = count++;
  std::unique_ptr<UmfpackSolver> umfpack;
  auto record = [&](const SolveInfo& info) {
    result.residual = info.residual;
    result.solver = info.solver;
    result.solver_iterations = info.iterations;
    result.solver_fell_back = result.solver_fell_back || info.fell_back;
  };
  record(solve_interior(rows, unknown, count, {}, options, umfpack, result.uv));
  mark("solve");
  result.stretch_l2_initial = sander_l2_stretch(mesh, result.uv);
  result.stretch_l2 = result.stretch_l2_initial;

  if (options.method == Method::stretch && std::isfinite(result.stretch_l2)) {
    // Yoshizawa 2004: per-vertex stretch sigma(v) = sqrt(sum_T A3(T) L2(T)^2 / sum_T A3(T)) over
    // the triangles around v; w_ij <- w_ij / sigma(v_j), cumulative; stop when L2 stops falling.
    std::vector<double> scale(n, 1.0);
    for (int round = 0; round < options.stretch_iterations; ++round) {
      std::vector<double> num(n, 0.0), den(n, 0.0);
      for (const glm::uvec3& t : mesh.triangles) {
        const glm::dvec3 q1 = mesh.positions[t.x], q2 = mesh.positions[t.y], q3 = mesh.positions[t.z];
        const glm::dvec2 p1 = result.uv[t.x], p2 = result.uv[t.y], p3 = result.uv[t.z];
        const double a2 = signed_uv_area(result.uv, t);
        const double a3 = 0.5 * glm::length(glm::cross(q2 - q1, q3 - q1));
        const glm::dvec3 ss = (q1 * (p2.y - p3.y) + q2 * (p3.y - p1.y) + q3 * (p1.y - p2.y)) / (2.0 * a2);
        const glm::dvec3 st = (q1 * (p3.x - p2.x) + q2 * (p1.x - p3.x) + q3 * (p2.x - p1.x)) / (2.0 * a2);
        const double l2sq = 0.5 * (glm::dot(ss, ss) + glm::dot(st, st));
        for (int k = 0; k < 3; ++k) num[t[k]] += a3 * l2sq, den[t[k]] += a3;
      }
      std::vector<double> next = scale;
      for (uint32_t v = 0; v < n; ++v)
        if (den[v] > 0.0) next[v] *= std::sqrt(num[v] / den[v]);
      // Normalize (only ratios matter) to keep the numbers near 1.
      double log_mean = 0.0;
      for (double s : next) log_mean += std::log(s);
      log_mean /= n;
      for (double& s : next) s /= std::exp(log_mean);
      std::vector<glm::dvec2> trial = result.uv;
      const SolveInfo info = solve_interior(rows, unknown, count, next, options, umfpack, trial);
      const double l2 = sander_l2_stretch(mesh, trial);
      if (!(l2 < result.stretch_l2)) break;
      result.uv = std::move(trial);
      result.stretch_l2 = l2;
      record(info);
      scale = std::move(next);
      ++result.stretch_rounds;
    }
  }

  mark("stretch");
  // Checks.
  for (const glm::uvec3& t : mesh.triangles) {
    const double a = signed_uv_area(result.uv, t);
    result.uv_area_sum += a;
    if (!(a > 0.0)) ++result.flipped;
  }
  for (uint32_t v : loop0) {
    const glm::dvec2 p = result.uv[v];
    const double d = std::min({std::abs(p.x), std::abs(p.y), std::abs(1.0 - p.x), std::abs(1.0 - p.y)});
    const bool inside = p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 1.0;
    result.boundary_offset =
        std::max(result.boundary_offset, inside ? d : std::numeric_limits<double>::infinity());
  }
  mark("checks");
  add_time(times, "parameterize", clock.ms());
  return result;
}

}  // namespace meshwave::param
