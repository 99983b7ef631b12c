// `meshwave bench --stage proxy [IN] [--vertices N] [--proxy-vertices N] [--runs K] [--openmesh]`:
// decimation of generated discs (or of IN) to a 2000-vertex proxy (or --proxy-vertices) by every driver: the
// lazy queue and OpenMesh's DecimaterT, each plain and uv-guarded; median wall and thread CPU time over
// --runs, and the proxy's quality (distance of the original vertices to it, quadric error, uv flips,
// slivers).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <vector>

#include "host/common/timings.h"
#include "host/param/parameterize.h"
#include "host/proxy/proxy.h"
#include "host/render/surface_distance.h"
#include "host/sampling/sample.h"
#include "tools/bench/meshes.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

// Area-weighted plane quadrics of a mesh's vertices (Garland & Heckbert, as ModQuadricT builds
// them): 10 coefficients (upper triangle of the 4x4 matrix) per vertex.
std::vector<double> vertex_quadrics(const Mesh& mesh) {
  std::vector<double> q(mesh.positions.size() * 10, 0.0);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    glm::dvec3 normal = glm::cross(b - a, c - a);
    double area = glm::length(normal);
    if (!(area > 0.0)) continue;
    normal /= area;
    area *= 0.5;
    const double plane[4] = {normal.x, normal.y, normal.z, -glm::dot(normal, a)};
    for (int k = 0; k < 3; ++k) {
      double* qv = &q[size_t(t[k]) * 10];
      for (int i = 0, idx = 0; i < 4; ++i)
        for (int j = i; j < 4; ++j) qv[idx++] += area * plane[i] * plane[j];
    }
  }
  return q;
}

double quadric_at(const double* q, const glm::dvec3& x) {
  const double p[4] = {x.x, x.y, x.z, 1.0};
  double e = 0.0;
  for (int i = 0, idx = 0; i < 4; ++i)
    for (int j = i; j < 4; ++j) e += (i == j ? 1.0 : 2.0) * q[idx++] * p[i] * p[j];
  return e;
}

// Every triangle in one plane: all quadric costs are 0.
bool is_flat(const Mesh& mesh) {
  glm::dvec3 first(0.0);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 n =
        glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
    if (!(glm::length(n) > 0.0)) continue;
    const glm::dvec3 u = glm::normalize(n);
    if (first == glm::dvec3(0.0)) first = u;
    if (std::abs(glm::dot(u, first)) < 1.0 - 1e-12) return false;
  }
  return true;
}

int bench_proxy(const Args& args) {
  const uint32_t n = uint32_t(args.int_or("vertices", 100000));
  const int runs = int(std::max(1LL, args.int_or("runs", 3)));
  nlohmann::json results = nlohmann::json::array();
  // The flat grid is left out: every quadric cost on it is 0, which measures tie-breaking only.
  for (const BenchMesh& bm : bench_meshes(args, n, false)) {
    // The input uv come from one fixed solver (UMFPACK), so proxy figures do not move with the
    // parameterization's default.
    param::ParameterizeOptions param_options;
    param_options.solver = param::Solver::umfpack;
    const param::Parameterization param = param::parameterize(bm.mesh, param_options);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& p : bm.mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = glm::length(hi - lo);
    struct Variant {
      const char* name;
      bool guard;
      proxy::Driver driver;
      uint32_t tiles = proxy::Options{}.tiles;
      uint32_t tile_keep_second = proxy::Options{}.tile_keep_second;
    };
    std::vector<Variant> variants = {Variant{"lazy-uvguard", true, proxy::Driver::lazy_queue},
                                     Variant{"lazy-plain", false, proxy::Driver::lazy_queue}};
    // Large discs: the default's tiled first phase beside one phase over the whole mesh.
    if (bm.mesh.positions.size() >= proxy::Options{}.tile_min_vertices) {
      variants.insert(variants.begin() + 1,
                      Variant{"lazy-uvguard-1phase", true, proxy::Driver::lazy_queue, 1});
      // The tiles' first round only (no second tiled round before the whole mesh).
      variants.insert(variants.begin() + 1, Variant{"lazy-uvguard-1round", true, proxy::Driver::lazy_queue,
                                                    proxy::Options{}.tiles, 0});
    }
    // On a flat mesh every quadric cost is 0 and OpenMesh's DecimaterT (which breaks no ties)
    // grows fans around a few vertices: at 100k vertices it did not finish in 120 s here.
    const bool flat = is_flat(bm.mesh);
    if (flat && !args.flag("quiet"))
      std::fprintf(stderr, "proxy %-12s flat: OpenMesh DecimaterT variants skipped (all costs 0)\n",
                   bm.name.c_str());
    // Above 300k vertices DecimaterT takes minutes per run (about 40 s per 1M-vertex variant
    // here); --openmesh runs it anyway.
    const bool large = bm.mesh.positions.size() > 300000 && !args.flag("openmesh");
    if (!flat && large && !args.flag("quiet"))
      std::fprintf(stderr,
                   "proxy %-12s %zu vertices: OpenMesh DecimaterT variants skipped (--openmesh runs them)\n",
                   bm.name.c_str(), bm.mesh.positions.size());
    if (!flat && !large) {
      variants.push_back({"openmesh-plain", false, proxy::Driver::openmesh});
      variants.push_back({"openmesh-uvguard", true, proxy::Driver::openmesh});
    }
    const std::vector<double> quadrics = vertex_quadrics(bm.mesh);
    for (const Variant& variant : variants) {
      proxy::Options o;
      const long long asked = args.int_or("proxy-vertices", 2000);
      if (asked < 0 || asked > 0xffffffffll) throw UsageError("--proxy-vertices must be a vertex count >= 0");
      o.target_vertices = asked == 0
                              ? proxy::default_proxy_vertices(uint32_t(bm.mesh.positions.size()))
                              : std::min<uint32_t>(uint32_t(asked), uint32_t(bm.mesh.positions.size()));
      o.guard_uv = variant.guard;
      o.driver = variant.driver;
      o.tiles = variant.tiles;
      o.tile_keep_second = variant.tile_keep_second;
      std::vector<double> ms, cpu;
      proxy::Proxy proxy;
      for (int r = 0; r < runs; ++r) {
        const double c0 = thread_cpu_ms();
        StageTimes times;
        proxy = proxy::build_proxy(bm.mesh, param, o, &times);
        cpu.push_back(thread_cpu_ms() - c0);
        ms.push_back(times.ms("proxy"));
      }
      // Quality: distance of 4000 seeded original vertices to the proxy surface (RMS, max,
      // relative to the bounding-box diagonal), and slivers (min 3D angle < 5 degrees).
      uint64_t state = 12345;
      const int samples = 4000;
      std::vector<glm::dvec3> seeded(samples);
      for (glm::dvec3& p : seeded) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        p = bm.mesh.positions[(state >> 33) % bm.mesh.positions.size()];
      }
      std::vector<double> distances(samples);
      render::distances_to_surface(distances, seeded, proxy.mesh);
      double sum_sq = 0.0, worst = 0.0;
      for (const double d : distances) {
        sum_sq += d * d;
        worst = std::max(worst, d);
      }
      // Quadric error: each original vertex's plane quadric at the proxy vertex it went to (the
      // vertex of largest barycentric weight where its uv lies in the proxy), summed; relative to
      // diagonal^2 times the mesh's 3D area (both quadrics and distances scale so).
      const std::vector<sampling::Location> where =
          sampling::locate(param.uv, proxy.uv, proxy.mesh.triangles, Backend::cpu);
      double quadric_error = 0.0, area = 0.0;
      for (size_t v = 0; v < where.size(); ++v) {
        const sampling::Location& at = where[v];
        const float barycentric[3] = {at.b0, at.b1, at.b2};
        int k = 0;
        for (int i = 1; i < 3; ++i)
          if (barycentric[i] > barycentric[k]) k = i;
        quadric_error +=
            quadric_at(&quadrics[v * 10], proxy.mesh.positions[proxy.mesh.triangles[at.triangle][k]]);
      }
      for (const glm::uvec3& t : bm.mesh.triangles)
        area += 0.5 * glm::length(glm::cross(bm.mesh.positions[t.y] - bm.mesh.positions[t.x],
                                             bm.mesh.positions[t.z] - bm.mesh.positions[t.x]));
      quadric_error /= diagonal * diagonal * area;
      int slivers = 0;
      for (const glm::uvec3& t : proxy.mesh.triangles)
        for (int k = 0; k < 3; ++k) {
          const glm::dvec3 a = proxy.mesh.positions[t[k]], b = proxy.mesh.positions[t[(k + 1) % 3]],
                           c = proxy.mesh.positions[t[(k + 2) % 3]];
          const double cosv = glm::dot(glm::normalize(b - a), glm::normalize(c - a));
          if (std::acos(std::clamp(cosv, -1.0, 1.0)) < 5.0 * M_PI / 180.0) {
            ++slivers;
            break;
          }
        }
      const double rms = std::sqrt(sum_sq / samples) / diagonal;
      if (!args.flag("quiet"))
        std::fprintf(stderr,
                     "proxy %-12s %8zu V %6zu F -> %5zu V  %-17s %9.1f ms (cpu %8.1f)  uv flips %d  rms %.2e "
                     " max %.2e  quadric %.3e  slivers %d\n",
                     bm.name.c_str(), bm.mesh.positions.size(), bm.mesh.triangles.size(),
                     proxy.mesh.positions.size(), variant.name, median(ms), median(cpu), proxy.flipped, rms,
                     worst / diagonal, quadric_error, slivers);
      results.push_back({{"mesh", bm.name},
                         {"vertices", bm.mesh.positions.size()},
                         {"faces", bm.mesh.triangles.size()},
                         {"variant", variant.name},
                         {"proxy_vertices", proxy.mesh.positions.size()},
                         {"median_ms", median(ms)},
                         {"median_cpu_ms", median(cpu)},
                         {"runs", runs},
                         {"uv_flipped", proxy.flipped},
                         {"rms_distance", rms},
                         {"max_distance", worst / diagonal},
                         {"quadric_error", quadric_error},
                         {"slivers", slivers}});
    }
  }
  nlohmann::json out = {{"stage", "proxy"}, {"results", results}};
  if (args.flag("json")) print_json(out.dump());
  return 0;
}

const BenchRegistrar bench_proxy_registrar(
    {"proxy", "proxy decimation to 2000 vertices: lazy vs OpenMesh driver, plain vs uv-guarded",
     bench_proxy});

}  // namespace
}  // namespace meshwave::cli
