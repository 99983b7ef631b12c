// Angle-weighted vertex normals (Thürmer & Wüthrich 1998): each triangle adds
// its unit normal times its interior angle at the vertex. Used to recompute
// NORMAL on write-back (DESIGN.md "The pipeline", last arrow: "normals
// recomputed").
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "host/common/parallel.h"
#include "host/mesh/mesh.h"

namespace meshwave {

// One unit normal per vertex of `mesh`; a vertex no triangle (of non-zero
// area) touches gets (0, 0, 1).
std::vector<glm::dvec3> angle_weighted_normals(const Mesh& mesh);

// Adds triangle (a, b, c)'s angle-weighted contributions to sums[a], sums[b],
// sums[c] (un-normalized). Shared by the writer's seam-aware normals.
void add_angle_weighted_contribution(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                                     glm::dvec3& sum_a, glm::dvec3& sum_b, glm::dvec3& sum_c);

// Corner k's part of add_angle_weighted_contribution (k = 0: a, 1: b, 2: c), computed with
// the same operations; false for a zero-area triangle (nothing to add).
bool angle_weighted_corner(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, int k,
                           glm::dvec3& contribution);

// Which corners each target sums, for gather_angle_weighted_sums: target g's corners are
// corners[offsets[g] .. offsets[g + 1]), each 3 t + k (triangle t's corner k), in increasing t.
struct CornerLists {
  std::vector<uint32_t> offsets;  // targets + 1
  std::vector<uint32_t> corners;
};

// The corner lists of `triangles` triangles whose corner k goes to target_of(t, k) (a value
// below `targets`): a counting sort, so each target's corners come in increasing t.
template <class TargetOf>
CornerLists corner_lists(std::size_t targets, std::size_t triangles, TargetOf&& target_of) {
  CornerLists lists;
  lists.offsets.assign(targets + 1, 0);
  for (std::size_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) ++lists.offsets[target_of(t, k) + 1];
  for (std::size_t g = 0; g < targets; ++g) lists.offsets[g + 1] += lists.offsets[g];
  lists.corners.resize(lists.offsets[targets]);
  std::vector<uint32_t> fill(lists.offsets.begin(), lists.offsets.end() - 1);
  for (std::size_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) lists.corners[fill[target_of(t, k)]++] = uint32_t(3 * t + k);
  return lists;
}

// The same sums as calling add_angle_weighted_contribution over triangles 0, 1, ... in order
// (bit for bit: each target adds its corners in that order), gathered per target on the host
// threads. positions_of(t, p) fills p[3] with triangle t's corner positions. sums has one entry
// per target.
template <class PositionsOf>
void gather_angle_weighted_sums(std::span<glm::dvec3> sums, const CornerLists& lists,
                                PositionsOf&& positions_of) {
  parallel_for(
      sums.size(),
      [&](std::size_t begin, std::size_t end) {
        glm::dvec3 p[3];
        for (std::size_t g = begin; g < end; ++g) {
          glm::dvec3 sum(0.0);
          for (uint32_t i = lists.offsets[g]; i < lists.offsets[g + 1]; ++i) {
            const uint32_t corner = lists.corners[i];
            positions_of(corner / 3, p);
            glm::dvec3 c;
            if (angle_weighted_corner(p[0], p[1], p[2], int(corner % 3), c)) sum += c;
          }
          sums[g] = sum;
        }
      },
      4096);
}

}  // namespace meshwave
