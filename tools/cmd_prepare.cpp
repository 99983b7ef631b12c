// `meshwave prepare IN -o DIR [--mesh I] [--proxy-vertices N] [--corners a,b,c,d]
//  [--param meanvalue|uniform|cotangent|stretch] [--json]` (issue 3 "Command line"):
// steps 1-2 of the pipeline, parameterization and proxy, written to DIR for later stages.
#include <cstdio>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/memory.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/generate/generate.h"
#include "host/param/parameterize.h"
#include "host/pipeline/mesh_session.h"
#include "host/pipeline/option_names.h"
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

  param::ParameterizeOptions param_options;
  param_options.method = pipeline::parse_param_method(args.value_or("param", "meanvalue"));
  if (auto c = args.value("corners")) param_options.corners = parse_corners("corners", *c);
  param_options.solver =
      pipeline::parse_param_solver(args.value_or("solver", to_string(param::ParameterizeOptions{}.solver)));
  proxy::Options proxy_options;
  const long long target = args.int_or("proxy-vertices", 0);
  if (target < 0 || target > 0xffffffffll)
    throw InputError("--proxy-vertices " + std::to_string(target) + " is out of range (a vertex count >= 4)");
  if (args.has("proxy-vertices") && target < 4)
    throw InputError("--proxy-vertices " + std::to_string(target) + " is out of range (a vertex count >= 4)");
  proxy_options.target_vertices = uint32_t(target);

  progress("prepare", "reading " + input.string());
  io::LoadOptions load;
  load.hash_file = true;  // the prepare cache's key
  const io::Asset asset = io::load_asset(input, load);
  const pipeline::MeshPartsOptions parts = parts_options_from(args);
  // Step 4 at prepare time: the relaxed grid is kept in the cache, so an edit with
  // --prep at this resolution and sampling does not relax again.
  const sampling::SamplingOptions sampling = sampling_options_from(args);
  const Backend backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  const std::vector<const io::LoadedMesh*> meshes = meshes_from(args, asset);
  std::vector<pipeline::PreparedMesh> prepared;
  std::vector<StageTimes> prepare_times;  // per mesh, as `prepared`
  for (const io::LoadedMesh* loaded : meshes) {
    progress("prepare", "mesh " + std::to_string(loaded->index) + " (" +
                            std::to_string(loaded->mesh.positions.size()) + " V, " +
                            std::to_string(loaded->mesh.triangles.size()) + " F, " +
                            to_string(param_options.method) + ")");
    prepared.push_back(pipeline::prepare_mesh(asset, *loaded, param_options, proxy_options, sampling, backend,
                                              parts, &prepare_times.emplace_back()));
    trace("prepare: prepared the mesh");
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
  // The parameterization pictures are drawn and written on a thread of their
  // own while the proxy vertex order and the cache are written (each of the
  // two takes about 0.2 s at 1M vertices, one core each).
  struct PictureJob {
    std::filesystem::path path;
    const pipeline::PreparedPart* part;
  };
  std::vector<PictureJob> picture_jobs;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const io::LoadedMesh& loaded = *meshes[m];
    const pipeline::PreparedMesh& prep = prepared[m];
    const StageTimes& times = prepare_times[m];
    cache_entries.push_back({loaded.index, &prep});
    const std::string suffix = one ? "" : "_mesh" + std::to_string(loaded.index);
    std::vector<uint32_t> mesh_vertex;
    const Mesh proxy = pipeline::welded_proxy(prep, &mesh_vertex);
    const std::filesystem::path proxy_file = dir / ("proxy" + suffix + ".glb");
    if (!proxy.triangles.empty()) {
      io::PlainMeshOptions glb;
      glb.name = "meshwave proxy of " + (loaded.name.empty() ? input.filename().string() : loaded.name);
      // TEXCOORD_0 = the proxy's uv when the mesh is one disc (a cut mesh's seam vertices have two).
      if (prep.parts.size() == 1 && !prep.parts[0].cut.was_cut &&
          prep.parts[0].action == pipeline::PartAction::edited)
        glb.uv = prep.parts[0].proxy.uv;
      io::write_plain_mesh(proxy_file, proxy, glb);
      trace("prepare: wrote the proxy");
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
      picture_jobs.push_back({dir / picture, &p});
      files.push_back((dir / picture).string());
    }
    nlohmann::json report;
    report["mesh"] = loaded.index;
    report["proxy"] = {{"vertices", proxy.positions.size()},
                       {"faces", proxy.triangles.size()},
                       {"file", proxy_file.string()}};
    report["parts"] = parts_json(prep, times);
    report["ms"] = {
        {"cut", times.ms("cut")}, {"parameterize", times.ms("parameterize")}, {"proxy", times.ms("proxy")}};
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
  std::future<void> pictures = std::async(std::launch::async, [&picture_jobs] {
    for (const PictureJob& job : picture_jobs) {
      const pipeline::PreparedPart& p = *job.part;
      proxy::draw_parameterization(p.param.uv, p.cut.disc.triangles, &p.proxy).write_png(job.path);
    }
  });
  write_file_atomic(dir / "proxy_vertices.json", order.dump() + "\n");
  pipeline::write_mesh_preparations(dir / kPrepareCacheFile,
                                    pipeline::prepare_cache_key(asset, param_options, proxy_options, parts),
                                    cache_entries);
  trace("prepare: wrote the cache");
  pictures.get();  // rethrows a failed picture's error
  trace("prepare: drew and wrote the parameterization pictures");

  nlohmann::json out;
  out["input"] = input.string();
  out["meshes"] = mesh_reports;
  // One mesh that is one disc: its parameterization and proxy at the top level too
  // (a cut mesh's are in meshes[].parts[], in the cut disc's indices).
  const pipeline::PreparedPart* single = nullptr;
  if (one && prepared[0].parts.size() == 1 && prepared[0].parts[0].action == pipeline::PartAction::edited &&
      !prepared[0].parts[0].cut.was_cut)
    single = &prepared[0].parts[0];
  const auto single_ms = [&](std::string_view stage) {
    return prepare_times[0].ms(pipeline::part_stage(0, stage));
  };
  if (one) out["mesh"] = meshes[0]->index;
  if (single) {
    const param::Parameterization& param = single->param;
    const proxy::Proxy& proxy = single->proxy;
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
                               {"ms", single_ms("parameterize")}};
    out["proxy"] = {{"vertices", mesh_reports[0]["proxy"]["vertices"]},
                    {"faces", mesh_reports[0]["proxy"]["faces"]},
                    {"flipped", proxy.flipped},
                    {"target_vertices", proxy.target_vertices},
                    {"first_phase_tiles", proxy.first_phase_tiles},
                    {"uv_area_sum", proxy.uv_area_sum},
                    {"ms", single_ms("proxy")}};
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
            to_string(p.param.method), p.param.flipped, p.param.stretch_l2,
            prepare_times[m].ms(pipeline::part_stage(k, "parameterize")), p.proxy.mesh.positions.size(),
            p.proxy.flipped, prepare_times[m].ms(pipeline::part_stage(k, "proxy")));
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
     {"fold-clip", "C",
      "adaptive sampling: where the density flow does not converge and its full rounds fold (a cut "
      "closed scan), a second pass with g clipped to [1/C, C] (default 8; 0: off, the relaxation then "
      "runs; docs/SAMPLING.md \"Hard surfaces\")"},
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

}  // namespace
}  // namespace meshwave::cli
