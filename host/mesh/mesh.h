// The plain triangle mesh every stage exchanges. Positions are doubles (a
// float from a file converts exactly, so writing back as float is
// bit-identical); triangles are counter-clockwise vertex index triples.
//
// The vocabulary types every module shares (Mesh, the errors, Backend, Stopwatch,
// progress) live in namespace meshwave; each module's own names live in its
// namespace (meshwave::param, meshwave::proxy, meshwave::sampling, ...).
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <vector>

namespace meshwave {

struct Mesh {
  std::vector<glm::dvec3> positions;  // one per (welded) vertex
  std::vector<glm::uvec3> triangles;  // indices into positions, CCW
};

}  // namespace meshwave
