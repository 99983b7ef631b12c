// The editable proxy (host/proxy/proxy.h): the proxy's uv triangulation tiles the square with
// no flip, corners and boundary stay on the square, survivors keep uv and position, and every
// original vertex lies in a proxy triangle.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <string>

#include "host/common/errors.h"
#include "host/common/parallel.h"
#include "host/generate/generate.h"
#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"
#include "tests/param_test_checks.h"
#include "tests/support/test_support.h"

namespace meshwave::proxy {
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
    const param::Parameterization param = param::parameterize(d.mesh);
    for (Driver driver : {Driver::lazy_queue, Driver::openmesh}) {
      const std::string what = std::string(d.name) + (driver == Driver::openmesh ? "/openmesh" : "/lazy");
      Options o;
      o.target_vertices = d.target;
      o.driver = driver;
      const Proxy proxy = build_proxy(d.mesh, param, o);
      expect_valid_proxy(d.mesh, param, proxy, what);
      // The decimation reaches its target (boundary and corners limit it only on tiny meshes).
      EXPECT_LE(proxy.mesh.positions.size(), d.target + d.target / 10) << what;
    }
  }
}

// Distance from p to triangle (a, b, c): the nearest of its interior projection, edges, vertices.
double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                               const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double n2 = glm::dot(n, n);
  if (n2 > 0.0) {
    const glm::dvec3 q = p - n * (glm::dot(p - a, n) / n2);
    const double wa = glm::dot(glm::cross(c - b, q - b), n), wb = glm::dot(glm::cross(a - c, q - c), n),
                 wc = glm::dot(glm::cross(b - a, q - a), n);
    if (wa >= 0 && wb >= 0 && wc >= 0) return glm::length(p - q);
  }
  auto segment = [&](const glm::dvec3& s0, const glm::dvec3& s1) {
    const glm::dvec3 d = s1 - s0;
    const double t = glm::dot(d, d) > 0 ? std::clamp(glm::dot(p - s0, d) / glm::dot(d, d), 0.0, 1.0) : 0.0;
    return glm::length(p - (s0 + t * d));
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

// RMS distance of (at most about 1000, evenly spread) original vertices to the proxy surface.
double rms_distance(const Mesh& mesh, const Proxy& proxy) {
  double sum = 0.0;
  const size_t step = std::max<size_t>(1, mesh.positions.size() / 1000);
  size_t count = 0;
  for (size_t v = 0; v < mesh.positions.size(); v += step, ++count) {
    const glm::dvec3 p = mesh.positions[v];
    double d = 1e300;
    for (const glm::uvec3& t : proxy.mesh.triangles)
      d = std::min(d, point_triangle_distance(p, proxy.mesh.positions[t.x], proxy.mesh.positions[t.y],
                                              proxy.mesh.positions[t.z]));
    sum += d * d;
  }
  return std::sqrt(sum / double(count));
}

// Quadric error of a proxy: each original vertex's area-weighted plane quadric (Garland &
// Heckbert) evaluated at the proxy vertex it went to (the vertex of largest barycentric weight
// where its uv lies in the proxy), summed.
double quadric_error(const Mesh& mesh, const param::Parameterization& param, const Proxy& proxy) {
  std::vector<std::array<double, 10>> q(mesh.positions.size(), std::array<double, 10>{});
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[t.x];
    glm::dvec3 n = glm::cross(mesh.positions[t.y] - a, mesh.positions[t.z] - a);
    const double area = 0.5 * glm::length(n);
    if (!(area > 0.0)) continue;
    n = glm::normalize(n);
    const double plane[4] = {n.x, n.y, n.z, -glm::dot(n, a)};
    for (int k = 0; k < 3; ++k)
      for (int i = 0, idx = 0; i < 4; ++i)
        for (int j = i; j < 4; ++j) q[t[k]][idx++] += area * plane[i] * plane[j];
  }
  double sum = 0.0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const test::UvPointLocation where = test::locate_brute_force(proxy.uv, proxy.mesh.triangles, param.uv[v]);
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (where.barycentric[i] > where.barycentric[k]) k = i;
    const glm::dvec3 x = proxy.mesh.positions[proxy.mesh.triangles[where.triangle][k]];
    const double p[4] = {x.x, x.y, x.z, 1.0};
    for (int i = 0, idx = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j) sum += (i == j ? 1.0 : 2.0) * q[v][idx++] * p[i] * p[j];
  }
  return sum;
}

// The quality bar: the lazy-queue driver with the uv guard (the default) reaches the
// quadric error of OpenMesh's plain DecimaterT + ModQuadricT (the error both minimize) within
// 10 %, with no uv flip, on bumpy discs of two sizes and two targets. The RMS distance to the
// surface is printed beside it: on proxies this coarse it swings +-40 % either way with the
// collapse order (both drivers), so it is compared in the benchmark, at 2000 vertices.
TEST(Proxy, LazyDriverKeepsThePlainDecimaterQuality) {
  struct Case {
    uint32_t rings, segments, target;
  };
  for (const Case c : {Case{30, 190, 300}, Case{30, 190, 1000}, Case{56, 350, 600}}) {
    const Mesh mesh = generate::bumpy_disc(c.rings, c.segments, 8, 4);
    const param::Parameterization param = param::parameterize(mesh);
    Options lazy, plain;
    lazy.target_vertices = plain.target_vertices = c.target;
    plain.driver = Driver::openmesh;
    plain.guard_uv = false;
    const Proxy a = build_proxy(mesh, param, lazy), b = build_proxy(mesh, param, plain);
    const double qa = quadric_error(mesh, param, a), qb = quadric_error(mesh, param, b);
    const std::string what = std::to_string(mesh.positions.size()) + " V -> " + std::to_string(c.target);
    EXPECT_EQ(a.flipped, 0) << what;
    EXPECT_LE(qa, 1.1 * qb) << what << ": lazy " << qa << " vs plain DecimaterT " << qb;
    std::printf(
        "%s: quadric error lazy + uv guard %.4g, DecimaterT plain %.4g (%d uv flips); RMS %.4g vs %.4g\n",
        what.c_str(), qa, qb, b.flipped, rms_distance(mesh, a), rms_distance(mesh, b));
  }
}

TEST(Proxy, DefaultTargetIsOnePercentAtLeast64) {
  EXPECT_EQ(default_proxy_vertices(100000), 1000u);
  EXPECT_EQ(default_proxy_vertices(3000), 64u);
  EXPECT_EQ(default_proxy_vertices(50), 50u);
  const Mesh mesh = generate::bumpy_disc(40, 250, 6, 1);  // ~ 10k vertices
  const param::Parameterization param = param::parameterize(mesh);
  const Proxy proxy = build_proxy(mesh, param);
  EXPECT_EQ(proxy.target_vertices, default_proxy_vertices(uint32_t(mesh.positions.size())));
  EXPECT_LE(proxy.mesh.positions.size(), proxy.target_vertices + 8);
  expect_valid_proxy(mesh, param, proxy, "default target");
}

TEST(Proxy, FullTargetKeepsTheMesh) {
  const Mesh mesh = generate::square_grid(6);
  const param::Parameterization param = param::parameterize(mesh);
  Options o;
  o.target_vertices = uint32_t(mesh.positions.size());
  const Proxy proxy = build_proxy(mesh, param, o);
  EXPECT_EQ(proxy.mesh.triangles, mesh.triangles);
  expect_valid_proxy(mesh, param, proxy, "full");
}

TEST(Proxy, RejectsBadTargetsAndForeignParameterizations) {
  const Mesh mesh = generate::square_grid(10);
  const param::Parameterization param = param::parameterize(mesh);
  Options o;
  o.tiles = 65;  // tiles in [0, 64]
  EXPECT_THROW(build_proxy(mesh, param, o), InputError);
  o = {};
  o.target_vertices = 3;
  EXPECT_THROW(build_proxy(mesh, param, o), InputError);
  o.target_vertices = 101;
  try {
    build_proxy(mesh, param, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("[4, 100]"), std::string::npos) << e.what();
  }
  const param::Parameterization other = param::parameterize(generate::square_grid(5));
  EXPECT_THROW(build_proxy(mesh, other, {}), InputError);
}

// The tiled first phase of large discs (Options::tiles; forced here on smaller ones through
// tile_min_vertices): a valid proxy whose quadric error stays within 10 % of one phase over
// the whole mesh, and the same proxy, bit for bit, whatever the thread count.
TEST(Proxy, TiledFirstPhaseKeepsTheQualityAndIgnoresTheThreadCount) {
  struct Case {
    const char* name;
    Mesh mesh;
    uint32_t target;
  };
  const std::vector<Case> cases = {{"bumpy_disc", generate::bumpy_disc(60, 380, 8, 4), 400},
                                   {"finer_bumpy_disc", generate::bumpy_disc(90, 500, 12, 7), 450},
                                   {"tall_bump", generate::bump_disc(60, 380, 2.0, 0.08), 300}};
  for (const Case& c : cases) {
    const param::Parameterization param = param::parameterize(c.mesh);
    Options one_round, two_rounds, whole;
    one_round.target_vertices = two_rounds.target_vertices = whole.target_vertices = c.target;
    one_round.tile_min_vertices = two_rounds.tile_min_vertices = 1000;
    one_round.tiles = two_rounds.tiles = 4;
    one_round.tile_keep_second = 0;
    // A second tiled round runs when the first round's survivors are at least tile_vertices
    // (65,536 by default; 2000 here, so that these meshes have one, on 2 x 2 tiles).
    two_rounds.tile_vertices = 2000;
    whole.tiles = 1;
    const std::string what = std::string(c.name) + " (" + std::to_string(c.mesh.positions.size()) + " V)";
    const Proxy a = build_proxy(c.mesh, param, one_round), a2 = build_proxy(c.mesh, param, two_rounds),
                b = build_proxy(c.mesh, param, whole);
    expect_valid_proxy(c.mesh, param, a, what + " tiled");
    expect_valid_proxy(c.mesh, param, a2, what + " tiled, two rounds");
    EXPECT_NE(a.mesh.triangles, b.mesh.triangles) << what << ": the tiled phase did not run";
    EXPECT_NE(a2.mesh.triangles, a.mesh.triangles) << what << ": the second tiled round did not run";
    const double qa = quadric_error(c.mesh, param, a), qa2 = quadric_error(c.mesh, param, a2),
                 qb = quadric_error(c.mesh, param, b);
    EXPECT_LE(qa, 1.1 * qb) << what << ": tiled " << qa << " vs one phase " << qb;
    EXPECT_LE(qa2, 1.1 * qb) << what << ": two tiled rounds " << qa2 << " vs one phase " << qb;
    std::printf("%s: quadric error tiled %.4g, two rounds %.4g, one phase %.4g; RMS %.4g, %.4g vs %.4g\n",
                what.c_str(), qa, qa2, qb, rms_distance(c.mesh, a), rms_distance(c.mesh, a2),
                rms_distance(c.mesh, b));
    for (unsigned threads : {1u, 3u}) {
      set_host_threads(threads);
      const Proxy again = build_proxy(c.mesh, param, one_round),
                  again2 = build_proxy(c.mesh, param, two_rounds);
      set_host_threads(0);
      EXPECT_EQ(again.original_vertex, a.original_vertex) << what << ", " << threads << " threads";
      EXPECT_EQ(again.mesh.triangles, a.mesh.triangles) << what << ", " << threads << " threads";
      EXPECT_EQ(again2.original_vertex, a2.original_vertex)
          << what << ", two rounds, " << threads << " threads";
      EXPECT_EQ(again2.mesh.triangles, a2.mesh.triangles)
          << what << ", two rounds, " << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace meshwave::proxy
