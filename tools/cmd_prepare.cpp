// `meshwave prepare IN -o DIR [--mesh I] [--proxy-vertices N] [--corners a,b,c,d]
//  [--param meanvalue|uniform|cotangent|stretch] [--json]` (issue 3 "Command line"):
// steps 1-2 of the pipeline, parameterization and proxy, written to DIR for later stages.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/memory.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/generate/generate.h"
#include "host/mesh/io.h"
#include "host/param/parameterize.h"
#include "host/pipeline/prepare_cache.h"
#include "host/proxy/param_plot.h"
#include "host/proxy/proxy.h"
#include "host/sampling/sample.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

int run_prepare(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path input = args.positional().at(0);
  const auto output = args.value("output");
  if (!output) throw UsageError("prepare needs an output folder: -o DIR");
  const std::filesystem::path dir = *output;

  ParameterizeOptions param_options;
  param_options.method = parse_param_method(args.value_or("param", "meanvalue"));
  if (auto c = args.value("corners")) param_options.corners = parse_corners("corners", *c);
  param_options.solver = parse_param_solver(args.value_or("solver", to_string(ParameterizeOptions{}.solver)));
  ProxyOptions proxy_options;
  const long long target = args.int_or("proxy-vertices", 0);
  if (target < 0 || target > 0xffffffffll)
    throw InputError("--proxy-vertices " + std::to_string(target) + " is out of range (a vertex count >= 4)");
  if (args.has("proxy-vertices") && target < 4)
    throw InputError("--proxy-vertices " + std::to_string(target) + " is out of range (a vertex count >= 4)");
  proxy_options.target_vertices = uint32_t(target);

  progress("prepare", "reading " + input.string());
  const Asset asset = load_asset(input);
  const pipeline::MeshPartsOptions parts = parts_options_from(args);
  // Step 4 at prepare time: the relaxed grid is kept in the cache, so an edit with
  // --prep at this resolution and sampling does not relax again.
  const sampling::SamplingOptions sampling = sampling_options_from(args);
  const Backend backend = parse_backend(args.value_or("backend", "gpu"));
  const std::vector<const LoadedMesh*> meshes = meshes_from(args, asset);
  std::vector<pipeline::PreparedMesh> prepared;
  for (const LoadedMesh* loaded : meshes) {
    progress("prepare", "mesh " + std::to_string(loaded->index) + " (" +
                            std::to_string(loaded->mesh.positions.size()) + " V, " +
                            std::to_string(loaded->mesh.triangles.size()) + " F, " +
                            to_string(param_options.method) + ")");
    prepared.push_back(
        pipeline::prepare_mesh(asset, *loaded, param_options, proxy_options, sampling, backend, parts));
    for (const pipeline::PreparedPart& p : prepared.back().parts) {
      if (p.param.flipped > 0)
        progress("prepare", "warning: " + std::to_string(p.param.flipped) +
                                " triangles have non-positive uv area with " + to_string(p.param.method) +
                                " weights (the map is not bijective)");
    }
  }

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw IoError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");

  const bool one = meshes.size() == 1;
  nlohmann::json mesh_reports = nlohmann::json::array(), files = nlohmann::json::array();
  nlohmann::json order_meshes = nlohmann::json::array();
  std::vector<std::pair<int, const pipeline::PreparedMesh*>> cache_entries;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const LoadedMesh& loaded = *meshes[m];
    const pipeline::PreparedMesh& prep = prepared[m];
    cache_entries.push_back({loaded.index, &prep});
    const std::string suffix = one ? "" : "_mesh" + std::to_string(loaded.index);
    std::vector<uint32_t> mesh_vertex;
    const Mesh proxy = pipeline::welded_proxy(prep, &mesh_vertex);
    const std::filesystem::path proxy_file = dir / ("proxy" + suffix + ".glb");
    if (!proxy.triangles.empty()) {
      PlainMeshOptions glb;
      glb.name = "meshwave proxy of " + (loaded.name.empty() ? input.filename().string() : loaded.name);
      // TEXCOORD_0 = the proxy's uv when the mesh is one disc (a cut mesh's seam vertices have two).
      if (prep.parts.size() == 1 && !prep.parts[0].cut.was_cut &&
          prep.parts[0].action == pipeline::PartAction::edited)
        glb.uv = prep.parts[0].proxy.uv;
      write_plain_mesh(proxy_file, proxy, glb);
    }
    nlohmann::json order;
    order["mesh"] = loaded.index;
    order["proxy"] = proxy_file.filename().string();
    nlohmann::json original = nlohmann::json::array();
    for (uint32_t v : mesh_vertex) original.push_back(v == kNoVertex ? -1 : int64_t(v));
    order["original_vertex"] = original;
    if (prep.parts.size() == 1 && !prep.parts[0].cut.was_cut &&
        prep.parts[0].action == pipeline::PartAction::edited)
      order["corners"] = prep.parts[0].proxy.corners;
    order_meshes.push_back(order);
    for (std::size_t k = 0; k < prep.parts.size(); ++k) {
      const pipeline::PreparedPart& p = prep.parts[k];
      if (p.action != pipeline::PartAction::edited) continue;
      const std::string picture = one && prep.parts.size() == 1
                                      ? "param.png"
                                      : "param" + suffix + "_part" + std::to_string(k) + ".png";
      draw_parameterization(p.param.uv, p.cut.disc.triangles, &p.proxy).write_png(dir / picture);
      files.push_back((dir / picture).string());
    }
    nlohmann::json report;
    report["mesh"] = loaded.index;
    report["proxy"] = {{"vertices", proxy.positions.size()},
                       {"faces", proxy.triangles.size()},
                       {"file", proxy_file.string()}};
    report["parts"] = parts_json(prep);
    report["ms"] = {{"cut", prep.cut_ms}, {"parameterize", prep.parameterize_ms}, {"proxy", prep.proxy_ms}};
    mesh_reports.push_back(report);
  }
  // Vertex order of each proxy: proxy vertex i is welded input vertex original_vertex[i]
  // (-1: a vertex the cut inserted to split a chord).
  nlohmann::json order;
  order["format"] = "meshwave proxy vertex order";
  order["version"] = 2;
  order["input"] = input.string();
  if (one) {
    for (auto& [key, value] : order_meshes[0].items()) order[key] = value;
  } else {
    order["meshes"] = order_meshes;
  }
  write_file_atomic(dir / "proxy_vertices.json", order.dump() + "\n");
  pipeline::write_mesh_preparations(dir / kPrepareCacheFile,
                                    pipeline::prepare_cache_key(asset, param_options, proxy_options, parts),
                                    cache_entries);

  nlohmann::json out;
  out["input"] = input.string();
  out["meshes"] = mesh_reports;
  // One mesh that is one disc: its parameterization and proxy at the top level too
  // (a cut mesh's are in meshes[].parts[], in the cut disc's indices).
  const pipeline::PreparedPart* single = nullptr;
  if (one && prepared[0].parts.size() == 1 && prepared[0].parts[0].action == pipeline::PartAction::edited &&
      !prepared[0].parts[0].cut.was_cut)
    single = &prepared[0].parts[0];
  if (one) out["mesh"] = meshes[0]->index;
  if (single) {
    const Parameterization& param = single->param;
    const Proxy& proxy = single->proxy;
    out["parameterization"] = {{"method", to_string(param.method)},
                               {"vertices", single->cut.disc.positions.size()},
                               {"faces", single->cut.disc.triangles.size()},
                               {"flipped", param.flipped},
                               {"stretch_l2", param.stretch_l2},
                               {"stretch_l2_initial", param.stretch_l2_initial},
                               {"corners", param.corners},
                               {"corners_moved_for_ears", param.corners_moved},
                               {"uv_area_sum", param.uv_area_sum},
                               {"residual", param.residual},
                               {"solver", to_string(param_options.solver)},
                               {"ms", param.ms}};
    out["proxy"] = {{"vertices", mesh_reports[0]["proxy"]["vertices"]},
                    {"faces", mesh_reports[0]["proxy"]["faces"]},
                    {"flipped", proxy.flipped},
                    {"target_vertices", proxy.target_vertices},
                    {"uv_area_sum", proxy.uv_area_sum},
                    {"ms", proxy.ms}};
  }
  out["files"] = {{"proxy", one ? (dir / "proxy.glb").string() : dir.string() + "/proxy_mesh<I>.glb"},
                  {"proxy_vertices", (dir / "proxy_vertices.json").string()},
                  {"pictures", files},
                  {"picture", files.empty() ? std::string() : files[0].get<std::string>()},
                  {"cache", (dir / kPrepareCacheFile).string()}};
  out["peak_memory_bytes"] = peak_memory_bytes();
  out["threads"] = host_threads();
  if (args.flag("json")) {
    print_json(out.dump());
  } else {
    for (std::size_t m = 0; m < meshes.size(); ++m) {
      const auto& prep = prepared[m];
      for (std::size_t k = 0; k < prep.parts.size(); ++k) {
        const auto& p = prep.parts[k];
        std::printf("mesh %d part %zu: %zu V, %zu F, ", meshes[m]->index, k, p.part.mesh.positions.size(),
                    p.part.mesh.triangles.size());
        if (p.action != pipeline::PartAction::edited) {
          std::printf("%s\n", p.reason.c_str());
          continue;
        }
        if (p.cut.was_cut)
          std::printf("cut along %zu seam edges (genus %d, %zu boundary loops), ", p.cut.seam_edges,
                      p.cut.genus, p.cut.boundary_loops);
        std::printf(
            "parameterization %s, %d flipped, L2 stretch %.4g, %.1f ms; proxy %zu V, %d flipped, %.1f ms\n",
            to_string(p.param.method), p.param.flipped, p.param.stretch_l2, p.param.ms,
            p.proxy.mesh.positions.size(), p.proxy.flipped, p.proxy.ms);
      }
    }
    std::printf("wrote %s, %s, %zu picture(s), %s\n",
                (one ? (dir / "proxy.glb").string() : dir.string() + "/proxy_mesh<I>.glb").c_str(),
                (dir / "proxy_vertices.json").string().c_str(), files.size(),
                (dir / kPrepareCacheFile).string().c_str());
  }
  return 0;
}

const CommandRegistrar registrar({
    "prepare",
    "parameterize every mesh onto the square (closed and multi-part meshes cut to discs) and build its "
    "editable proxy (steps 1-2)",
    "meshwave prepare IN -o DIR [--mesh I] [--proxy-vertices N] [--corners a,b,c,d] "
    "[--param meanvalue|uniform|cotangent|stretch] [--solver amg|umfpack|sparselu] [--json] [--quiet]",
    "For every mesh of IN (or --mesh I): splits it into its connected parts, cuts each part\n"
    "that is not a disc open along a cut graph (docs/CLOSED_MESHES.md), maps each disc onto\n"
    "[0,1]^2 (Floater mean-value weights by default; the boundary by arc length onto the\n"
    "perimeter, four corners automatic or given), decimates it to the proxy (quadric\n"
    "decimation that never flips a uv triangle and keeps every seam vertex), locates every\n"
    "vertex in the proxy's uv triangulation, and relaxes the sampling grid (--sampling,\n"
    "--resolution). Writes DIR/proxy.glb (the welded proxy to edit; proxy_mesh<I>.glb per mesh\n"
    "when there are several; TEXCOORD_0 is its uv when the mesh is one disc),\n"
    "DIR/proxy_vertices.json (proxy vertex i = welded input vertex original_vertex[i]),\n"
    "DIR/param*.png (each disc's uv triangulation with the proxy's edges) and\n"
    "DIR/prepare.cache (versioned, with the relaxed grid; later stages refuse it for another\n"
    "input or other options).",
    {{"output", "DIR", "output folder (created when missing); -o DIR"},
     {"mesh", "I", "glTF mesh index; default: every mesh"},
     {"part", "K", "only part K (a connected component) of the mesh"},
     {"sampling", "MODE",
      "the sampling grid relaxed now and kept in the cache: adaptive (default), zhou, adaptive-literal, or "
      "regular "
      "(nothing to keep)"},
     {"resolution", "N", "grid side of the kept grid (default 256; each part gets its share of the area)"},
     {"backend", "gpu|cpu",
      "where the relaxation runs (default gpu; edits on the other backend relax again)"},
     {"proxy-vertices", "N", "proxy vertex count; default 1% of the vertices, at least 64"},
     {"corners", "a,b,c,d", "boundary vertices (welded indices, boundary order) at (0,0),(1,0),(1,1),(0,1)"},
     {"param", "METHOD", "meanvalue (default), uniform, cotangent or stretch (Yoshizawa 2004)"},
     {"solver", "NAME",
      "amg (default; AMG-preconditioned GMRES, UMFPACK if it does not converge), umfpack or sparselu "
      "(Eigen)"},
     {"json", "", "print one JSON object {parameterization: {...}, proxy: {...}, files: {...}}"},
     {"quiet", "", "no progress on stderr"}},
    1,
    1,
    run_prepare,
});

// ---- meshwave bench --stage param | proxy -----------------------------------------------

struct BenchMesh {
  std::string name;
  Mesh mesh;
};

// Generated discs of about `n` vertices: a regular grid, a polar disc with bumps, and an
// irregular jittered disc with slivers (or the mesh of IN when one is given).
std::vector<BenchMesh> bench_meshes(const Args& args, uint32_t n, bool with_grid = true) {
  std::vector<BenchMesh> out;
  if (!args.positional().empty()) {
    const LoadedMesh m = load_mesh(args.positional()[0], int(args.int_or("mesh", -1)));
    out.push_back({std::filesystem::path(args.positional()[0]).filename().string(), m.mesh});
    return out;
  }
  const uint32_t side = uint32_t(std::lround(std::sqrt(double(n))));
  const uint32_t rings = uint32_t(std::lround(std::sqrt(double(n) / M_PI)));
  const uint32_t segments = uint32_t(std::lround(2.0 * M_PI * rings));
  if (with_grid) out.push_back({"grid", generate::square_grid(side)});
  out.push_back({"bumpy_disc", generate::bumpy_disc(rings, segments, 12, 1)});
  out.push_back({"sliver_disc", generate::sliver_disc(rings, segments, n / 100, 2)});
  return out;
}

// CPU time of the calling thread in ms (less disturbed than wall time on a shared machine).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

int bench_param(const Args& args) {
  const uint32_t n = uint32_t(args.int_or("vertices", 100000));
  const int runs = int(std::max(1LL, args.int_or("runs", 3)));
  const char* blas_threads = std::getenv("OPENBLAS_NUM_THREADS");
  struct Variant {
    const char* name;
    ParamSolver solver;
    ParamOrdering ordering;
  };
  // The first row is the reference of max_uv_difference_to_first.
  const Variant variants[] = {{"umfpack-amd", ParamSolver::umfpack, ParamOrdering::amd},
                              {"amg", ParamSolver::amg, ParamOrdering::amd},
                              {"umfpack-nd", ParamSolver::umfpack, ParamOrdering::nested_dissection},
                              {"sparselu", ParamSolver::eigen_sparse_lu, ParamOrdering::amd}};
  nlohmann::json results = nlohmann::json::array();
  for (const BenchMesh& bm : bench_meshes(args, n)) {
    std::vector<glm::dvec2> reference;
    for (const Variant& variant : variants) {
      if (args.has("solver")) {
        // --solver a,b,...: variant names (umfpack-amd, amg, ...) or solver names (umfpack: both orderings).
        bool wanted = false;
        std::stringstream list(*args.value("solver"));
        for (std::string token; std::getline(list, token, ',');)
          wanted = wanted || token == variant.name ||
                   (token.find('-') == std::string::npos && parse_param_solver(token) == variant.solver);
        if (!wanted) continue;
      }
      ParameterizeOptions o;
      o.solver = variant.solver;
      o.ordering = variant.ordering;
      std::vector<double> ms, cpu;
      Parameterization p;
      for (int r = 0; r < runs; ++r) {
        const double c0 = thread_cpu_ms();
        p = parameterize(bm.mesh, o);
        cpu.push_back(thread_cpu_ms() - c0);
        ms.push_back(p.ms);
      }
      double diff = 0.0;
      if (reference.empty()) reference = p.uv;
      for (size_t v = 0; v < p.uv.size(); ++v) diff = std::max(diff, glm::length(p.uv[v] - reference[v]));
      nlohmann::json row = {{"mesh", bm.name},
                            {"vertices", bm.mesh.positions.size()},
                            {"solver", variant.name},
                            {"median_ms", median(ms)},
                            {"median_cpu_ms", median(cpu)},
                            {"runs", runs},
                            {"openblas_threads", blas_threads ? blas_threads : "default"},
                            {"flipped", p.flipped},
                            {"residual", p.residual},
                            {"iterations", p.solver_iterations},
                            {"solved_by", to_string(p.solver)},
                            {"fell_back", p.solver_fell_back},
                            {"max_uv_difference_to_first", diff}};
      if (!args.flag("quiet"))
        std::fprintf(
            stderr,
            "param %-12s %8zu V %-12s %9.1f ms (cpu %9.1f ms)  flipped %d  residual %.1e  diff %.1e%s%s\n",
            bm.name.c_str(), bm.mesh.positions.size(), variant.name, median(ms), median(cpu), p.flipped,
            p.residual, diff,
            p.solver_iterations ? ("  iterations " + std::to_string(p.solver_iterations)).c_str() : "",
            p.solver_fell_back ? "  (fell back to UMFPACK)" : "");
      results.push_back(row);
    }
  }
  nlohmann::json out = {{"stage", "param"}, {"results", results}};
  if (args.flag("json")) print_json(out.dump());
  return 0;
}

// Distance from point p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                               const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return glm::length(p - a);
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return glm::length(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + ab * (d1 / (d1 - d3))));
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return glm::length(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + ac * (d2 / (d2 - d6))));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));
  const double denom = 1.0 / (va + vb + vc);
  return glm::length(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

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
    ParameterizeOptions param_options;
    param_options.solver = ParamSolver::umfpack;
    const Parameterization param = parameterize(bm.mesh, param_options);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& p : bm.mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = glm::length(hi - lo);
    struct Variant {
      const char* name;
      bool guard;
      ProxyDriver driver;
    };
    std::vector<Variant> variants = {Variant{"lazy-uvguard", true, ProxyDriver::lazy_queue},
                                     Variant{"lazy-plain", false, ProxyDriver::lazy_queue}};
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
      variants.push_back({"openmesh-plain", false, ProxyDriver::openmesh});
      variants.push_back({"openmesh-uvguard", true, ProxyDriver::openmesh});
    }
    const std::vector<double> quadrics = vertex_quadrics(bm.mesh);
    for (const Variant& variant : variants) {
      ProxyOptions o;
      o.target_vertices = std::min<uint32_t>(2000, uint32_t(bm.mesh.positions.size()));
      o.guard_uv = variant.guard;
      o.driver = variant.driver;
      std::vector<double> ms, cpu;
      Proxy proxy;
      for (int r = 0; r < runs; ++r) {
        const double c0 = thread_cpu_ms();
        proxy = build_proxy(bm.mesh, param, o);
        cpu.push_back(thread_cpu_ms() - c0);
        ms.push_back(proxy.ms);
      }
      // Quality: distance of 4000 seeded original vertices to the proxy surface (RMS, max,
      // relative to the bounding-box diagonal), and slivers (min 3D angle < 5 degrees).
      uint64_t state = 12345;
      double sum_sq = 0.0, worst = 0.0;
      const int samples = 4000;
      for (int s = 0; s < samples; ++s) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const glm::dvec3 p = bm.mesh.positions[(state >> 33) % bm.mesh.positions.size()];
        double d = 1e300;
        for (const glm::uvec3& t : proxy.mesh.triangles)
          d = std::min(d, point_triangle_distance(p, proxy.mesh.positions[t.x], proxy.mesh.positions[t.y],
                                                  proxy.mesh.positions[t.z]));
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

const BenchRegistrar bench_param_registrar(
    {"param",
     "mean-value parameterization: UMFPACK (AMD, nested dissection) vs AMG-preconditioned GMRES vs "
     "Eigen SparseLU",
     bench_param});
const BenchRegistrar bench_proxy_registrar(
    {"proxy", "proxy decimation to 2000 vertices: lazy vs OpenMesh driver, plain vs uv-guarded",
     bench_proxy});

}  // namespace
}  // namespace meshwave::cli
