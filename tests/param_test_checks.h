// Checks shared by the parameterization and proxy tests (recomputed from the raw
// result, not read from its own counters).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>
#include <utility>
#include <vector>

#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"

namespace meshwave::test {

// A valid map onto the square: no flip, area 1, corners and boundary on the square.
inline void expect_valid_square_map(const Mesh& mesh, const Parameterization& p, const std::string& what) {
  ASSERT_EQ(p.uv.size(), mesh.positions.size()) << what;
  int flipped = 0;
  int64_t first_flip = -1;
  double area = 0.0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const double a = signed_uv_area(p.uv, mesh.triangles[t]);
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
// original vertex is located once with barycentrics reproducing its uv.
inline void expect_valid_proxy(const Mesh& mesh, const Parameterization& param, const Proxy& proxy,
                               const std::string& what) {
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
    const double a = signed_uv_area(proxy.uv, proxy.mesh.triangles[t]);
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
  // Every original vertex located once, its barycentrics reproducing its uv.
  ASSERT_EQ(proxy.locations.size(), mesh.positions.size()) << what;
  EXPECT_EQ(proxy.located_by_fallback, 0u) << what;
  double worst = 0.0;
  size_t worst_v = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const UvLocation& l = proxy.locations[v];
    ASSERT_LT(l.triangle, proxy.mesh.triangles.size()) << what << " vertex " << v;
    const glm::uvec3 t = proxy.mesh.triangles[l.triangle];
    ASSERT_GE(std::min({l.barycentric.x, l.barycentric.y, l.barycentric.z}), 0.0) << what << " vertex " << v;
    const glm::dvec2 back =
        l.barycentric.x * proxy.uv[t.x] + l.barycentric.y * proxy.uv[t.y] + l.barycentric.z * proxy.uv[t.z];
    const double e = glm::length(back - param.uv[v]);
    if (e > worst) worst = e, worst_v = v;
  }
  EXPECT_LT(worst, 1e-12) << what << ": vertex " << worst_v;
}

}  // namespace meshwave::test
