// Checks shared by the parameterization and proxy tests (recomputed from the raw
// result, not read from its own counters).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"

namespace meshwave::test {

// Where a uv point lies in a triangulation, by brute force in double: the tests' own reference
// (the library locates in float, as its GPU kernel does: host/sampling/locate.h). `triangle` is
// the lowest-index one whose closed region contains the point (orientation tests in a canonical
// vertex order per edge, so that two triangles sharing an edge agree on the side the point is
// on), with the point's barycentric coordinates in it; `inside` is false when none contains it,
// and `triangle` is then the one whose smallest barycentric coordinate is largest.
struct UvPointLocation {
  uint32_t triangle = 0;
  glm::dvec3 barycentric{0.0};
  bool inside = false;
};

inline UvPointLocation locate_brute_force(std::span<const glm::dvec2> uv,
                                          std::span<const glm::uvec3> triangles, glm::dvec2 p) {
  auto orient = [](glm::dvec2 a, glm::dvec2 b, glm::dvec2 q) {
    const bool ab = a.x < b.x || (a.x == b.x && a.y < b.y);
    return ab ? (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)
              : -((a.x - b.x) * (q.y - b.y) - (a.y - b.y) * (q.x - b.x));
  };
  UvPointLocation best;
  double best_min = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < triangles.size(); ++i) {
    const glm::dvec2 a = uv[triangles[i].x], b = uv[triangles[i].y], c = uv[triangles[i].z];
    const glm::dvec3 w(orient(b, c, p), orient(c, a, p), orient(a, b, p));
    const double sum = w.x + w.y + w.z;
    const glm::dvec3 normalized = sum != 0.0 ? w / sum : glm::dvec3(1.0 / 3.0);
    if (w.x >= 0.0 && w.y >= 0.0 && w.z >= 0.0 && sum > 0.0) return {uint32_t(i), normalized, true};
    const double m = std::min({normalized.x, normalized.y, normalized.z});
    if (m > best_min) best_min = m, best = {uint32_t(i), normalized, false};
  }
  return best;
}

// A valid map onto the square: no flip, area 1, corners and boundary on the square.
inline void expect_valid_square_map(const Mesh& mesh, const param::Parameterization& p,
                                    const std::string& what) {
  ASSERT_EQ(p.uv.size(), mesh.positions.size()) << what;
  int flipped = 0;
  int64_t first_flip = -1;
  double area = 0.0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double a = param::signed_uv_area(p.uv, mesh.triangles[t]);
    area += a;
    if (!(a > 0.0)) {
      if (first_flip < 0) first_flip = int64_t(t);
      ++flipped;
    }
  }
  EXPECT_EQ(flipped, 0) << what << ": first non-positive uv triangle " << first_flip;
  EXPECT_EQ(p.flipped, flipped) << what;
  EXPECT_NEAR(area, 1.0, 1e-9) << what;
  EXPECT_NEAR(p.uv_area_sum, 1.0, 1e-9) << what;
  const glm::dvec2 corner_uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(p.uv[p.corners[k]].x, corner_uv[k].x) << what << " corner " << k;
    EXPECT_EQ(p.uv[p.corners[k]].y, corner_uv[k].y) << what << " corner " << k;
  }
  for (size_t i = 0; i < p.boundary.size(); ++i) {
    const glm::dvec2 q = p.uv[p.boundary[i]];
    const double d = std::min({std::abs(q.x), std::abs(q.y), std::abs(1 - q.x), std::abs(1 - q.y)});
    ASSERT_LE(d, 1e-15) << what << ": boundary vertex " << p.boundary[i] << " off the perimeter";
  }
  for (size_t v = 0; v < p.uv.size(); ++v) {
    ASSERT_TRUE(p.uv[v].x >= 0 && p.uv[v].x <= 1 && p.uv[v].y >= 0 && p.uv[v].y <= 1)
        << what << ": vertex " << v << " outside the square";
  }
  EXPECT_LT(p.residual, 1e-10) << what;
}

// A valid proxy: survivors keep uv/position, its uv triangulation tiles the square, every
// original vertex lies in a proxy triangle, with barycentrics reproducing its uv.
inline void expect_valid_proxy(const Mesh& mesh, const param::Parameterization& param,
                               const proxy::Proxy& proxy, const std::string& what) {
  const size_t pn = proxy.mesh.positions.size();
  ASSERT_EQ(proxy.uv.size(), pn) << what;
  ASSERT_EQ(proxy.original_vertex.size(), pn) << what;
  // Survivors keep uv and position, and are distinct original vertices.
  std::vector<uint8_t> seen(mesh.positions.size(), 0);
  for (size_t i = 0; i < pn; ++i) {
    const uint32_t o = proxy.original_vertex[i];
    ASSERT_LT(o, mesh.positions.size()) << what;
    ASSERT_FALSE(seen[o]) << what << ": original vertex " << o << " twice";
    seen[o] = 1;
    ASSERT_EQ(proxy.uv[i], param.uv[o]) << what << " proxy vertex " << i;
    ASSERT_EQ(proxy.mesh.positions[i], mesh.positions[o]) << what << " proxy vertex " << i;
  }
  // Tiling: no flipped or degenerate triangle, area 1, corners kept, boundary on the perimeter.
  int flipped = 0;
  double area = 0.0;
  for (size_t t = 0; t < proxy.mesh.triangles.size(); ++t) {
    const double a = param::signed_uv_area(proxy.uv, proxy.mesh.triangles[t]);
    area += a;
    if (!(a > 0.0)) {
      ADD_FAILURE() << what << ": proxy triangle " << t << " has uv area " << a;
      ++flipped;
    }
  }
  EXPECT_EQ(proxy.flipped, flipped) << what;
  EXPECT_NEAR(area, 1.0, 1e-9) << what;
  for (int k = 0; k < 4; ++k) EXPECT_EQ(proxy.original_vertex[proxy.corners[k]], param.corners[k]) << what;
  // Boundary edges of the proxy (used by one triangle) lie on one side of the square.
  std::vector<std::pair<uint32_t, uint32_t>> directed;
  for (const glm::uvec3& t : proxy.mesh.triangles)
    for (int k = 0; k < 3; ++k) directed.emplace_back(t[k], t[(k + 1) % 3]);
  std::sort(directed.begin(), directed.end());
  for (const auto& [a, b] : directed) {
    if (std::binary_search(directed.begin(), directed.end(), std::make_pair(b, a))) continue;
    const glm::dvec2 ua = proxy.uv[a], ub = proxy.uv[b];
    const bool same_side = (ua.x == 0 && ub.x == 0) || (ua.x == 1 && ub.x == 1) || (ua.y == 0 && ub.y == 0) ||
                           (ua.y == 1 && ub.y == 1);
    ASSERT_TRUE(same_side) << what << ": proxy boundary edge (" << a << ", " << b << ") leaves the perimeter";
  }
  // Every original vertex inside a proxy triangle, its barycentrics reproducing its uv.
  double worst = 0.0;
  size_t worst_v = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const UvPointLocation l = locate_brute_force(proxy.uv, proxy.mesh.triangles, param.uv[v]);
    ASSERT_TRUE(l.inside) << what << ": vertex " << v << " in no proxy triangle";
    const glm::uvec3 t = proxy.mesh.triangles[l.triangle];
    const glm::dvec2 back =
        l.barycentric.x * proxy.uv[t.x] + l.barycentric.y * proxy.uv[t.y] + l.barycentric.z * proxy.uv[t.z];
    const double e = glm::length(back - param.uv[v]);
    if (e > worst) worst = e, worst_v = v;
  }
  EXPECT_LT(worst, 1e-12) << what << ": vertex " << worst_v;
}

}  // namespace meshwave::test
