// The editable proxy (host/proxy/proxy.h) and point location in uv (host/proxy/locate.h):
// the proxy's uv triangulation tiles the square with no flip, corners and boundary stay on
// the square, survivors keep uv and position, and every original vertex is located once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/param/parameterize.h"
#include "host/proxy/locate.h"
#include "host/proxy/proxy.h"
#include "tests/param_test_checks.h"

namespace meshwave {
namespace {

using test::expect_valid_proxy;

struct Named {
  const char* name;
  Mesh mesh;
  uint32_t target;
};

TEST(Proxy, GeneratedDiscsGiveValidProxies) {
  const std::vector<Named> discs = {
      {"square_grid", generate::square_grid(40), 80},
      {"deep_cap", generate::spherical_cap(24, 150), 100},
      {"tall_bump", generate::bump_disc(24, 140, 2.0, 0.08), 120},
      {"thin_strip", generate::thin_strip(200, 6, 40.0), 64},
      {"sliver_disc", generate::sliver_disc(20, 120, 60, 5), 90},
      {"corner_refined", generate::corner_refined_square(40, 4.0), 70},
      {"bumpy_disc", generate::bumpy_disc(24, 150, 8, 9), 100},
  };
  for (const Named& d : discs) {
    const Parameterization param = parameterize(d.mesh);
    for (ProxyDriver driver : {ProxyDriver::lazy_queue, ProxyDriver::openmesh}) {
      const std::string what =
          std::string(d.name) + (driver == ProxyDriver::openmesh ? "/openmesh" : "/lazy");
      ProxyOptions o;
      o.target_vertices = d.target;
      o.driver = driver;
      const Proxy proxy = build_proxy(d.mesh, param, o);
      expect_valid_proxy(d.mesh, param, proxy, what);
      // The decimation reaches its target (boundary and corners limit it only on tiny meshes).
      EXPECT_LE(proxy.mesh.positions.size(), d.target + d.target / 10) << what;
    }
  }
}

TEST(Proxy, DefaultTargetIsOnePercentAtLeast64) {
  EXPECT_EQ(default_proxy_vertices(100000), 1000u);
  EXPECT_EQ(default_proxy_vertices(3000), 64u);
  EXPECT_EQ(default_proxy_vertices(50), 50u);
  const Mesh mesh = generate::bumpy_disc(40, 250, 6, 1);  // ~ 10k vertices
  const Parameterization param = parameterize(mesh);
  const Proxy proxy = build_proxy(mesh, param);
  EXPECT_EQ(proxy.target_vertices, default_proxy_vertices(uint32_t(mesh.positions.size())));
  EXPECT_LE(proxy.mesh.positions.size(), proxy.target_vertices + 8);
  expect_valid_proxy(mesh, param, proxy, "default target");
}

TEST(Proxy, FullTargetKeepsTheMesh) {
  const Mesh mesh = generate::square_grid(6);
  const Parameterization param = parameterize(mesh);
  ProxyOptions o;
  o.target_vertices = uint32_t(mesh.positions.size());
  const Proxy proxy = build_proxy(mesh, param, o);
  EXPECT_EQ(proxy.mesh.triangles, mesh.triangles);
  expect_valid_proxy(mesh, param, proxy, "full");
}

TEST(Proxy, RejectsBadTargetsAndForeignParameterizations) {
  const Mesh mesh = generate::square_grid(10);
  const Parameterization param = parameterize(mesh);
  ProxyOptions o;
  o.target_vertices = 3;
  EXPECT_THROW(build_proxy(mesh, param, o), InputError);
  o.target_vertices = 101;
  try {
    build_proxy(mesh, param, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("[4, 100]"), std::string::npos) << e.what();
  }
  const Parameterization other = parameterize(generate::square_grid(5));
  EXPECT_THROW(build_proxy(mesh, other, {}), InputError);
}

// Brute-force reference of the tie rule: lowest-index closed triangle containing p.
int64_t lowest_containing(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> tris, glm::dvec2 p) {
  for (size_t i = 0; i < tris.size(); ++i) {
    const glm::dvec2 a = uv[tris[i].x], b = uv[tris[i].y], c = uv[tris[i].z];
    auto o = [](glm::dvec2 q, glm::dvec2 r, glm::dvec2 s) {
      const bool qr = q.x < r.x || (q.x == r.x && q.y < r.y);
      return qr ? (r.x - q.x) * (s.y - q.y) - (r.y - q.y) * (s.x - q.x)
                : -((q.x - r.x) * (s.y - r.y) - (q.y - r.y) * (s.x - r.x));
    };
    if (o(b, c, p) >= 0 && o(c, a, p) >= 0 && o(a, b, p) >= 0) return int64_t(i);
  }
  return -1;
}

TEST(Locate, MatchesBruteForceIncludingVerticesAndEdges) {
  const Mesh mesh = generate::sliver_disc(10, 60, 10, 3);
  const Parameterization param = parameterize(mesh);
  std::mt19937_64 rng(1234);
  std::vector<glm::dvec2> points = param.uv;  // every vertex: ties between many triangles
  for (int i = 0; i < 2000; ++i)
    points.push_back({double(rng() >> 11) * 0x1.0p-53, double(rng() >> 11) * 0x1.0p-53});
  for (const glm::uvec3& t : mesh.triangles)
    points.push_back(0.5 * (param.uv[t.x] + param.uv[t.y]));  // on edges
  std::vector<UvLocation> out(points.size());
  EXPECT_EQ(locate_points(out, points, param.uv, mesh.triangles), 0u);
  for (size_t i = 0; i < points.size(); ++i) {
    const int64_t expect = lowest_containing(param.uv, mesh.triangles, points[i]);
    ASSERT_GE(expect, 0) << "point " << i << " in no triangle";
    ASSERT_EQ(out[i].triangle, uint32_t(expect)) << "point " << i;
  }
}

TEST(Locate, PointOutsideUsesTheFallback) {
  const Mesh mesh = generate::square_grid(3);
  const Parameterization param = parameterize(mesh);
  const std::vector<glm::dvec2> points = {{1.5, 0.5}};
  std::vector<UvLocation> out(1);
  EXPECT_EQ(locate_points(out, points, param.uv, mesh.triangles), 1u);
}

}  // namespace
}  // namespace meshwave
