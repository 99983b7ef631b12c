// Per-vertex rotations between two placements of one triangle mesh: for each
// vertex, the rotation that best takes its neighbourhood before to the same
// neighbourhood after. The edit session uses it to carry details in the
// proxy's local frames (host/pipeline/session.h, EditFrames::local; issue
// "Rotations": the paper's synthesis adds the proxy's deformation in world
// coordinates, so a turned proxy moves the details without turning them).
//
// R = T(n1, theta) A: A is the smallest rotation taking the vertex's
// area-weighted normal before (n0) to the one after (n1); theta is the twist
// about n1 that best fits the vertex's triangle edges, turned by A, to the
// edges after, both projected onto the plane normal to n1 (least squares,
// closed form: theta = atan2(sum n1 . (A b x a), sum A b . a)). For a rigid
// motion of the neighbourhood R is that motion's rotation, to rounding; where
// a normal vanishes (an isolated or degenerate vertex) R is the identity.
#pragma once

#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace meshwave {

// The triangles around each vertex (CSR: vertex v's are
// triangles[offsets[v] .. offsets[v+1]), ascending), built once per
// connectivity.
struct VertexTriangles {
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> triangles;
};
VertexTriangles vertex_triangles(std::span<const glm::uvec3> triangles, std::size_t vertex_count);

// rotations[v] for every vertex (before, after and rotations have one entry
// per vertex; triangles index them; around = vertex_triangles(triangles)).
// Each vertex is independent: the loop runs on host_threads() threads and
// gives the same result for every thread count.
void vertex_rotations(std::span<glm::dmat3> rotations, std::span<const glm::uvec3> triangles,
                      const VertexTriangles& around, std::span<const glm::dvec3> before,
                      std::span<const glm::dvec3> after);
// The same, building the map.
void vertex_rotations(std::span<glm::dmat3> rotations, std::span<const glm::uvec3> triangles,
                      std::span<const glm::dvec3> before, std::span<const glm::dvec3> after);

// The rotation by `angle` radians about the unit `axis` (Rodrigues).
glm::dmat3 axis_rotation(const glm::dvec3& axis, double angle);

}  // namespace meshwave
