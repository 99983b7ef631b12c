// The fold guard of inverse sampling (paper §2 step 7, x'_k = x_k + d(u_k);
// DESIGN.md "Inverse sampling"; issue 14).
//
// The displacement d is a smooth field on the sampling grid, but each vertex
// reads it at one point. Where the mesh and the grid resolve the surface at
// different scales (triangles much smaller than a grid cell where the
// parameterization is compressed, or much larger than one where it is
// coarse), that point sampling aliases: neighbouring vertices get
// displacements that differ by more than their distance, and faces fold.
// Measured on mannequin-devil (smooth-details=2, N = 256): 3.2 % of the
// faces turned past 90 degrees, every one of them in a region whose
// triangles are a few percent of the median's area (docs/FILTERS.md).
//
// The guard treats the per-vertex displacement as what it should be, a field
// that is smooth at the mesh's own scale, and lowpasses it there, only where
// it folds or nearly does (a face turned past 45 degrees by default: the
// issue's second bar; a filter that rounds a crease turns faces less than
// that on the meshes measured): every vertex of such a face and its ring replace their
// displacement by the mean of their own and their neighbours' (a Jacobi
// sweep of the uniform Laplacian on d, never on positions), round after
// round, each round on the faces still folded, until none is or the budget is
// spent. Vertices away from folds keep their displacement bit for bit, so an
// edit that folds nothing is unchanged and detail finer than the grid is kept
// everywhere else.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "host/mesh/adjacency.h"
#include "host/mesh/mesh.h"

namespace meshwave::pipeline {

struct FoldRepairOptions {
  bool enabled = true;         // false: positions are left as the synthesis gave them
  double fold_degrees = 45.0;  // a face whose normal turned past this is repaired
  int max_rounds = 200;        // rounds of (find folded faces, smooth their neighbourhood)
  int sweeps_per_round = 2;    // Jacobi sweeps of the displacement per round
  int ring = 1;                // rings of neighbours around folded faces smoothed with them
};

struct FoldRepairReport {
  uint64_t turned_before = 0;   // faces turned past fold_degrees before the repair
  uint64_t turned_after = 0;    // and after it (the budget ran out on them)
  uint64_t vertices_moved = 0;  // vertices whose displacement the repair changed
  int rounds = 0;               // rounds run
};

// Repairs `positions` (one per vertex of `mesh`) in place, against
// `reference`: a face is repaired when its normal in `positions` turned past
// fold_degrees from its normal in `reference`, and what is smoothed is the
// displacement positions - reference. The edit session passes the result of
// the proxy's deformation alone as the reference, so only the filter's own
// change of M is guarded (an edit may turn faces as far as it likes);
// transfer passes the base.
FoldRepairReport repair_folds(std::span<glm::dvec3> positions, std::span<const glm::dvec3> reference,
                              const Mesh& mesh, const VertexAdjacency& adjacency,
                              const FoldRepairOptions& options = {});

}  // namespace meshwave::pipeline
