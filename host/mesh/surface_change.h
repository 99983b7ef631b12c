// How much an edit or a filter damaged a surface, face by face and vertex by
// vertex (issue 14's measures; reported by `meshwave filter/edit --json`):
//
// - turned faces: the angle between a face's normal before and after; past
//   90 degrees the face is folded, past 45 it is counted as turned. A face
//   that is degenerate before is not counted; one that becomes degenerate is
//   folded.
// - roughness: the energy of the normal component of the uniform Laplacian
//   over the interior vertices, sum_v ((mean of v's neighbours - v) . n_v)^2,
//   n_v the angle-weighted vertex normal of that state. A smoothing filter
//   should lower it; its ratio after / before is reported.
// - curvature energy: the same over the cotangent Laplacian, sum_v
//   |L_cot x_v|^2 / A_v (L_cot x_v = 1/2 sum_j (cot a_ij + cot b_ij)
//   (x_j - x_v) ~ 2 H_v n_v A_v, A_v a third of the incident triangles'
//   area): 4 x the integral of the squared mean curvature, whatever the
//   meshing. The uniform Laplacian's normal part is about the curvature
//   times the squared edge length, so on a mesh graded toward a crease a
//   smoothing that spreads the crease's bend onto coarser rows raises the
//   roughness while this energy falls (docs/FILTERS.md, mushroom.off).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>

#include "host/mesh/adjacency.h"
#include "host/mesh/mesh.h"

namespace meshwave {

struct SurfaceChangeOptions {
  double folded_degrees = 90.0;  // a face turned past this is folded
  double turned_degrees = 45.0;  // a face turned past this is turned
  // Also the roughness and the curvature energy of both states (their vertex normals and
  // adjacency are most of the cost: about 0.8 s at 1M vertices). false: those fields keep
  // their defaults (0 and ratio 1); the turned faces and the moves are always measured.
  bool energies = true;
};

struct SurfaceChange {
  uint64_t faces = 0;       // non-degenerate faces before
  uint64_t folded = 0;      // turned past folded_degrees (or degenerate after)
  uint64_t turned = 0;      // turned past turned_degrees (folded ones included)
  double folded_share = 0;  // folded / faces
  double turned_share = 0;  // turned / faces
  double roughness_before = 0;
  double roughness_after = 0;
  double roughness_ratio = 1;  // after / before (1 when both are 0)
  double curvature_energy_before = 0;
  double curvature_energy_after = 0;
  double curvature_energy_ratio = 1;  // after / before (1 when both are 0)
  double max_move = 0;                // largest vertex displacement
  double rms_move = 0;                // root mean square vertex displacement
};

// `after` holds one position per vertex of `before`. Throws InputError on a
// size mismatch.
SurfaceChange measure_surface_change(const Mesh& before, std::span<const glm::dvec3> after,
                                     const SurfaceChangeOptions& options = {});

// The roughness of one state (see above); the second form reuses an
// adjacency of the same connectivity.
double roughness(const Mesh& mesh);
double roughness(const Mesh& mesh, const VertexAdjacency& adjacency);

// The curvature energy of one state (see above), over the interior vertices
// of `adjacency` (the same connectivity); degenerate triangles add nothing.
double curvature_energy(const Mesh& mesh, const VertexAdjacency& adjacency);

}  // namespace meshwave
