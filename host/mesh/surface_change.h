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
  double max_move = 0;         // largest vertex displacement
  double rms_move = 0;         // root mean square vertex displacement
};

// `after` holds one position per vertex of `before`. Throws InputError on a
// size mismatch.
SurfaceChange measure_surface_change(const Mesh& before, std::span<const glm::dvec3> after,
                                     const SurfaceChangeOptions& options = {});

// The roughness of one state (see above); the second form reuses an
// adjacency of the same connectivity.
double roughness(const Mesh& mesh);
double roughness(const Mesh& mesh, const VertexAdjacency& adjacency);

}  // namespace meshwave
