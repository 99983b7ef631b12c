// `meshwave info IN [--json] [--weld-tolerance T]`: per mesh, the raw and
// welded counts and the welded topology (issue 2 "Command line" contract).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "host/common/errors.h"
#include "host/common/timings.h"
#include "host/mesh/topology.h"
#include "host/pipeline/mesh_session.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

const char* format_name(io::AssetFormat f) {
  switch (f) {
    case io::AssetFormat::gltf:
      return "gltf";
    case io::AssetFormat::glb:
      return "glb";
    case io::AssetFormat::off:
      return "off";
    case io::AssetFormat::obj:
      return "obj";
    case io::AssetFormat::ply:
      return "ply";
  }
  return "?";
}

int run_info(const Args& args) {
  io::LoadOptions options;
  options.weld_tolerance = args.double_or("weld-tolerance", 0.0);
  if (!(options.weld_tolerance >= 0.0))
    throw UsageError("--weld-tolerance must be >= 0 (got " + args.value_or("weld-tolerance", "") + ")");
  const io::Asset asset = io::load_asset(args.positional().at(0), options);

  nlohmann::json out;
  out["file"] = asset.path.string();
  out["format"] = format_name(asset.format);
  // Compression the file used, decoded when read (docs/FORMATS.md).
  out["decoded_extensions"] = asset.decoded_extensions;
  out["weld_tolerance"] = options.weld_tolerance;
  out["meshes"] = nlohmann::json::array();
  // Scene totals: every instance of the default scene counted once (instances
  // never weld to each other), as ../shared/data/README.md counts them.
  std::size_t scene_instances = 0, scene_vertices = 0, scene_faces = 0, scene_loops = 0, scene_components = 0;
  long long scene_genus = 0;
  bool scene_genus_defined = true;
  for (const io::LoadedMesh& lm : asset.meshes) {
    const TopologyReport r = topology(lm.mesh);
    const std::size_t n = lm.instances.size();
    scene_instances += n;
    scene_vertices += n * r.vertices;
    scene_faces += n * r.faces;
    scene_loops += n * r.boundary_loops;
    scene_components += n * r.components;
    if (n && !r.genus) scene_genus_defined = false;
    if (r.genus) scene_genus += static_cast<long long>(n) * *r.genus;
    nlohmann::json m;
    m["index"] = lm.index;
    m["name"] = lm.name;
    m["primitives"] = lm.primitives.size();
    m["instances"] = lm.instances.size();
    nlohmann::json skipped = nlohmann::json::array();
    for (std::size_t p = 0; p < lm.primitives.size(); ++p)
      if (!lm.primitives[p].used)
        skipped.push_back({{"primitive", p}, {"reason", lm.primitives[p].skipped_reason}});
    m["skipped_primitives"] = skipped;
    m["raw"] = {{"vertices", lm.raw_vertices}, {"faces", lm.raw_triangles}};
    m["welded"] = {{"vertices", r.vertices},
                   {"faces", r.faces},
                   {"edges", r.edges},
                   {"components", r.components},
                   {"boundary_loops", r.boundary_loops},
                   {"boundary_edges", r.boundary_edges},
                   {"euler", r.euler},
                   {"genus", r.genus ? nlohmann::json(*r.genus) : nlohmann::json(nullptr)},
                   {"non_manifold_edges", r.non_manifold_edges},
                   {"non_manifold_vertices", r.non_manifold_vertices},
                   {"degenerate_faces", r.degenerate_faces},
                   {"dropped_faces", lm.dropped_triangles},
                   {"orientable", r.orientable},
                   {"is_disc", r.is_disc}};
    // What prepare, edit and filter will do with it (docs/CLOSED_MESHES.md).
    nlohmann::json plan;
    std::string plan_line;
    if (!lm.mesh.triangles.empty()) {
      try {
        StageTimes times;
        const pipeline::PreparedMesh prepared = pipeline::cut_parts(lm.mesh, 256, {}, &times);
        plan["parts"] = parts_json(prepared, times);
        std::size_t cut = 0, discs = 0, small = 0, seam = 0;
        for (const auto& p : prepared.parts) {
          if (p.action == pipeline::PartAction::follows_proxy)
            ++small;
          else if (p.cut.was_cut)
            ++cut, seam += p.cut.seam_edges;
          else
            ++discs;
        }
        plan["summary"] = {{"discs", discs}, {"cut", cut}, {"seam_edges", seam}, {"too_small", small}};
        if (prepared.parts.size() == 1 && discs == 1) {
          plan_line = "edited as it is (a disc)";
        } else if (prepared.parts.size() == 1 && cut == 1) {
          const auto& p = prepared.parts[0];
          plan_line = "cut along " + std::to_string(p.cut.seam_edges) + " seam edges (genus " +
                      std::to_string(p.cut.genus) + ", " + std::to_string(p.cut.boundary_loops) +
                      " boundary loops), then edited";
        } else {
          plan_line = std::to_string(prepared.parts.size()) + " parts: " + std::to_string(discs) +
                      " discs, " + std::to_string(cut) + " cut (" + std::to_string(seam) + " seam edges), " +
                      std::to_string(small) + " too small to filter (they follow their proxy)";
        }
      } catch (const InputError& e) {
        plan["error"] = e.what();
        plan_line = std::string("cannot be edited: ") + e.what();
      }
      m["plan"] = plan;
    }
    out["meshes"].push_back(std::move(m));
    if (!args.flag("json")) {
      std::printf("mesh %d%s: %zu primitive%s, raw %zu V / %zu F, welded %s\n", lm.index,
                  lm.name.empty() ? "" : (" \"" + lm.name + "\"").c_str(), lm.primitives.size(),
                  lm.primitives.size() == 1 ? "" : "s", lm.raw_vertices, lm.raw_triangles,
                  describe(r).c_str());
      if (!plan_line.empty()) std::printf("  meshwave will: %s\n", plan_line.c_str());
      for (std::size_t p = 0; p < lm.primitives.size(); ++p)
        if (!lm.primitives[p].used)
          std::printf("  primitive %zu skipped: %s\n", p, lm.primitives[p].skipped_reason.c_str());
    }
  }
  out["scene"] = {{"instances", scene_instances},
                  {"vertices", scene_vertices},
                  {"faces", scene_faces},
                  {"boundary_loops", scene_loops},
                  {"components", scene_components},
                  {"genus", scene_genus_defined ? nlohmann::json(scene_genus) : nlohmann::json(nullptr)}};
  if (args.flag("json"))
    print_json(out.dump());
  else {
    std::printf("scene: %zu mesh instances, %zu V, %zu F, %zu components, %zu boundary loops\n",
                scene_instances, scene_vertices, scene_faces, scene_components, scene_loops);
    for (const std::string& name : asset.decoded_extensions)
      std::printf("decoded %s (written back uncompressed)\n", name.c_str());
  }
  return 0;
}

const CommandRegistrar registrar({
    "info",
    "report the meshes of a glTF/OFF/OBJ/PLY file and their welded topology",
    "meshwave info IN [--json] [--weld-tolerance T]",
    "Reads IN (.gltf, .glb, .off, .obj, .ply; Draco- and meshopt-compressed glTF are\n"
    "decoded), checks every accessor, buffer view,\n"
    "reference and position, welds each mesh's triangle primitives by position in the\n"
    "mesh's local space, and prints per mesh: primitives (non-triangle ones are listed\n"
    "as skipped), raw and welded vertex/face counts, edges, connected components,\n"
    "boundary loops, Euler characteristic, genus, non-manifold edges and vertices,\n"
    "degenerate faces and whether it is a disc, and what prepare/edit/filter will do with it\n"
    "(edit a disc as it is; cut a closed or higher-genus part along N seam edges; leave parts\n"
    "too small to filter following their proxy). Bad input: one line on stderr, exit 1.",
    {{"json", "", "print one JSON object {\"meshes\": [{index, name, primitives, welded: {...}}]}"},
     {"weld-tolerance", "T", "weld vertices closer than T (local units); default 0 = exact position match"}},
    1,
    1,
    run_info,
});

}  // namespace
}  // namespace meshwave::cli
