#include "host/mesh/adjacency.h"

#include <algorithm>

namespace meshwave {

VertexAdjacency vertex_adjacency(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  // Every undirected edge once per triangle using it, (lower, higher) in one key.
  std::vector<uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.push_back((uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  VertexAdjacency adjacency;
  adjacency.offsets.assign(n + 1, 0);
  adjacency.on_boundary.assign(n, 0);
  std::vector<uint64_t> unique;
  unique.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    const uint32_t a = uint32_t(edges[i] >> 32), b = uint32_t(edges[i] & 0xffffffffu);
    if (j - i == 1) adjacency.on_boundary[a] = adjacency.on_boundary[b] = 1;
    unique.push_back(edges[i]);
    ++adjacency.offsets[a + 1];
    ++adjacency.offsets[b + 1];
    i = j;
  }
  for (std::size_t v = 0; v < n; ++v) adjacency.offsets[v + 1] += adjacency.offsets[v];
  adjacency.neighbours.resize(adjacency.offsets[n]);
  std::vector<uint32_t> fill(adjacency.offsets.begin(), adjacency.offsets.end() - 1);
  for (uint64_t e : unique) {
    const uint32_t a = uint32_t(e >> 32), b = uint32_t(e & 0xffffffffu);
    adjacency.neighbours[fill[a]++] = b;
    adjacency.neighbours[fill[b]++] = a;
  }
  for (std::size_t v = 0; v < n; ++v)
    std::sort(adjacency.neighbours.begin() + adjacency.offsets[v],
              adjacency.neighbours.begin() + adjacency.offsets[v + 1]);
  return adjacency;
}

}  // namespace meshwave
