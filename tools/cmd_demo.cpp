// `meshwave demo [-o DIR]` (issue 6): the README's first command. Generates a
// detailed disc (no downloaded asset), prepares its session, runs an edit
// and two filters, writes every result and says where.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/generate/generate.h"
#include "host/pipeline/edits.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/session.h"
#include "host/render/render.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

// A unit disc with a few smooth bumps and a fine ripple: coarse shape for the
// edit to move, fine detail for the filters to enhance or smooth.
Mesh detailed_disc() {
  Mesh mesh = generate::bumpy_disc(48, 144, 8, 11, 0.2);
  for (auto& p : mesh.positions) p.z += 0.012 * std::sin(45.0 * p.x) * std::sin(45.0 * p.y);
  return mesh;
}

int run_demo(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path dir = args.value_or("output", "meshwave-demo");
  pipeline::SessionOptions options;
  options.backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  options.sampling.resolution = pipeline::checked_resolution(args.int_or("resolution", 256), "--resolution");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw IoError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");

  const auto input = dir / "disc.glb";
  io::PlainMeshOptions plain;
  plain.name = "meshwave demo disc";
  io::write_plain_mesh(input, detailed_disc(), plain);
  progress("demo", "generated " + input.string());
  const io::Asset asset = io::load_asset(input);
  const io::LoadedMesh& loaded = io::select_mesh(asset, 0);
  pipeline::EditSession session(loaded.mesh, options);

  io::PlainMeshOptions proxy_glb;
  proxy_glb.name = "meshwave demo proxy";
  proxy_glb.uv = session.proxy().uv;
  io::write_plain_mesh(dir / "proxy.glb", session.proxy().mesh, proxy_glb);

  // The edit: lift the proxy vertices within 0.35 of the disc's centre.
  const char* edits_text = R"({
  "operations": [
    {"select": {"sphere": {"center": [0, 0, 0], "radius": 0.35}}, "translate": [0, 0, 0.35]},
    {"select": {"box": {"min": [0.5, -1, -1], "max": [1, 1, 1]}}, "rotate": {"axis": [0, 1, 0], "degrees": -15, "pivot": [0.5, 0, 0]}}
  ]
}
)";
  write_file_atomic(dir / "edits.json", std::string(edits_text));
  pipeline::EditScript script = pipeline::parse_edit_script(edits_text, (dir / "edits.json").string());
  pipeline::EditReport report;
  const auto moved = pipeline::apply_edit_script(script, session.proxy().mesh.positions, {}, &report);
  for (const auto& w : report.warnings) std::fprintf(stderr, "meshwave: warning: %s\n", w.c_str());

  nlohmann::json results = nlohmann::json::array();
  auto run = [&](const std::string& name, const std::vector<glm::dvec3>& proxy, const std::string& filter) {
    const auto positions = session.edit(proxy, synth::preset_filter(filter));
    const auto file = dir / (name + ".glb");
    io::write_asset(asset, loaded.index, positions, file);
    // Before/after picture beside the glTF, coloured by displacement.
    Mesh after = loaded.mesh;
    after.positions = positions;
    render::RenderOptions view;
    view.width = 960;
    view.height = 420;
    view.up_axis = 'z';
    view.elevation_deg = 35.0;
    view.backend = options.backend;
    render::ComparisonOptions comparison;
    comparison.color_by_distance = true;
    comparison.first_label = "input";
    comparison.second_label = filter;
    const auto picture = dir / (name + ".png");
    render::render_comparison(loaded.mesh, after, view, comparison).render.image.write_png(picture);
    results.push_back({{"file", file.string()},
                       {"picture", picture.string()},
                       {"filter", filter},
                       {"max_displacement", pipeline::max_displacement(loaded.mesh.positions, positions)},
                       {"ms", session.last_timings().total}});
    progress("demo", "wrote " + file.string() + " (" + filter + ", " +
                         std::to_string(session.last_timings().total) + " ms)");
  };
  run("edited", moved, "smooth-deformation");
  run("edited-identity-filter", moved, "identity");
  run("enhanced", session.proxy().mesh.positions, "enhance-details=3");
  run("smoothed", session.proxy().mesh.positions, "smooth-details=3");

  if (args.flag("json")) {
    nlohmann::json j;
    j["demo"] = {{"folder", dir.string()},
                 {"input", input.string()},
                 {"proxy", (dir / "proxy.glb").string()},
                 {"edits", (dir / "edits.json").string()},
                 {"vertices", loaded.mesh.positions.size()},
                 {"proxy_vertices", session.proxy().mesh.positions.size()},
                 {"resolution", options.sampling.resolution},
                 {"backend", to_string(options.backend)},
                 {"prepare_ms", session.prepare_timings().total},
                 {"results", results}};
    print_json(j.dump());
  } else {
    std::printf("meshwave demo: %zu-vertex disc, proxy of %zu vertices, %ux%u grid, %s\n",
                loaded.mesh.positions.size(), session.proxy().mesh.positions.size(),
                options.sampling.resolution, options.sampling.resolution, to_string(options.backend));
    std::printf("  input        %s\n  proxy        %s\n  edits        %s\n", input.string().c_str(),
                (dir / "proxy.glb").string().c_str(), (dir / "edits.json").string().c_str());
    for (const auto& r : results)
      std::printf("  %-18s %s (picture: %s)\n", r["filter"].get<std::string>().c_str(),
                  r["file"].get<std::string>().c_str(), r["picture"].get<std::string>().c_str());
    std::printf("Re-run the edit yourself: meshwave edit %s --edits %s -o edited.glb\n",
                input.string().c_str(), (dir / "edits.json").string().c_str());
  }
  return 0;
}

const CommandRegistrar registrar({
    "demo",
    "generate a detailed disc, edit and filter it, write the results",
    "meshwave demo [-o DIR] [--resolution N] [--backend gpu|cpu] [--json]",
    "Generates a disc with bumps and a fine ripple (DIR/disc.glb), prepares it, lifts its middle\n"
    "through the proxy (DIR/edits.json) with the smooth-deformation and identity filters, enhances\n"
    "and smooths its details, and writes each result as a .glb in DIR (default ./meshwave-demo)\n"
    "with a before/after picture (.png, coloured by displacement) beside it.",
    {{"output", "DIR", "output folder (default meshwave-demo)"},
     {"resolution", "N", "sampling grid N x N (default 256)"},
     {"backend", "gpu|cpu", "where the edits run (default gpu)"},
     {"json", "", "print one JSON object"},
     {"quiet", "", "no progress on stderr"}},
    0,
    0,
    run_demo,
});

}  // namespace
}  // namespace meshwave::cli
