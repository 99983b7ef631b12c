#include "host/param/amg.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/param/huge_pages.h"

namespace meshwave::param {
namespace {

using memory::HugeVector;

// An owned compressed-row matrix (rows x cols).
struct Csr {
  int rows = 0, cols = 0;
  HugeVector<int> start, column;
  HugeVector<double> value;
};

// A read-only compressed-row matrix: the caller's fine matrix or an owned coarse one.
struct CsrRef {
  int rows = 0, cols = 0;
  const int* start = nullptr;
  const int* column = nullptr;
  const double* value = nullptr;
  size_t nonzeros() const { return rows ? size_t(start[rows]) : 0; }
};

CsrRef ref(const Csr& m) {
  return {m.rows, m.cols, m.start.data(), m.column.data(), m.value.data()};
}

// C = A B (Gustavson's row-by-row product with a marker per output column; each row's
// columns in order of first appearance).
Csr multiply(const CsrRef& a, const CsrRef& b) {
  Csr c;
  c.rows = a.rows;
  c.cols = b.cols;
  c.start.assign(size_t(a.rows) + 1, 0);
  c.column.reserve(a.nonzeros() * 2);
  c.value.reserve(a.nonzeros() * 2);
  HugeVector<int> where(size_t(b.cols), -1);  // position of column j in the current row
  for (int i = 0; i < a.rows; ++i) {
    const int row_begin = int(c.column.size());
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) {
      const int k = a.column[e];
      const double av = a.value[e];
      for (int f = b.start[k]; f < b.start[k + 1]; ++f) {
        const int j = b.column[f];
        if (where[j] < row_begin) {
          where[j] = int(c.column.size());
          c.column.push_back(j);
          c.value.push_back(av * b.value[f]);
        } else {
          c.value[where[j]] += av * b.value[f];
        }
      }
    }
    c.start[i + 1] = int(c.column.size());
  }
  return c;
}

Csr transpose(const CsrRef& a) {
  Csr t;
  t.rows = a.cols;
  t.cols = a.rows;
  t.start.assign(size_t(a.cols) + 1, 0);
  const size_t nnz = a.nonzeros();
  for (size_t e = 0; e < nnz; ++e) ++t.start[a.column[e] + 1];
  for (int j = 0; j < a.cols; ++j) t.start[j + 1] += t.start[j];
  t.column.resize(nnz);
  t.value.resize(nnz);
  HugeVector<int> fill(t.start.begin(), t.start.end() - 1);
  for (int i = 0; i < a.rows; ++i)
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) {
      const int at = fill[a.column[e]]++;
      t.column[at] = i;
      t.value[at] = a.value[e];
    }
  return t;
}

bool rows_sorted(const CsrRef& a) {
  for (int i = 0; i < a.rows; ++i)
    for (int e = a.start[i] + 1; e < a.start[i + 1]; ++e)
      if (a.column[e - 1] >= a.column[e]) return false;
  return true;
}

// Sorts every row's entries by column (insertion sort: rows are short).
void sort_rows(Csr& a) {
  for (int i = 0; i < a.rows; ++i) {
    const int first = a.start[i], last = a.start[i + 1];
    for (int e = first + 1; e < last; ++e)
      for (int k = e; k > first && a.column[k - 1] > a.column[k]; --k) {
        std::swap(a.column[k - 1], a.column[k]);
        std::swap(a.value[k - 1], a.value[k]);
      }
  }
}

// A copy of a with each row's columns ascending and duplicates summed.
Csr sorted_copy(const CsrRef& a) {
  Csr c;
  c.rows = a.rows;
  c.cols = a.cols;
  c.start.assign(a.start, a.start + a.rows + 1);
  c.column.assign(a.column, a.column + a.nonzeros());
  c.value.assign(a.value, a.value + a.nonzeros());
  sort_rows(c);
  // Sum duplicates.
  size_t out = 0;
  int begin = 0;
  for (int i = 0; i < c.rows; ++i) {
    const int end = c.start[i + 1];
    const size_t row_out = out;
    for (int e = begin; e < end; ++e) {
      if (out > row_out && c.column[out - 1] == c.column[e]) {
        c.value[out - 1] += c.value[e];
      } else {
        c.column[out] = c.column[e];
        c.value[out] = c.value[e];
        ++out;
      }
    }
    begin = end;
    c.start[i + 1] = int(out);
  }
  c.column.resize(out);
  c.value.resize(out);
  return c;
}

// Diagonal of every row (0 where a row has none).
HugeVector<double> diagonal(const CsrRef& a) {
  HugeVector<double> d(size_t(a.rows), 0.0);
  for (int i = 0; i < a.rows; ++i)
    for (int e = a.start[i]; e < a.start[i + 1]; ++e)
      if (a.column[e] == i) d[i] += a.value[e];
  return d;
}

// Vanek, Mandel & Brezina 1996 §3: aggregates of strongly connected unknowns. strong[e]
// marks the strong off-diagonal entries; returns the number of aggregates, aggregate[i] of
// every row.
int aggregate(const CsrRef& a, const HugeVector<double>& diag, double theta, HugeVector<uint8_t>& strong,
              HugeVector<int>& aggregate_of) {
  const int n = a.rows;
  strong.assign(a.nonzeros(), 0);
  const double theta2 = theta * theta;
  for (int i = 0; i < n; ++i)
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) {
      const int j = a.column[e];
      const double v = a.value[e];
      strong[e] = j != i && v * v >= theta2 * std::abs(diag[i] * diag[j]);
    }
  aggregate_of.assign(size_t(n), -1);
  int count = 0;
  // Phase 1: a root whose strong neighbours are all free takes them all.
  for (int i = 0; i < n; ++i) {
    if (aggregate_of[i] != -1) continue;
    bool free_root = false;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e)
      if (strong[e]) {
        if (aggregate_of[a.column[e]] != -1) {
          free_root = false;
          break;
        }
        free_root = true;
      }
    if (!free_root) continue;
    aggregate_of[i] = count;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e)
      if (strong[e]) aggregate_of[a.column[e]] = count;
    ++count;
  }
  // Phase 2: a free unknown joins the phase-1 aggregate it is most strongly connected to
  // (coded -2 - c meanwhile, so that it does not attract others).
  for (int i = 0; i < n; ++i) {
    if (aggregate_of[i] != -1) continue;
    double best = 0.0;
    int best_aggregate = -1;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) {
      const int c = aggregate_of[a.column[e]];
      if (strong[e] && c >= 0 && std::abs(a.value[e]) > best) best = std::abs(a.value[e]), best_aggregate = c;
    }
    if (best_aggregate >= 0) aggregate_of[i] = -2 - best_aggregate;
  }
  for (int i = 0; i < n; ++i)
    if (aggregate_of[i] <= -2) aggregate_of[i] = -2 - aggregate_of[i];
  // Phase 3: what is left forms aggregates with its free strong neighbours (singletons when
  // it has none).
  for (int i = 0; i < n; ++i) {
    if (aggregate_of[i] != -1) continue;
    aggregate_of[i] = count;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e)
      if (strong[e] && aggregate_of[a.column[e]] == -1) aggregate_of[a.column[e]] = count;
    ++count;
  }
  return count;
}

// P = (I - omega D_F^-1 A_F) P_tent: the tentative prolongator (1 at (i, aggregate_of[i]))
// smoothed by one damped Jacobi step on the filtered matrix A_F (strong entries kept, weak
// ones added to the diagonal so that A_F 1 = A 1).
Csr smoothed_prolongator(const CsrRef& a, const HugeVector<double>& diag, const HugeVector<uint8_t>& strong,
                         const HugeVector<int>& aggregate_of, int aggregates) {
  const int n = a.rows;
  HugeVector<double> filtered_diag(static_cast<size_t>(n));
  double rho = 0.0;  // Gershgorin bound of D_F^-1 A_F
  for (int i = 0; i < n; ++i) {
    double d = diag[i], strong_sum = 0.0;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) {
      if (a.column[e] == i) continue;
      if (strong[e])
        strong_sum += std::abs(a.value[e]);
      else
        d += a.value[e];
    }
    if (!(d > 0.0)) d = diag[i];
    filtered_diag[i] = d;
    rho = std::max(rho, (d + strong_sum) / d);
  }
  const double omega = (4.0 / 3.0) / std::max(rho, 1.0);
  Csr p;
  p.rows = n;
  p.cols = aggregates;
  p.start.assign(size_t(n) + 1, 0);
  p.column.reserve(size_t(n) * 4);
  p.value.reserve(size_t(n) * 4);
  for (int i = 0; i < n; ++i) {
    const int row_begin = int(p.column.size());
    auto add = [&](int c, double v) {
      for (int k = row_begin; k < int(p.column.size()); ++k)
        if (p.column[k] == c) {
          p.value[k] += v;
          return;
        }
      p.column.push_back(c);
      p.value.push_back(v);
    };
    add(aggregate_of[i], 1.0 - omega);
    const double scale = omega / filtered_diag[i];
    for (int e = a.start[i]; e < a.start[i + 1]; ++e)
      if (strong[e]) add(aggregate_of[a.column[e]], -scale * a.value[e]);
    p.start[i + 1] = int(p.column.size());
  }
  return p;
}

// ---- two-column kernels: vectors hold (u, v) interleaved, 2 n doubles --------------------
// A (u, v) pair as one SSE2 register (GCC/Clang vector extension; x86-64's baseline has it),
// so each matrix entry costs one packed multiply-subtract for both columns.
typedef double Pair __attribute__((vector_size(16)));
inline Pair load_pair(const double* p) {
  Pair v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store_pair(double* p, Pair v) {
  std::memcpy(p, &v, sizeof v);
}

// One Gauss-Seidel sweep x <- x + D^-1 (b - A x), row by row, forward or backward.
template <bool kForward>
void gauss_seidel(const CsrRef& a, const double* inv_diag, const double* b, double* x) {
  const int n = a.rows;
  for (int k = 0; k < n; ++k) {
    const int i = kForward ? k : n - 1 - k;
    Pair r = load_pair(b + 2 * i);
    for (int e = a.start[i]; e < a.start[i + 1]; ++e)
      r -= a.value[e] * load_pair(x + 2 * size_t(a.column[e]));
    store_pair(x + 2 * i, load_pair(x + 2 * i) + r * inv_diag[i]);
  }
}

// y = A x.
// Rows per host thread at least (below, one thread: a thread's start costs about as much).
constexpr std::size_t kRowsPerThread = 65536;

// Row-wise y = f(row) on the host threads (no sum across rows: any split gives the same bits).
template <class Body>
void for_rows(size_t n, Body&& body) {
  parallel_for(
      n,
      [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) body(i);
      },
      kRowsPerThread);
}

// Both on the host threads, rows in contiguous blocks: each row's sum is the same whatever the
// thread count.
void multiply2(const CsrRef& a, const double* x, double* y) {
  parallel_for(
      std::size_t(a.rows),
      [&](std::size_t begin, std::size_t end) {
        for (int i = int(begin); i < int(end); ++i) {
          Pair sum = {0.0, 0.0};
          for (int e = a.start[i]; e < a.start[i + 1]; ++e)
            sum += a.value[e] * load_pair(x + 2 * size_t(a.column[e]));
          store_pair(y + 2 * size_t(i), sum);
        }
      },
      kRowsPerThread);
}

// r = b - A x.
void residual2(const CsrRef& a, const double* b, const double* x, double* r) {
  parallel_for(
      std::size_t(a.rows),
      [&](std::size_t begin, std::size_t end) {
        for (int i = int(begin); i < int(end); ++i) {
          Pair sum = load_pair(b + 2 * size_t(i));
          for (int e = a.start[i]; e < a.start[i + 1]; ++e)
            sum -= a.value[e] * load_pair(x + 2 * size_t(a.column[e]));
          store_pair(r + 2 * size_t(i), sum);
        }
      },
      kRowsPerThread);
}

// ---- the hierarchy -----------------------------------------------------------------------

struct Level {
  CsrRef a;                     // this level's operator (the caller's on the finest); every
                                // row's columns ascending
  Csr owned;                    // coarse levels (and an unsorted finest): the operator a refers to
  HugeVector<int> diagonal_at;  // position of a_ii in row i
  HugeVector<double> inv_diag;  // 1 / a_ii
  Csr p;                        // prolongator to this level from the next (empty on the last)
  HugeVector<double> b, x;      // coarse levels: the cycle's right-hand side and correction
  // Levels smoothed in blocks (kSmoothBlockRows): the restriction P^T as rows (a gather, so
  // the host threads can share it out; same order of additions as the row-by-row scatter) and
  // a two-column scratch vector (the scaled residual, then the sweep's old values).
  Csr pt;
  HugeVector<double> scratch;
  // Block-smoothed levels: the values of a, p and pt in single precision, which the cycle reads
  // instead of the doubles (a third less memory traffic per entry; the vectors and sums stay
  // double). The preconditioner is then the V-cycle of a matrix within 6e-8 of A, still a fixed
  // linear map; GMRES works on A itself. p's and pt's doubles are dropped (nothing else reads
  // them after the setup).
  HugeVector<float> a_value, p_value, pt_value;
};

// Levels of at least 2 kSmoothBlockRows rows are smoothed block by block on the host threads:
// Gauss-Seidel within each block of kSmoothBlockRows consecutive rows, and Jacobi between
// blocks (a row reads the other blocks' values from before the sweep). The blocks do not depend
// on the thread count, so neither does the result; smaller levels (every level of a mesh
// under 65,536 interior vertices) keep the plain row-by-row sweeps. Measured at 1M unknowns:
// the same 26 iterations as plain Gauss-Seidel (docs/BENCHMARKS.md, "Large assets").
constexpr int kSmoothBlockRows = 32768;

class Hierarchy {
 public:
  Hierarchy(const CsrRef& fine, const AmgOptions& options) : options_(options) {
    levels_.emplace_back();
    if (rows_sorted(fine)) {
      levels_.back().a = fine;
    } else {
      levels_.back().owned = sorted_copy(fine);
      levels_.back().a = ref(levels_.back().owned);
    }
    for (;;) {
      Level& level = levels_.back();
      const HugeVector<double> diag = diagonal(level.a);
      level.inv_diag.resize(diag.size());
      for (size_t i = 0; i < diag.size(); ++i) level.inv_diag[i] = 1.0 / diag[i];
      level.diagonal_at.resize(diag.size());
      for (int i = 0; i < level.a.rows; ++i) {
        int at = level.a.start[i];
        while (at < level.a.start[i + 1] && level.a.column[at] < i) ++at;
        level.diagonal_at[i] = at;  // a_ii exists: diagonals are checked positive
      }
      if (level.a.rows <= options.coarsest_size || int(levels_.size()) >= options.max_levels) break;
      HugeVector<uint8_t> strong;
      HugeVector<int> aggregate_of;
      // Vanek et al.: theta halved on every coarser level.
      const double theta = options.strength_threshold * std::pow(0.5, double(levels_.size() - 1));
      int aggregates = aggregate(level.a, diag, theta, strong, aggregate_of);
      // Too few strong connections to coarsen: take every connection as strong.
      if (aggregates >= level.a.rows * 0.9) aggregates = aggregate(level.a, diag, 0.0, strong, aggregate_of);
      if (std::getenv("MESHWAVE_AMG_PROFILE")) {
        size_t strong_count = 0;
        for (uint8_t f : strong) strong_count += f;
        progress("amg", "level " + std::to_string(levels_.size() - 1) + ": " + std::to_string(aggregates) +
                            " aggregates, " + std::to_string(strong_count) + " strong of " +
                            std::to_string(strong.size()));
      }
      if (aggregates >= level.a.rows * 0.9 || aggregates == 0) break;  // coarsening stalled
      Csr p = smoothed_prolongator(level.a, diag, strong, aggregate_of, aggregates);
      // Restriction R = P^T D^-1: the Galerkin operator of the row-normalized D^-1 A (Gauss-
      // Seidel and the Jacobi-smoothed P are invariant to row scaling). Without it, rows of
      // huge weight (a vertex almost on an opposite edge: tan(angle/2) -> infinity) made
      // p^T A p negative on the sliver disc.
      Csr ap = multiply(level.a, ref(p));
      for (int i = 0; i < ap.rows; ++i)
        for (int e = ap.start[i]; e < ap.start[i + 1]; ++e) ap.value[e] *= level.inv_diag[i];
      const Csr r = transpose(ref(p));
      Csr coarse = multiply(ref(r), ref(ap));
      sort_rows(coarse);
      // A coarse operator must keep a positive diagonal for Gauss-Seidel.
      const HugeVector<double> coarse_diag = diagonal(ref(coarse));
      if (std::getenv("MESHWAVE_AMG_PROFILE")) {
        int bad = 0;
        double worst = 1e300;
        for (double d : coarse_diag) bad += !(d > 0.0), worst = std::min(worst, d);
        progress("amg", "coarse diagonals <= 0: " + std::to_string(bad) + ", min " + std::to_string(worst));
      }
      if (!std::all_of(coarse_diag.begin(), coarse_diag.end(), [](double d) { return d > 0.0; })) break;
      level.p = std::move(p);
      if (level.a.rows >= 2 * kSmoothBlockRows) {
        level.pt = transpose(ref(level.p));
        level.scratch.resize(size_t(level.a.rows) * 2);
        auto to_float = [](const double* value, size_t count, HugeVector<float>& out) {
          out.resize(count);
          for (size_t e = 0; e < count; ++e) out[e] = float(value[e]);
        };
        to_float(level.a.value, level.a.nonzeros(), level.a_value);
        to_float(level.p.value.data(), level.p.value.size(), level.p_value);
        to_float(level.pt.value.data(), level.pt.value.size(), level.pt_value);
        HugeVector<double>().swap(level.p.value);
        HugeVector<double>().swap(level.pt.value);
      }
      levels_.emplace_back();
      Level& next = levels_.back();
      next.owned = std::move(coarse);
      next.a = ref(next.owned);
      next.b.resize(size_t(next.a.rows) * 2);
      next.x.resize(size_t(next.a.rows) * 2);
    }
    // Direct LU on the last level; a level that could not be coarsened far enough would make
    // that LU the whole cost (the caller falls back to UMFPACK instead).
    const Level& last = levels_.back();
    if (last.a.rows > std::max(20 * options.coarsest_size, 10000)) {
      failed_ = "coarsening stopped at " + std::to_string(last.a.rows) + " unknowns";
      return;
    }
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(last.a.nonzeros());
    for (int i = 0; i < last.a.rows; ++i)
      for (int e = last.a.start[i]; e < last.a.start[i + 1]; ++e)
        triplets.emplace_back(i, last.a.column[e], last.a.value[e]);
    Eigen::SparseMatrix<double> coarsest(last.a.rows, last.a.rows);
    coarsest.setFromTriplets(triplets.begin(), triplets.end());
    lu_.compute(coarsest);
    if (lu_.info() != Eigen::Success) {
      failed_ = "the " + std::to_string(last.a.rows) +
                "-unknown coarsest level could not be factored: " + lu_.lastErrorMessage();
      return;
    }
    coarse_rhs_.resize(last.a.rows, 2);
  }

  // Why the hierarchy cannot be used (empty: it can).
  const std::string& failure() const { return failed_; }
  int levels() const { return int(levels_.size()); }
  // One line per level: unknowns, nonzeros.
  std::string describe() const {
    std::string text;
    for (const Level& l : levels_)
      text += (text.empty() ? "" : " > ") + std::to_string(l.a.rows) + " (" + std::to_string(l.a.nonzeros()) +
              ")";
    return text;
  }
  int coarsest_unknowns() const { return levels_.back().a.rows; }
  double operator_complexity() const {
    double total = 0.0;
    for (const Level& l : levels_) total += double(l.a.nonzeros());
    return total / double(levels_.front().a.nonzeros());
  }

  // x = M^-1 b: one V-cycle from a zero guess on the finest level (two columns).
  void apply(const double* b, double* x) {
    Stopwatch clock;
    cycle(0, b, x);
    apply_ms += clock.ms();
  }
  double apply_ms = 0.0;  // time spent in apply()

 private:
  void cycle(size_t l, const double* b, double* x) {
    Level& level = levels_[l];
    const int n = level.a.rows;
    if (l + 1 == levels_.size()) {
      for (int i = 0; i < n; ++i) coarse_rhs_(i, 0) = b[2 * i], coarse_rhs_(i, 1) = b[2 * i + 1];
      const Eigen::MatrixXd solution = lu_.solve(coarse_rhs_);
      for (int i = 0; i < n; ++i) x[2 * i] = solution(i, 0), x[2 * i + 1] = solution(i, 1);
      return;
    }
    if (!level.pt.start.empty()) return block_cycle(l, b, x);
    const CsrRef& a = level.a;
    const Csr& p = level.p;
    const int* diagonal_at = level.diagonal_at.data();
    const double* inv_diag = level.inv_diag.data();
    // Pre-smoothing from x = 0: the first forward sweep sees only the strictly lower part
    // (x_j = 0 for j > i), and right after it row i's residual is exactly
    // -sum_{j > i} a_ij x_j (the lower part and the diagonal are satisfied by the update).
    // Sweep and residual together read the matrix once.
    const int pre = options_.pre_smoothing;
    if (pre >= 1) {
      for (int i = 0; i < n; ++i) {
        Pair r = load_pair(b + 2 * size_t(i));
        for (int e = a.start[i]; e < diagonal_at[i]; ++e)
          r -= a.value[e] * load_pair(x + 2 * size_t(a.column[e]));
        store_pair(x + 2 * size_t(i), r * inv_diag[i]);
      }
    } else {
      std::fill(x, x + 2 * size_t(n), 0.0);
    }
    for (int s = 1; s < pre; ++s) gauss_seidel<true>(a, inv_diag, b, x);
    // Coarse right-hand side R (b - A x) with R = P^T D^-1, the residual scattered row by row.
    Level& next = levels_[l + 1];
    std::fill(next.b.begin(), next.b.end(), 0.0);
    for (int i = 0; i < n; ++i) {
      Pair r;
      int e = a.start[i];
      if (pre == 1) {
        r = Pair{0.0, 0.0};
        e = diagonal_at[i] + 1;
      } else {
        r = load_pair(b + 2 * size_t(i));
      }
      for (; e < a.start[i + 1]; ++e) r -= a.value[e] * load_pair(x + 2 * size_t(a.column[e]));
      r *= inv_diag[i];
      for (int f = p.start[i]; f < p.start[i + 1]; ++f) {
        double* to = next.b.data() + 2 * size_t(p.column[f]);
        store_pair(to, load_pair(to) + p.value[f] * r);
      }
    }
    cycle(l + 1, next.b.data(), next.x.data());
    for (int i = 0; i < n; ++i) {
      Pair correction = {0.0, 0.0};
      for (int f = p.start[i]; f < p.start[i + 1]; ++f)
        correction += p.value[f] * load_pair(next.x.data() + 2 * size_t(p.column[f]));
      store_pair(x + 2 * size_t(i), load_pair(x + 2 * size_t(i)) + correction);
    }
    for (int s = 0; s < options_.post_smoothing; ++s) gauss_seidel<false>(a, inv_diag, b, x);
  }

  // The cycle of a level smoothed in blocks (see kSmoothBlockRows): the same steps as cycle().
  void block_cycle(size_t l, const double* b, double* x) {
    Level& level = levels_[l];
    const CsrRef& a = level.a;
    const int n = a.rows;
    const int* diagonal_at = level.diagonal_at.data();
    const double* inv_diag = level.inv_diag.data();
    double* scratch = level.scratch.data();
    const float* a_value = level.a_value.data();
    const float* p_value = level.p_value.data();
    const float* pt_value = level.pt_value.data();
    const size_t blocks = size_t((n + kSmoothBlockRows - 1) / kSmoothBlockRows);
    auto each_block = [&](auto&& body) {
      parallel_for(
          blocks,
          [&](size_t begin, size_t end) {
            for (size_t k = begin; k < end; ++k)
              body(int(k) * kSmoothBlockRows, std::min(n, int(k + 1) * kSmoothBlockRows));
          },
          1);
    };
    // One sweep (forward or backward) from x: within the block the newest values, elsewhere
    // the values before the sweep (copied to scratch first).
    auto sweep = [&](bool forward) {
      std::copy(x, x + 2 * size_t(n), scratch);
      each_block([&](int lo, int hi) {
        for (int k = 0; k < hi - lo; ++k) {
          const int i = forward ? lo + k : hi - 1 - k;
          Pair r = load_pair(b + 2 * size_t(i));
          for (int e = a.start[i]; e < a.start[i + 1]; ++e) {
            const int j = a.column[e];
            r -= double(a_value[e]) * load_pair((j >= lo && j < hi ? x : scratch) + 2 * size_t(j));
          }
          store_pair(x + 2 * size_t(i), load_pair(x + 2 * size_t(i)) + r * inv_diag[i]);
        }
      });
    };
    const int pre = options_.pre_smoothing;
    if (pre >= 1) {
      // From x = 0: within the block only the lower part counts (other blocks are 0 before).
      each_block([&](int lo, int hi) {
        for (int i = lo; i < hi; ++i) {
          Pair r = load_pair(b + 2 * size_t(i));
          int e = a.start[i];
          while (a.column[e] < lo) ++e;
          for (; e < diagonal_at[i]; ++e) r -= double(a_value[e]) * load_pair(x + 2 * size_t(a.column[e]));
          store_pair(x + 2 * size_t(i), r * inv_diag[i]);
        }
      });
    } else {
      std::fill(x, x + 2 * size_t(n), 0.0);
    }
    for (int s = 1; s < pre; ++s) sweep(true);
    // The scaled residual D^-1 (b - A x) into scratch; after one sweep from zero a row's own
    // block's lower part and diagonal are satisfied, which leaves the other blocks' lower part
    // and the upper part.
    each_block([&](int lo, int hi) {
      for (int i = lo; i < hi; ++i) {
        Pair r;
        if (pre == 1) {
          r = Pair{0.0, 0.0};
          for (int e = a.start[i]; e < a.start[i + 1] && a.column[e] < lo; ++e)
            r -= double(a_value[e]) * load_pair(x + 2 * size_t(a.column[e]));
          for (int e = diagonal_at[i] + 1; e < a.start[i + 1]; ++e)
            r -= double(a_value[e]) * load_pair(x + 2 * size_t(a.column[e]));
        } else {
          r = load_pair(b + 2 * size_t(i));
          for (int e = a.start[i]; e < a.start[i + 1]; ++e)
            r -= double(a_value[e]) * load_pair(x + 2 * size_t(a.column[e]));
        }
        store_pair(scratch + 2 * size_t(i), r * inv_diag[i]);
      }
    });
    // Coarse right-hand side P^T (D^-1 r), gathered per coarse row.
    Level& next = levels_[l + 1];
    const Csr& pt = level.pt;
    for_rows(size_t(pt.rows), [&](size_t c) {
      Pair sum = {0.0, 0.0};
      for (int f = pt.start[c]; f < pt.start[c + 1]; ++f)
        sum += double(pt_value[f]) * load_pair(scratch + 2 * size_t(pt.column[f]));
      store_pair(next.b.data() + 2 * c, sum);
    });
    cycle(l + 1, next.b.data(), next.x.data());
    const Csr& p = level.p;
    for_rows(size_t(n), [&](size_t i) {
      Pair correction = {0.0, 0.0};
      for (int f = p.start[i]; f < p.start[i + 1]; ++f)
        correction += double(p_value[f]) * load_pair(next.x.data() + 2 * size_t(p.column[f]));
      store_pair(x + 2 * i, load_pair(x + 2 * i) + correction);
    });
    for (int s = 0; s < options_.post_smoothing; ++s) sweep(false);
  }

  AmgOptions options_;
  std::string failed_;
  std::vector<Level> levels_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
  Eigen::MatrixXd coarse_rhs_;
};

// |A|_inf: the largest absolute row sum.
double max_row_sum(const CsrRef& a) {
  double norm = 0.0;
  for (int i = 0; i < a.rows; ++i) {
    double s = 0.0;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) s += std::abs(a.value[e]);
    norm = std::max(norm, s);
  }
  return norm;
}

// ---- the Krylov vectors' passes, on the host threads --------------------------------------
// Two-column vectors of n rows (2 n doubles, row-interleaved). A sum over the rows is taken per
// block of kBlockRows rows and the blocks' sums are added in block order, so it is the same for
// every thread count (issue 22: results do not depend on --threads).
constexpr size_t kBlockRows = 8192;

size_t block_count(size_t n) {
  return (n + kBlockRows - 1) / kBlockRows;
}

// body(block, first row, end row) for every block, the blocks shared out over the host threads.
template <class Body>
void for_blocks(size_t n, Body&& body) {
  parallel_for(
      block_count(n),
      [&](size_t begin, size_t end) {
        for (size_t k = begin; k < end; ++k) body(k, k * kBlockRows, std::min(n, (k + 1) * kBlockRows));
      },
      4);
}

// The sum over rows [begin, end) of x_i * y_i per column (two accumulators per column, so the
// additions do not wait on each other).
inline Pair block_dot(const double* x, const double* y, size_t begin, size_t end) {
  Pair s0 = {0.0, 0.0}, s1 = {0.0, 0.0};
  size_t i = begin;
  for (; i + 2 <= end; i += 2) {
    s0 += load_pair(x + 2 * i) * load_pair(y + 2 * i);
    s1 += load_pair(x + 2 * i + 2) * load_pair(y + 2 * i + 2);
  }
  if (i < end) s0 += load_pair(x + 2 * i) * load_pair(y + 2 * i);
  return s0 + s1;
}

// Per-column dot products of x and y.
void dot2(const double* x, const double* y, size_t n, double& d0, double& d1) {
  std::vector<Pair> partial(block_count(n));
  for_blocks(n, [&](size_t k, size_t begin, size_t end) { partial[k] = block_dot(x, y, begin, end); });
  Pair s = {0.0, 0.0};
  for (const Pair& p : partial) s += p;
  d0 = s[0], d1 = s[1];
}

// The largest |v_i| (a maximum: the same for any split).
double max_abs(const HugeVector<double>& v) {
  std::vector<double> partial(block_count(v.size() / 2), 0.0);
  for_blocks(v.size() / 2, [&](size_t k, size_t begin, size_t end) {
    double m = 0.0;
    for (size_t i = 2 * begin; i < 2 * end; ++i) m = std::max(m, std::abs(v[i]));
    partial[k] = m;
  });
  double m = 0.0;
  for (double p : partial) m = std::max(m, p);
  return m;
}

// One classical Gram-Schmidt step of the Arnoldi process, both columns: h_i = <w, v_i> for
// i < count in one pass over w and the basis, then w -= sum_i h_i v_i and |w|^2 in a second
// (modified Gram-Schmidt makes 2 passes per basis vector: twice the memory traffic, which
// was half of the solve at 1M unknowns). The right-preconditioned operator is well
// conditioned (a V-cycle per step), where classical Gram-Schmidt keeps the basis as
// orthogonal as the modified one; the true residual at every restart decides convergence
// either way. Columns not `active` get h = 0.
void orthogonalize(double* w, const std::vector<HugeVector<double>>& basis, int count, size_t n,
                   const bool active[2], std::vector<Pair>& h, Pair& norm2) {
  const size_t blocks = block_count(n);
  std::vector<Pair> partial(blocks * size_t(count));
  for_blocks(n, [&](size_t k, size_t begin, size_t end) {
    for (int i = 0; i < count; ++i) partial[k * count + i] = block_dot(w, basis[i].data(), begin, end);
  });
  h.assign(size_t(count), Pair{0.0, 0.0});
  for (size_t k = 0; k < blocks; ++k)
    for (int i = 0; i < count; ++i) h[i] += partial[k * count + i];
  const Pair mask = {active[0] ? 1.0 : 0.0, active[1] ? 1.0 : 0.0};
  for (Pair& d : h) d *= mask;
  std::vector<Pair> norm_partial(blocks);
  for_blocks(n, [&](size_t k, size_t begin, size_t end) {
    for (int i = 0; i < count; ++i) {
      const double* v = basis[i].data();
      const Pair d = h[i];
      for (size_t r = begin; r < end; ++r)
        store_pair(w + 2 * r, load_pair(w + 2 * r) - d * load_pair(v + 2 * r));
    }
    norm_partial[k] = block_dot(w, w, begin, end);
  });
  norm2 = Pair{0.0, 0.0};
  for (const Pair& p : norm_partial) norm2 += p;
}

// Givens rotation (c, s) that zeroes b in (a, b).
void givens(double a, double b, double& c, double& s) {
  if (b == 0.0) {
    c = 1.0, s = 0.0;
  } else {
    const double h = std::hypot(a, b);
    c = a / h, s = b / h;
  }
}

}  // namespace

AmgReport amg_solve(std::span<double> x_u, std::span<double> x_v, const CsrMatrixView& view,
                    std::span<const double> b_u, std::span<const double> b_v, const AmgOptions& options) {
  const int n = view.rows;
  if (n < 0 || view.row_start.size() != size_t(n) + 1 || x_u.size() != size_t(n) || x_v.size() != size_t(n) ||
      b_u.size() != size_t(n) || b_v.size() != size_t(n))
    throw InputError("amg_solve: the matrix has " + std::to_string(n) +
                     " rows, but the row starts, solution or right-hand sides do not have that size");
  if (view.column.size() != view.value.size() || size_t(view.row_start[n]) != view.value.size())
    throw InputError("amg_solve: the matrix's column and value arrays do not match its row starts");
  if (options.restart < 1 || options.max_iterations < 0 || options.coarsest_size < 1 ||
      options.max_levels < 1)
    throw InputError("amg_solve: restart, coarsest_size and max_levels must be >= 1, max_iterations >= 0");
  AmgReport report;
  if (n == 0) {
    report.converged = true;
    return report;
  }
  const CsrRef a{n, n, view.row_start.data(), view.column.data(), view.value.data()};
  for (int e = 0; e < int(a.nonzeros()); ++e)
    if (a.column[e] < 0 || a.column[e] >= n)
      throw InputError("amg_solve: entry " + std::to_string(e) + " has column " +
                       std::to_string(a.column[e]) + " outside the " + std::to_string(n) + " columns");
  {
    const HugeVector<double> d = diagonal(a);
    for (int i = 0; i < n; ++i)
      if (!(d[i] > 0.0))
        throw InputError("amg_solve: row " + std::to_string(i) + " has diagonal " + std::to_string(d[i]) +
                         " (AMG needs a positive diagonal)");
  }

  Stopwatch setup_clock;
  Hierarchy hierarchy(a, options);
  report.setup_ms = setup_clock.ms();
  report.levels = hierarchy.levels();
  report.coarsest_unknowns = hierarchy.coarsest_unknowns();
  report.operator_complexity = hierarchy.operator_complexity();
  report.failure = hierarchy.failure();
  if (!report.failure.empty()) return report;
  const bool verbose = std::getenv("MESHWAVE_AMG_PROFILE") != nullptr;
  if (verbose)
    progress("amg", "setup " + std::to_string(report.setup_ms) + " ms, levels " + hierarchy.describe());
  const bool trace =
      std::getenv("MESHWAVE_AMG_PROFILE") && std::string(std::getenv("MESHWAVE_AMG_PROFILE")) == "2";

  Stopwatch solve_clock;
  const size_t n2 = size_t(n) * 2;
  HugeVector<double> b(n2), x(n2), r(n2), z(n2);
  bool zero_guess = true;
  for (int i = 0; i < n; ++i) {
    b[2 * i] = b_u[i], b[2 * i + 1] = b_v[i];
    x[2 * i] = x_u[i], x[2 * i + 1] = x_v[i];
    zero_guess = zero_guess && x_u[i] == 0.0 && x_v[i] == 0.0;
  }
  const double a_norm = max_row_sum(a), b_norm = max_abs(b);
  // Row equilibration S = diag(sum_j |a_ij|): GMRES minimizes |S^-1 r| and the stop test is
  // on S^-1 A x = S^-1 b. Rows of huge weight (a vertex nearly on an opposite edge) would
  // otherwise dominate both the 2-norm and |A|_inf, and the other rows stop short (1e-9 uv
  // error on mannequin-devil at 1e-14).
  HugeVector<double> row_scale(static_cast<size_t>(n)), inv_row_scale(static_cast<size_t>(n));
  double scaled_b_norm = 0.0;
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int e = a.start[i]; e < a.start[i + 1]; ++e) sum += std::abs(a.value[e]);
    row_scale[i] = sum;
    inv_row_scale[i] = 1.0 / sum;
    scaled_b_norm = std::max({scaled_b_norm, std::abs(b[2 * i]) / sum, std::abs(b[2 * i + 1]) / sum});
  }
  // t = S v (two columns), or S^-1 v.
  auto scale_rows = [&](const HugeVector<double>& scale, const double* v, double* t) {
    for_rows(size_t(n), [&](size_t i) { store_pair(t + 2 * i, load_pair(v + 2 * i) * scale[i]); });
  };
  HugeVector<double> t(n2);
  if (zero_guess && options.max_iterations > 0) {
    hierarchy.apply(b.data(), x.data());
    ++report.iterations;
  }

  const int m = options.restart;
  std::vector<HugeVector<double>> basis;         // Arnoldi vectors (two columns each), grown on demand
  std::vector<Pair> projections;                 // one Arnoldi step's <w, v_i>, both columns
  double multiply_ms = 0, orthogonalize_ms = 0;  // for MESHWAVE_AMG_PROFILE
  // Per column: Hessenberg matrix (column-major, (m + 1) x m), rotations, rotated rhs.
  std::vector<double> hessenberg[2], cs[2], sn[2], g[2];
  for (int c = 0; c < 2; ++c) {
    hessenberg[c].assign(size_t(m + 1) * m, 0.0);
    cs[c].assign(m, 0.0);
    sn[c].assign(m, 0.0);
    g[c].assign(m + 1, 0.0);
  }
  auto h_at = [&](int c, int row, int col) -> double& { return hessenberg[c][size_t(col) * (m + 1) + row]; };

  double inner_scale = std::sqrt(double(n));
  double previous_scaled = std::numeric_limits<double>::infinity();
  // Progress: the residual's fall from the first restart's towards the tolerance, on a log scale.
  ProgressMeter meter("parameterize", "solving for " + std::to_string(n) + " interior vertices", 1.0, "", 1);
  double first_scaled = 0;
  auto solved_share = [&](double scaled) {
    if (!(first_scaled > options.tolerance) || !(scaled > 0)) return 0.0;
    return std::log(first_scaled / scaled) / std::log(first_scaled / options.tolerance);
  };
  for (;;) {
    residual2(a, b.data(), x.data(), r.data());
    const double x_norm = max_abs(x);
    report.residual = max_abs(r) / (a_norm * x_norm + b_norm + 1e-300);
    scale_rows(inv_row_scale, r.data(), r.data());
    const double scaled = max_abs(r) / (x_norm + scaled_b_norm + 1e-300);  // |S^-1 A|_inf = 1
    if (first_scaled == 0) first_scaled = scaled;
    meter.update(solved_share(scaled));
    if (scaled <= options.tolerance && report.residual <= options.tolerance) {
      report.converged = true;
      break;
    }
    if (report.iterations >= options.max_iterations) break;
    // Stagnation (e.g. cotangent weights, no M-matrix): less than 2x over a whole restart
    // cycle; UMFPACK will do better than more of the same.
    if (scaled > 0.5 * previous_scaled) break;
    previous_scaled = scaled;
    // Inner stop on GMRES's 2-norm estimate: the root mean square residual at most the
    // tolerance (|r_c|_2 <= tolerance (|A| |X| + |B|) sqrt(n)); the restart's true max-norm
    // residual decides (the 2-norm bound itself sits below rounding's floor at 100k unknowns).
    // When a cycle ends on the estimate but the true residual misses, the next one aims 10x lower.
    const double target = options.tolerance * (x_norm + scaled_b_norm) * inner_scale;
    inner_scale = std::max(1.0, inner_scale * 0.1);
    double beta[2];
    dot2(r.data(), r.data(), size_t(n), beta[0], beta[1]);
    bool active[2];
    int steps[2] = {0, 0};
    if (basis.empty()) basis.emplace_back(n2);
    for (int c = 0; c < 2; ++c) {
      beta[c] = std::sqrt(beta[c]);
      active[c] = beta[c] > target;
      std::fill(g[c].begin(), g[c].end(), 0.0);
      g[c][0] = beta[c];
    }
    {
      const double s0 = active[0] ? 1.0 / beta[0] : 0.0, s1 = active[1] ? 1.0 / beta[1] : 0.0;
      HugeVector<double>& v0 = basis[0];
      const Pair s01 = {s0, s1};
      for_rows(size_t(n),
               [&](size_t i) { store_pair(v0.data() + 2 * i, load_pair(r.data() + 2 * i) * s01); });
    }
    for (int j = 0; j < m && (active[0] || active[1]) && report.iterations < options.max_iterations; ++j) {
      scale_rows(row_scale, basis[j].data(), t.data());
      hierarchy.apply(t.data(), z.data());
      ++report.iterations;
      if (int(basis.size()) < j + 2) basis.emplace_back(n2);
      HugeVector<double>& w = basis[j + 1];
      Stopwatch tm;
      multiply2(a, z.data(), w.data());
      scale_rows(inv_row_scale, w.data(), w.data());
      multiply_ms += tm.ms();
      tm.reset();
      // Classical Gram-Schmidt against v_0..v_j, both columns.
      Pair norm2;
      orthogonalize(w.data(), basis, j + 1, size_t(n), active, projections, norm2);
      orthogonalize_ms += tm.ms();
      for (int i = 0; i <= j; ++i) h_at(0, i, j) = projections[i][0], h_at(1, i, j) = projections[i][1];
      double norm[2] = {norm2[0], norm2[1]};
      double scale[2];
      for (int c = 0; c < 2; ++c) {
        norm[c] = std::sqrt(norm[c]);
        scale[c] = active[c] && norm[c] > 0.0 ? 1.0 / norm[c] : 0.0;
        if (!active[c]) continue;
        h_at(c, j + 1, j) = norm[c];
        for (int i = 0; i < j; ++i) {  // earlier rotations
          const double t = cs[c][i] * h_at(c, i, j) + sn[c][i] * h_at(c, i + 1, j);
          h_at(c, i + 1, j) = -sn[c][i] * h_at(c, i, j) + cs[c][i] * h_at(c, i + 1, j);
          h_at(c, i, j) = t;
        }
        givens(h_at(c, j, j), h_at(c, j + 1, j), cs[c][j], sn[c][j]);
        h_at(c, j, j) = cs[c][j] * h_at(c, j, j) + sn[c][j] * h_at(c, j + 1, j);
        h_at(c, j + 1, j) = 0.0;
        g[c][j + 1] = -sn[c][j] * g[c][j];
        g[c][j] = cs[c][j] * g[c][j];
        steps[c] = j + 1;
        if (trace && c == 0)
          std::fprintf(stderr, "  it %d: %.3e (target %.3e)\n", report.iterations, std::abs(g[c][j + 1]),
                       target);
        if (c == 0)
          meter.update(
              solved_share(std::abs(g[c][j + 1]) / ((x_norm + scaled_b_norm) * std::sqrt(double(n)))));
        if (std::abs(g[c][j + 1]) <= target || norm[c] == 0.0) active[c] = false;
      }
      const Pair w_scale = {scale[0], scale[1]};
      for_rows(size_t(n),
               [&](size_t i) { store_pair(w.data() + 2 * i, load_pair(w.data() + 2 * i) * w_scale); });
    }
    // x += M^-1 (V y), y solving each column's triangular system.
    // y per column (0 beyond its own steps), then r = V y in one pass over the basis.
    const int most_steps = std::max(steps[0], steps[1]);
    std::vector<Pair> y(size_t(most_steps), Pair{0.0, 0.0});
    for (int c = 0; c < 2; ++c)
      for (int i = steps[c] - 1; i >= 0; --i) {
        double s = g[c][i];
        for (int k = i + 1; k < steps[c]; ++k) s -= h_at(c, i, k) * y[k][c];
        y[i][c] = h_at(c, i, i) != 0.0 ? s / h_at(c, i, i) : 0.0;
      }
    if (steps[0] == 0 && steps[1] == 0) break;  // nothing to add (no iteration left)
    for_rows(size_t(n), [&](size_t row) {
      Pair sum = {0.0, 0.0};
      for (int i = 0; i < most_steps; ++i) sum += y[i] * load_pair(basis[i].data() + 2 * row);
      store_pair(r.data() + 2 * row, sum);
    });
    scale_rows(row_scale, r.data(), t.data());
    hierarchy.apply(t.data(), z.data());
    for_rows(size_t(n), [&](size_t row) {
      store_pair(x.data() + 2 * row, load_pair(x.data() + 2 * row) + load_pair(z.data() + 2 * row));
    });
  }
  for (int i = 0; i < n; ++i) x_u[i] = x[2 * i], x_v[i] = x[2 * i + 1];
  report.solve_ms = solve_clock.ms();
  if (verbose)
    progress("amg", "solve " + std::to_string(report.solve_ms) + " ms (V-cycles " +
                        std::to_string(hierarchy.apply_ms) + " ms, A z " + std::to_string(multiply_ms) +
                        " ms, Gram-Schmidt " + std::to_string(orthogonalize_ms) + " ms), " +
                        std::to_string(report.iterations) + " iterations, residual " +
                        std::to_string(report.residual));
  return report;
}

}  // namespace meshwave::param
