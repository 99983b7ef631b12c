// Angle-weighted vertex normals (Thürmer & Wüthrich 1998): each triangle adds
// its unit normal times its interior angle at the vertex. Used to recompute
// NORMAL on write-back (DESIGN.md "The pipeline", last arrow: "normals
// recomputed").
#pragma once

#include <glm/vec3.hpp>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave {

// One unit normal per vertex of `mesh`; a vertex no triangle (of non-zero
// area) touches gets (0, 0, 1).
std::vector<glm::dvec3> angle_weighted_normals(const Mesh& mesh);

// Adds triangle (a, b, c)'s angle-weighted contributions to sums[a], sums[b],
// sums[c] (un-normalized). Shared by the writer's seam-aware normals.
void add_angle_weighted_contribution(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                                     glm::dvec3& sum_a, glm::dvec3& sum_b, glm::dvec3& sum_c);

}  // namespace meshwave
