// Algebraic multigrid preconditioned GMRES for the parameterization's interior Tutte system
// (parameterize.h): a sparse, non-symmetric M-matrix (positive mean-value weights, boundary
// eliminated) with two right-hand sides, u and v, solved in one pass.
//
// Method (all our own code; no AMG package of Debian 12 comes without MPI):
// - Hierarchy: smoothed aggregation, Vanek, Mandel & Brezina 1996 ("Algebraic multigrid by
//   smoothed aggregation for second and fourth order elliptic problems", Computing 56):
//   strength of connection |a_ij| >= theta sqrt(|a_ii a_jj|) (their Eq. 3.2 with the
//   drop tolerance theta), the three-phase greedy aggregation of their §3, the piecewise-
//   constant tentative prolongator, smoothed by one damped Jacobi step on the filtered
//   matrix (weak entries lumped into the diagonal, so constants keep their image),
//   P = (I - omega D_F^-1 A_F) P_tent with omega = (4/3) / rho, rho the Gershgorin bound of
//   D_F^-1 A_F; Galerkin coarse operators A_c = P^T A P (R = P^T also for this non-symmetric
//   A); a direct LU (Eigen SparseLU) on the coarsest level.
// - Cycle: a V-cycle with forward Gauss-Seidel pre-smoothing and backward Gauss-Seidel post-
//   smoothing, used as a fixed linear right preconditioner M^-1. Levels of at least 65,536
//   rows are smoothed in blocks on the host threads and read A's, P's and P^T's values in
//   single precision there (M^-1 is then the V-cycle of a matrix within 6e-8 of A; the sums,
//   the vectors and GMRES stay double).
// - Krylov: restarted GMRES(m) (Saad & Schultz 1986) right-preconditioned, on the row-
//   equilibrated system S^-1 A x = S^-1 b (S = diag of the absolute row sums), minimizing
//   |S^-1 (b - A M^-1 y)|_2; the two columns run in lockstep (each has its own Arnoldi basis
//   and Givens rotations) so one matrix and hierarchy traversal serves u and v together.
// - Stop, from the true residual at every restart: the relative max-norm residual
//   |A X - B|_inf / (|A|_inf |X|_inf + |B|_inf) over both columns (the figure parameterize()
//   reports for every solver) and the same of the equilibrated system both at most
//   `tolerance` (the second keeps rows of huge weight, a vertex nearly on an opposite edge,
//   from hiding the others' residual); not converged when the iterations run out or a
//   restart cycle gains less than 2x (stagnation).
// - Two-column kernels use SSE2 pairs (x86-64 baseline); Gauss-Seidel from a zero guess and
//   the residual after it read the matrix once together (lower part, then upper part).
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace meshwave::param {

struct AmgOptions {
  // Strength-of-connection drop tolerance theta: off-diagonal a_ij is strong when
  // |a_ij| >= theta sqrt(|a_ii a_jj|), theta halved on every coarser level (Vanek et al.).
  // Measured at 100k (grid / bumpy / sliver): 0.08 took 21 / 21 / 23 iterations, 0.04
  // 24 / 22 / 22, 0.16 17 / 27 / 48, 0.25 stalled the coarsening.
  double strength_threshold = 0.08;
  // Stop coarsening at this many unknowns (or fewer) and factor that level directly.
  int coarsest_size = 400;
  // Most levels of the hierarchy (the finest included).
  int max_levels = 16;
  // Gauss-Seidel sweeps before (forward) and after (backward) the coarse correction.
  int pre_smoothing = 1;
  int post_smoothing = 1;
  // Target relative max-norm residual (see above). 1e-14 kept uv within 3e-12 of UMFPACK's on
  // every bench mesh at 100k and 1M vertices and within 1e-12 on the real discs (1e-12 gave
  // 2.7e-10 at 100k already: the error grows with the mesh size for the same residual;
  // docs/BENCHMARKS.md, Parameterization).
  double tolerance = 1e-14;
  // Most GMRES iterations (preconditioner applications) over all restarts.
  int max_iterations = 60;
  // GMRES restart length m (Krylov vectors kept per column). 10 took at most one iteration
  // more than 30 here and keeps 11 two-column vectors instead of 31 (fresh memory is slow).
  int restart = 10;
};

// What amg_solve() did.
struct AmgReport {
  bool converged = false;            // residual <= options.tolerance
  int iterations = 0;                // GMRES iterations (V-cycles) taken, all restarts
  double residual = 0.0;             // the final relative max-norm residual (true, not estimated)
  int levels = 0;                    // hierarchy levels, the finest included
  int coarsest_unknowns = 0;         // size of the directly factored level
  double operator_complexity = 0.0;  // sum of nonzeros over all levels / nonzeros of A
  double setup_ms = 0.0;             // hierarchy construction (wall)
  double solve_ms = 0.0;             // GMRES (wall)
  std::string failure;               // non-empty when no usable hierarchy was built (not converged)
};

// A square matrix in compressed-row form. Every row holds its diagonal entry; column order
// within a row is free.
struct CsrMatrixView {
  int rows = 0;
  std::span<const int> row_start;  // rows + 1
  std::span<const int> column;
  std::span<const double> value;
};

// Solves A X = B for the two columns X = (x_u, x_v), B = (b_u, b_v). x_u and x_v hold an
// initial guess on entry (all zero: none; the first V-cycle then gives one) and the solution
// on return, also when the solve did not converge: the caller must check
// AmgReport::converged (parameterize() falls back to UMFPACK). Throws InputError when the
// spans' sizes do not fit A or A has a non-positive diagonal entry.
AmgReport amg_solve(std::span<double> x_u, std::span<double> x_v, const CsrMatrixView& a,
                    std::span<const double> b_u, std::span<const double> b_v, const AmgOptions& options = {});

}  // namespace meshwave::param
