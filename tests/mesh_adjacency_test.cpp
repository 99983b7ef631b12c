// Vertex adjacency (host/mesh/adjacency.h) against a grid counted by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "host/generate/generate.h"
#include "host/mesh/adjacency.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(VertexAdjacency, ThreeByThreeGridByHand) {
  // Vertices 0..8 row by row; quads split along (i,j)-(i+1,j+1), so the
  // centre (4) touches 0, 1, 3, 5, 7, 8 and the corners 2 and 6 only 1, 5 and 3, 7.
  const Mesh m = generate::square_grid(3);
  const VertexAdjacency a = vertex_adjacency(m);
  ASSERT_EQ(a.offsets.size(), 10u);
  auto ring = [&](uint32_t v) {
    return std::vector<uint32_t>(a.neighbours.begin() + a.offsets[v],
                                 a.neighbours.begin() + a.offsets[v + 1]);
  };
  EXPECT_EQ(ring(4), (std::vector<uint32_t>{0, 1, 3, 5, 7, 8}));
  EXPECT_EQ(ring(2), (std::vector<uint32_t>{1, 5}));
  EXPECT_EQ(ring(0), (std::vector<uint32_t>{1, 3, 4}));
  for (uint32_t v = 0; v < 9; ++v) EXPECT_EQ(a.on_boundary[v], v == 4 ? 0 : 1) << "vertex " << v;
  // 16 edges, each counted from both ends.
  EXPECT_EQ(a.neighbours.size(), 32u);
}

// A disc with its vertices numbered at random (so buckets and neighbour lists are out of
// order) against sets built edge by edge: the same rings, ascending, and the same border.
TEST(VertexAdjacency, ShuffledDiscMatchesSets) {
  Mesh m = generate::bumpy_disc(20, 90, 5, 3);
  std::vector<uint32_t> order(m.positions.size());
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(test::seed(3));
  std::shuffle(order.begin(), order.end(), rng);
  for (glm::uvec3& t : m.triangles) t = {order[t.x], order[t.y], order[t.z]};
  std::vector<std::set<uint32_t>> ring(m.positions.size());
  std::map<std::pair<uint32_t, uint32_t>, int> uses;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      ring[a].insert(b), ring[b].insert(a);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<char> border(m.positions.size(), 0);
  for (const auto& [e, count] : uses)
    if (count == 1) border[e.first] = border[e.second] = 1;
  const VertexAdjacency a = vertex_adjacency(m);
  for (uint32_t v = 0; v < m.positions.size(); ++v) {
    const std::vector<uint32_t> got(a.neighbours.begin() + a.offsets[v],
                                    a.neighbours.begin() + a.offsets[v + 1]);
    ASSERT_EQ(got, std::vector<uint32_t>(ring[v].begin(), ring[v].end())) << "first differing vertex " << v;
    ASSERT_EQ(a.on_boundary[v], border[v]) << "vertex " << v;
  }
}

}  // namespace
}  // namespace meshwave
