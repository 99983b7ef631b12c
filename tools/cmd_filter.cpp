// `meshwave filter IN --filter F.json|PRESET -o OUT [...]` (issue 6; paper
// Fig. 3c-e): no proxy edit, only g_M on the mesh's own spectrum — enhance
// or smooth its details — then the displacement at every vertex.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/pipeline/session.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

int run_filter(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path input = args.positional().at(0);
  const auto output = args.value("output");
  if (!output) throw UsageError("filter needs an output file: -o OUT");
  if (!args.has("filter"))
    throw UsageError("filter needs --filter F.json or a preset (e.g. enhance-details=2)");
  if (same_file(input, *output))
    throw UsageError("filter: the output " + *output + " is the input; choose another");
  const synth::Filter filter = filter_from(args);
  const pipeline::SessionOptions options = session_options_from(args, filter);

  progress("filter", "reading " + input.string());
  const io::Asset asset = load_session_input(args, input, options.backend);
  std::vector<MeshResult> results;
  for (const io::LoadedMesh* loaded : meshes_from(args, asset)) {
    auto session = mesh_session_from(args, asset, *loaded, options);
    progress("filter", "synthesizing mesh " + std::to_string(loaded->index) + " (" + filter.name + ")");
    std::vector<glm::dvec3> positions = session->edit(session->proxy().positions, filter);
    results.push_back(
        mesh_result("filter", *loaded, *session, std::move(positions), filter.name, args.flag("json")));
  }
  write_mesh_results(args, "filter", asset, results, *output);
  return 0;
}

const CommandRegistrar registrar({
    "filter",
    "filter a mesh's own wavelet spectrum (enhance or smooth details)",
    "meshwave filter IN --filter F.json|PRESET -o OUT [--prep DIR] [--wavelet W] [--sampling MODE] "
    "[--resolution N] [--backend gpu|cpu] [--mesh I] [--part K] [--as-morph-target] [--json]",
    "Samples every mesh of IN (or --mesh I; closed and multi-part meshes are cut to discs part by\n"
    "part, docs/CLOSED_MESHES.md) on its parameterization, scales its wavelet spectrum by the filter's g_M\n"
    "(docs/FILTERS.md: presets enhance-details[=K], smooth-details[=K], or a JSON file with per\n"
    "level, band, channel and region gains) and moves every vertex by the resulting displacement.",
    session_option_specs(),
    1,
    1,
    run_filter,
});

}  // namespace
}  // namespace meshwave::cli
