// Landmarks for a consistent pair of parameterizations (paper §4: detail
// transfer "needs a consistent parameterization"; DESIGN.md "Extensions":
// matched corners "and optionally landmark vertex pairs").
//
// Both meshes are parameterized on their own (matched corners); then BASE's
// map is warped so that each landmark vertex of BASE lands on the uv of its
// partner in DETAIL. The warp is a smooth field over the square,
//   u' = u + s(u) sum_k c_k phi(|u - u_k| / radius),
// phi the Wendland C2 function (1 - r)^4 (4 r + 1) on r < 1, s a taper that
// is 0 on the square's border and 1 farther than `radius` from it (so the
// border, and the corners, stay put), and c the solution of the small dense
// system that makes every landmark exact. The warped map is checked like any
// other: a triangle with non-positive signed area is a flip, and flips are
// refused (InputError naming the count), so the sampling never sees them.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave::pipeline {

struct LandmarkPair {
  uint32_t base_vertex = 0;    // index into BASE's welded vertices
  uint32_t detail_vertex = 0;  // index into DETAIL's welded vertices
};

struct LandmarkWarpOptions {
  double radius = 0.3;  // support of each landmark's influence in uv (and of the border taper)
};

struct LandmarkWarpReport {
  double largest_offset = 0;  // largest landmark move asked for, in uv
  double largest_error = 0;   // largest distance of a warped landmark from its target (rounding)
  int flipped = 0;            // triangles of `mesh` with signed uv area <= 0 after the warp
};

// Warps `uv` (one per vertex of `mesh`) in place so that uv[pair.base_vertex]
// lands on target[k] for landmark k. Throws InputError naming the landmark
// on an index out of range, a target outside the square, two landmarks on
// one vertex, a landmark on the border (which stays in place), or a warp that
// flips triangles (the map is then left as it was).
LandmarkWarpReport warp_to_landmarks(std::span<glm::dvec2> uv, const Mesh& mesh,
                                     std::span<const uint32_t> vertices, std::span<const glm::dvec2> targets,
                                     const LandmarkWarpOptions& options = {});

// Parses {"pairs": [[base_vertex, detail_vertex], ...]}; `source` names the
// file in messages. Throws InputError naming the offending entry.
std::vector<LandmarkPair> parse_landmarks_json(const std::string& text, const std::string& source);

}  // namespace meshwave::pipeline
