// Welding a triangle soup by position: the vertices closer than a tolerance
// become one (DESIGN.md "The pipeline": glTF -> Mesh M, welded). The readers
// of gltf_io/ weld what they read with it (gltf_io/asset.h: weld_loaded_mesh).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <vector>

namespace meshwave {

// Hash of a position by its exact value, for maps keyed by position.
struct ExactPositionHash {
  std::size_t operator()(const glm::dvec3& p) const noexcept {
    std::size_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) h = (h ^ std::hash<double>()(p[k])) * 1099511628211ull;
    return h;
  }
};

// Welds a triangle soup by position (exact when tolerance == 0; +0.0 and
// -0.0 are the same value). Returns the welded index of every input vertex
// (clusters numbered by their first vertex); `welded_positions` receives one
// position per welded vertex (the first vertex of each cluster). With a
// tolerance, clusters are transitive: a chain of vertices each within the
// tolerance of the next is one vertex, so the result does not depend on the
// order of the vertices. Throws InputError when the tolerance is negative,
// not finite, or too small for the coordinates.
std::vector<std::uint32_t> weld_positions(const std::vector<glm::dvec3>& positions, double tolerance,
                                          std::vector<glm::dvec3>& welded_positions);

}  // namespace meshwave
