// Point location in a uv triangulation of the unit square (the proxy's P_i, or P itself):
// which triangle contains a uv point, with barycentric coordinates. Used to express every
// original vertex over the proxy (DESIGN.md §2, §4: "locate u_i in P's triangulation").
//
// Rule for points on shared edges or vertices (fixed, so each point is located exactly
// once): among all triangles whose closed region contains the point, the one with the
// lowest index. Orientation tests use a canonical vertex order per edge, so two triangles
// sharing an edge always agree on which side of it a point is. A point inside no triangle
// (only possible through rounding, or outside the triangulation) gets the triangle whose
// smallest barycentric coordinate is largest, and is counted as a fallback.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <span>
#include <vector>

#include "host/proxy/proxy.h"

namespace meshwave {

// Buckets the triangles of a uv triangulation of [0,1]^2 for repeated location.
class UvLocator {
 public:
  // `uv` and `triangles` must outlive the locator.
  UvLocator(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles);
  // Locates one point; sets *fallback (when given) to true when the fallback rule was used.
  UvLocation locate(const glm::dvec2& point, bool* fallback = nullptr) const;

 private:
  std::span<const glm::dvec2> uv_;
  std::span<const glm::uvec3> triangles_;
  uint32_t cells_ = 1;                // cells_ x cells_ buckets over the square
  std::vector<uint32_t> cell_start_;  // CSR offsets, cells_^2 + 1
  std::vector<uint32_t> cell_triangles_;
};

// Locates every point (output first): out[i] is the location of points[i]. Returns the
// number of points located by the fallback rule.
uint32_t locate_points(std::span<UvLocation> out, std::span<const glm::dvec2> points,
                       std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles);

}  // namespace meshwave
