// Step 1 of the pipeline (paper §2, step 1; DESIGN.md §1): a bijective map P of a
// disc mesh onto the unit square [0,1]^2.
//
// Interior vertices solve the Tutte system  sum_j w_ij (u_i - u_j) = 0  (Tutte 1963)
// with Floater's mean-value weights w_ij = (tan(a_ij/2) + tan(b_ij/2)) / |x_i - x_j|
// (Floater 2003, Eq. 3.4; positive, so the map is a bijection onto the convex square),
// or uniform / cotangent weights (cotangent can be negative: flips are counted, not
// hidden). Boundary vertices go onto the perimeter by arc length, four corner vertices
// onto the square's corners. `stretch` refines the mean-value map by Yoshizawa, Belyaev
// & Seidel 2004 ("A fast and simple stretch-minimizing mesh parameterization", Eq. 5:
// w_ij <- w_ij / sigma(v_j)), reporting Sander et al. 2001's L2 stretch before/after.
//
// Solve (Solver): by default algebraic multigrid (smoothed aggregation, Vanek, Mandel &
// Brezina 1996) preconditioned GMRES on the interior M-matrix, both uv columns at once, to a
// relative residual of 1e-14 (host/param/amg.h); UMFPACK when it does not converge. Measured
// here (docs/BENCHMARKS.md, Parameterization): 2-2.6x faster than UMFPACK at 100k vertices and
// 3.6-4.4x at 1M, uv within 3e-12 of UMFPACK's on every bench mesh kind.
//
// Ears (DESIGN.md §1): an interior edge joining two boundary vertices that land on the
// same side of the square encloses a zero-area region. With automatic corners a corner is
// moved into such an edge's boundary arc (so the ear's tip becomes a corner); with given
// corners that leave one, parameterize() throws an InputError naming the edge.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec2.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "host/common/enum_names.h"
#include "host/common/timings.h"
#include "host/mesh/mesh.h"
#include "host/param/amg.h"

namespace meshwave::param {

// Interior weights of the Tutte system.
enum class Method {
  mean_value,  // Floater's mean-value weights (default; never flips)
  uniform,     // w_ij = 1 (Tutte's barycentric map; never flips)
  cotangent,   // discrete harmonic (cot a + cot b)/2; may be negative and flip
  stretch,     // mean-value, then Yoshizawa 2004 stretch-minimizing reweighting
};
// The names a user types (host/pipeline/option_names.h parses them).
inline constexpr EnumName<Method> kMethodNames[] = {{Method::mean_value, "meanvalue"},
                                                    {Method::uniform, "uniform"},
                                                    {Method::cotangent, "cotangent"},
                                                    {Method::stretch, "stretch"}};
const char* to_string(Method method);

// Linear solver for the (non-symmetric) Tutte system.
enum class Solver {
  umfpack,          // SuiteSparse UMFPACK (symmetric strategy, AMD or METIS ordering, no
                    // iterative refinement, huge-page memory)
  eigen_sparse_lu,  // Eigen's own SparseLU (COLAMD); for comparison
  amg,              // default: smoothed-aggregation AMG preconditioned GMRES (host/param/amg.h),
                    // 2-4x faster than UMFPACK at 100k-1M vertices, same uv to < 3e-12; falls
                    // back to UMFPACK (said on stderr and in Parameterization) when it does not
                    // converge
};
inline constexpr EnumName<Solver> kSolverNames[] = {
    {Solver::amg, "amg"}, {Solver::umfpack, "umfpack"}, {Solver::eigen_sparse_lu, "sparselu"}};
const char* to_string(Solver solver);

// Fill-reducing ordering of UMFPACK's factorization (the answer is the same to rounding).
enum class Ordering {
  amd,                // approximate minimum degree of A + A^T (default: fastest in total here)
  nested_dissection,  // METIS nested dissection: 2.8x fewer flops at 1M vertices, but METIS
                      // itself takes about as long as the flops it saves (docs/BENCHMARKS.md)
};

struct ParameterizeOptions {
  // Interior weights.
  Method method = Method::mean_value;
  // Corner vertices (indices into Mesh::positions) mapped to (0,0), (1,0), (1,1), (0,1); they
  // must be boundary vertices in boundary (counter-clockwise) order. Unset: automatic, the
  // boundary cut into four arcs of equal length starting at the lowest-index boundary vertex.
  std::optional<std::array<uint32_t, 4>> corners;
  // Linear solver.
  Solver solver = Solver::amg;
  // UMFPACK only (also the AMG fallback): the fill-reducing ordering.
  Ordering ordering = Ordering::amd;
  // AMG only: the hierarchy, cycle and stopping residual.
  AmgOptions amg;
  // `stretch` only: the most reweighting rounds (it stops earlier when stretch stops falling).
  int stretch_iterations = 10;
};

struct Parameterization {
  std::vector<glm::dvec2> uv;       // one per vertex of the mesh, in [0,1]^2
  std::array<uint32_t, 4> corners;  // vertices at (0,0), (1,0), (1,1), (0,1)
  std::vector<uint32_t> boundary;   // the boundary loop, counter-clockwise, from corners[0]
  Method method = Method::mean_value;
  // Checks of the result (every result is checked; nothing here is assumed):
  int flipped = 0;                  // triangles with signed uv area <= 0 (degenerate included)
  double uv_area_sum = 0.0;         // sum of signed uv triangle areas (1 for a bijection)
  double boundary_offset = 0.0;     // largest distance of a boundary vertex from the perimeter
  double residual = 0.0;            // relative max-norm residual of the last linear solve
  Solver solver = Solver::umfpack;  // the solver that gave the last solve's answer
  int solver_iterations = 0;        // AMG: GMRES iterations of the last solve (0 for LU)
  bool solver_fell_back = false;    // AMG did not converge in some solve; UMFPACK solved it
  double stretch_l2 = 0.0;          // Sander L2 stretch of the result (1 = best possible)
  double stretch_l2_initial = 0.0;  // the same of the mean-value start (= stretch_l2 unless stretch)
  int stretch_rounds = 0;           // reweighting rounds taken (stretch only)
  int corners_moved = 0;            // automatic corners moved to resolve ears
};

// Parameterizes a disc mesh. Throws TopologyError when the mesh is not a disc (the message
// says why), InputError for bad corners or fewer than four boundary vertices, SolverError
// when the linear solve fails. With `times`, adds its wall time to stage "parameterize".
Parameterization parameterize(const Mesh& mesh, const ParameterizeOptions& options = {},
                              StageTimes* times = nullptr);

// Signed area of triangle t in uv (positive when counter-clockwise).
double signed_uv_area(std::span<const glm::dvec2> uv, const glm::uvec3& t);

// Sander et al. 2001 L2 stretch of the map mesh -> uv, normalized so that 1 is the
// minimum (a map that is a similarity up to a global scale); infinity when a triangle is
// degenerate or flipped in uv.
double sander_l2_stretch(const Mesh& mesh, std::span<const glm::dvec2> uv);

}  // namespace meshwave::param
