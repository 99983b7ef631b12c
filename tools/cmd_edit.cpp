// `meshwave edit IN (--edits E.json | --proxy EDITED.glb) -o OUT [...]`
// (issue 6): moves the proxy by an edits script (docs/EDITS.md) or reads an
// edited proxy.glb, transfers the deformation through the wavelet
// synthesizer (docs/FILTERS.md) and writes the edited glTF.
#include <cstdio>
#include <filesystem>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/pipeline/edits.h"
#include "host/pipeline/session.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

int run_edit(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path input = args.positional().at(0);
  const auto output = args.value("output");
  if (!output) throw UsageError("edit needs an output file: -o OUT");
  if (same_file(input, *output))
    throw UsageError("edit: the output " + *output + " is the input; choose another");

  // Everything that can be checked before the long work is checked first.
  const synth::Filter filter = filter_from(args);
  const pipeline::SessionOptions options = session_options_from(args, filter);
  const ProxyEditSource edit_source = proxy_edit_from(args, "edit");

  progress("edit", "reading " + input.string());
  const io::Asset asset = load_session_input(args, input, options.backend);
  const std::vector<const io::LoadedMesh*> meshes = meshes_from(args, asset);
  std::vector<MeshResult> results;
  for (const io::LoadedMesh* loaded : meshes) {
    auto session = mesh_session_from(args, asset, *loaded, options);
    session->set_filter(filter);
    const std::vector<glm::dvec3> proxy_positions =
        edited_proxy_positions(edit_source, *session, meshes.size());
    progress("edit", "synthesizing mesh " + std::to_string(loaded->index) + " (" + filter.name + ")");
    std::vector<glm::dvec3> positions = session->edit(proxy_positions);
    trace("edit: edited");
    results.push_back(
        mesh_result("edit", *loaded, *session, std::move(positions), filter.name, args.flag("json")));
    trace("edit: measured the result");
  }
  write_mesh_results(args, "edit", asset, results, *output);
  trace("edit: wrote the output");
  return 0;
}

std::vector<OptionSpec> edit_options() {
  auto specs = session_option_specs();
  const auto edit = proxy_edit_option_specs();
  specs.insert(specs.begin(), edit.begin(), edit.end());
  return specs;
}

const CommandRegistrar registrar({
    "edit",
    "edit a mesh through its proxy and the wavelet synthesizer",
    "meshwave edit IN (--edits E.json | --proxy EDITED.glb) -o OUT [--prep DIR] [--filter F.json|PRESET] "
    "[--wavelet W] [--sampling MODE] [--resolution N] [--backend gpu|cpu] [--mesh I] [--as-morph-target] "
    "[--json]",
    "Prepares (or reads with --prep) the parameterization, proxy and sampling grid of every mesh of IN\n"
    "(closed and multi-part meshes are cut to discs part by part; docs/CLOSED_MESHES.md), moves\n"
    "the proxy (an edits script, docs/EDITS.md, or an edited proxy.glb matched by vertex order), and\n"
    "transfers the deformation to every vertex: f_M' = g_M f_M + g_D (f_M'i - f_Mi) in the wavelet\n"
    "domain (docs/FILTERS.md; default filter smooth-deformation), inverse transform, displacement\n"
    "interpolated at every vertex. Writes OUT with POSITION and NORMAL replaced and the rest of the\n"
    "asset kept (or the displacement as a morph target with --as-morph-target).",
    edit_options(),
    1,
    1,
    run_edit,
});

}  // namespace
}  // namespace meshwave::cli
