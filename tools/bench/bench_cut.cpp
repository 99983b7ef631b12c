// `meshwave bench --stage cut [IN]`: cutting closed parts to discs
// (host/mesh/cut.h) against the parameterization and proxy of the cut disc,
// medians over --runs, on IN's meshes or on generated closed meshes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/generate/generate.h"
#include "host/mesh/cut.h"
#include "host/param/parameterize.h"
#include "host/pipeline/mesh_session.h"
#include "host/proxy/proxy.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int bench_cut(const Args& args) {
  const int runs = int(std::max(1LL, args.int_or("runs", 5)));
  std::vector<std::pair<std::string, Mesh>> meshes;
  if (!args.positional().empty()) {
    const io::Asset asset = io::load_asset(args.positional()[0]);
    for (const io::LoadedMesh& lm : asset.meshes)
      if (!lm.mesh.triangles.empty())
        meshes.push_back({std::filesystem::path(args.positional()[0]).filename().string() + " mesh " +
                              std::to_string(lm.index),
                          lm.mesh});
  } else {
    const uint32_t n = uint32_t(args.int_or("vertices", 40000));
    const uint32_t side = uint32_t(std::lround(std::sqrt(n / 2.0)));
    meshes.push_back({"uv_sphere", generate::uv_sphere(side, 2 * side, 8, 1)});
    meshes.push_back({"torus", generate::torus(2 * side, side, 1.0, 0.4, 0.1)});
    meshes.push_back({"double_torus", generate::double_torus(uint32_t(std::lround(std::sqrt(n / 62.0))))});
  }
  nlohmann::json results = nlohmann::json::array();
  for (const auto& [name, mesh] : meshes) {
    const std::string problem = first_manifold_problem(mesh);
    if (!problem.empty()) {
      std::fprintf(stderr, "cut %s: skipped (%s)\n", name.c_str(), problem.c_str());
      continue;
    }
    const pipeline::PreparedMesh prepared = pipeline::cut_parts(mesh, 256);
    for (std::size_t k = 0; k < prepared.parts.size(); ++k) {
      const pipeline::PreparedPart& part = prepared.parts[k];
      if (part.action != pipeline::PartAction::edited) continue;
      const proxy::Options proxy_options = pipeline::part_proxy_options(prepared, k, {});
      std::vector<double> cut_ms, param_ms, proxy_ms;
      DiscCut cut;
      for (int r = 0; r < runs; ++r) {
        StageTimes times;
        cut = cut_to_disc(part.part.mesh, {}, &times);
        cut_ms.push_back(times.ms("cut"));
        const param::Parameterization param = param::parameterize(cut.disc, {}, &times);
        param_ms.push_back(times.ms("parameterize"));
        Stopwatch watch;
        proxy::build_proxy(cut.disc, param, proxy_options);
        proxy_ms.push_back(watch.ms());
      }
      const double c = median(cut_ms), p = median(param_ms), x = median(proxy_ms);
      results.push_back({{"mesh", name},
                         {"part", k},
                         {"vertices", part.part.mesh.positions.size()},
                         {"faces", part.part.mesh.triangles.size()},
                         {"genus", cut.genus},
                         {"boundary_loops", cut.boundary_loops},
                         {"seam_edges", cut.seam_edges},
                         {"cut_median_ms", c},
                         {"parameterize_median_ms", p},
                         {"proxy_median_ms", x},
                         {"cut_over_parameterize", p > 0 ? c / p : 0.0},
                         {"runs", runs}});
      if (!args.flag("quiet"))
        std::fprintf(
            stderr,
            "cut %-22s %7zu V genus %d loops %zu: seam %5zu edges, cut %7.1f ms, parameterize %7.1f ms "
            "(cut/param %.2f), proxy %7.1f ms\n",
            name.c_str(), part.part.mesh.positions.size(), cut.genus, cut.boundary_loops, cut.seam_edges, c,
            p, p > 0 ? c / p : 0.0, x);
    }
  }
  if (args.flag("json")) print_json(nlohmann::json({{"stage", "cut"}, {"results", results}}).dump());
  return 0;
}

const BenchRegistrar bench_cut_registrar(
    {"cut",
     "cutting closed and higher-genus parts to discs, against parameterizing and decimating the cut disc",
     bench_cut});

}  // namespace
}  // namespace meshwave::cli
