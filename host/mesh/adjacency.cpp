#include "host/mesh/adjacency.h"

#include <algorithm>

namespace meshwave {

VertexAdjacency vertex_adjacency(const Mesh& mesh) {
  return vertex_adjacency(mesh.positions.size(), mesh.triangles);
}

VertexAdjacency vertex_adjacency(std::size_t n, std::span<const glm::uvec3> triangles) {
  // Every undirected edge once per triangle using it, as its higher vertex in its lower vertex's
  // bucket (a counting sort; each bucket then sorted, small): the order of sorting (lower,
  // higher) pairs, without sorting six entries per triangle as a whole (std::sort was most of
  // it at a million vertices).
  std::vector<uint32_t> start(n + 1, 0);
  for (const glm::uvec3& t : triangles)
    for (int k = 0; k < 3; ++k) ++start[std::min(t[k], t[(k + 1) % 3]) + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> higher(start[n]);
  {
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    for (const glm::uvec3& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = t[k], b = t[(k + 1) % 3];
        higher[next[std::min(a, b)]++] = std::max(a, b);
      }
  }
  VertexAdjacency adjacency;
  adjacency.offsets.assign(n + 1, 0);
  adjacency.on_boundary.assign(n, 0);
  std::vector<uint64_t> unique;
  unique.reserve(higher.size());
  for (uint32_t a = 0; a < n; ++a) {
    const auto first = higher.begin() + start[a], last = higher.begin() + start[a + 1];
    std::sort(first, last);
    for (auto i = first; i != last;) {
      auto j = i;
      while (j != last && *j == *i) ++j;
      const uint32_t b = *i;
      if (j - i == 1) adjacency.on_boundary[a] = adjacency.on_boundary[b] = 1;
      unique.push_back((uint64_t(a) << 32) | b);
      ++adjacency.offsets[a + 1];
      ++adjacency.offsets[b + 1];
      i = j;
    }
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
