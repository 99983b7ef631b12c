// Vertex adjacency (host/mesh/adjacency.h) against a grid counted by hand.
#include <gtest/gtest.h>

#include <vector>

#include "host/generate/generate.h"
#include "host/mesh/adjacency.h"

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

}  // namespace
}  // namespace meshwave
