// Vertex adjacency of a triangle mesh: each vertex's distinct neighbours (the
// one ring of the uniform Laplacian) and whether it lies on a boundary edge
// (an edge used by one triangle). Built once per connectivity and shared by
// the measures of host/mesh/surface_change.h and the fold guard of
// host/pipeline/fold_repair.h.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "host/mesh/mesh.h"

namespace meshwave {

struct VertexAdjacency {
  // CSR: the neighbours of v are neighbours[offsets[v] .. offsets[v+1]), ascending.
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> neighbours;
  std::vector<char> on_boundary;  // 1 for a vertex of a boundary edge
};

VertexAdjacency vertex_adjacency(const Mesh& mesh);
// The same for `vertices` vertices and these triangles (no positions needed).
VertexAdjacency vertex_adjacency(std::size_t vertices, std::span<const glm::uvec3> triangles);

}  // namespace meshwave
