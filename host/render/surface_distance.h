// Distance from points to the surface of a triangle mesh (closest point on
// any triangle), for `meshwave render --compare B --color displacement`:
// how far each vertex of one mesh lies from the other mesh. Exact (not
// vertex-to-vertex), through a bounding-volume hierarchy over the triangles.
#pragma once

#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave::render {

// Output first: distances[i] = min over triangles t of |points[i] - t|.
// `distances.size()` must equal `points.size()`. Throws InputError when the
// surface has no triangles or an index out of range.
void distances_to_surface(std::span<double> distances, std::span<const glm::dvec3> points,
                          const Mesh& surface);

// Same, by testing every triangle (the reference for tests; O(points x triangles)).
void distances_to_surface_brute_force(std::span<double> distances, std::span<const glm::dvec3> points,
                                      const Mesh& surface);

// The closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision
// Detection, 5.1.5); handles degenerate triangles.
glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c);

}  // namespace meshwave::render
