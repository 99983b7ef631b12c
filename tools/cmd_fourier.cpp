// `meshwave fourier IN (--edits E.json | --proxy EDITED.glb) -o DIR [...]`:
// the same proxy edit and filter through the wavelet synthesizer and through
// a Fourier one (host/pipeline/fourier_compare.h; the paper's Fig. 5j),
// writing both results, a picture and how far each spreads.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/mesh/io.h"
#include "host/pipeline/edits.h"
#include "host/pipeline/fourier_compare.h"
#include "host/pipeline/session.h"
#include "host/render/render.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

// log10 of each vertex's displacement relative to `peak`, floored at -6.
std::vector<double> log_displacement(const Mesh& mesh, const std::vector<glm::dvec3>& positions,
                                     double peak) {
  std::vector<double> values(mesh.positions.size());
  for (std::size_t v = 0; v < values.size(); ++v)
    values[v] = std::log10(std::max(glm::length(positions[v] - mesh.positions[v]) / peak, 1e-6));
  return values;
}

nlohmann::json measures_json(const pipeline::FourierComparison::Measures& m) {
  return {
      {"max_displacement", m.max_displacement}, {"far_max", m.far_max}, {"far_rms", m.far_rms}, {"ms", m.ms}};
}

int run_fourier(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path input = args.positional().at(0);
  const auto output = args.value("output");
  if (!output) throw UsageError("fourier needs an output folder: -o DIR");
  const double far_distance = args.double_or("far-distance", 0.15);
  if (!(far_distance > 0 && far_distance < 1)) throw UsageError("--far-distance must be in (0, 1)");
  const synth::Filter filter = filter_from(args);
  const pipeline::SessionOptions options = session_options_from(args, filter);
  const ProxyEditSource edit_source = proxy_edit_from(args, "fourier");

  progress("fourier", "reading " + input.string());
  const Asset asset = load_asset(input);
  const LoadedMesh& loaded = select_mesh(asset, mesh_index_from(args));
  auto session = session_from(args, asset, loaded, options);
  const std::vector<glm::dvec3> proxy_positions = edited_proxy_positions(edit_source, *session);
  progress("fourier", "synthesizing with wavelets (" + session->wavelet() + ") and with the 2D DFT");
  pipeline::FourierCompareOptions compare;
  compare.far_distance = far_distance;
  const pipeline::FourierComparison c =
      pipeline::compare_with_fourier(*session, proxy_positions, filter, compare);

  const std::filesystem::path dir = *output;
  std::filesystem::create_directories(dir);
  write_asset(asset, loaded.index, c.wavelet_positions, dir / "wavelet.glb");
  write_asset(asset, loaded.index, c.fourier_positions, dir / "fourier.glb");
  // Both coloured by log10 of the displacement relative to the largest move.
  const double peak = std::max({c.wavelet.max_displacement, c.fourier.max_displacement, 1e-300});
  Mesh wavelet_mesh = loaded.mesh, fourier_mesh = loaded.mesh;
  wavelet_mesh.positions = c.wavelet_positions;
  fourier_mesh.positions = c.fourier_positions;
  const render::Panel panels[] = {
      {&wavelet_mesh, log_displacement(loaded.mesh, c.wavelet_positions, peak),
       "wavelets (" + session->wavelet() + ")"},
      {&fourier_mesh, log_displacement(loaded.mesh, c.fourier_positions, peak), "fourier (2D DFT)"}};
  render::RenderOptions view;
  view.width = 720;
  view.height = 330;
  view.elevation_deg = 35.0;
  view.up_axis = args.value_or("up", "y") == "z" ? 'z' : 'y';
  view.backend = options.backend;
  const render::ColorScale scale{-6.0, 0.0, "log10(d / max d), d = vertex move"};
  render::render_panels(panels, view, scale).image.write_png(dir / "compare.png");
  progress("fourier", "wrote " + (dir / "wavelet.glb").string() + ", fourier.glb and compare.png");

  if (args.flag("json")) {
    nlohmann::json j;
    j["fourier"] = {{"vertices", loaded.mesh.positions.size()},
                    {"far_distance", far_distance},
                    {"far_vertices", c.far_vertices},
                    {"filter", filter.name},
                    {"wavelet", session->wavelet()},
                    {"resolution", session->grid().resolution},
                    {"backend", to_string(session->edit_backend())},
                    {"raw", measures_json(c.raw)},
                    {"wavelet_synthesis", measures_json(c.wavelet)},
                    {"fourier_synthesis", measures_json(c.fourier)}};
    j["output"] = dir.string();
    print_json(j.dump());
  } else if (!args.flag("quiet")) {
    std::printf("far vertices (> %.2f in uv from the edit): %zu of %zu\n", far_distance, c.far_vertices,
                loaded.mesh.positions.size());
    std::printf("  wavelets: max move %.3g, far max %.3g, far RMS %.3g\n", c.wavelet.max_displacement,
                c.wavelet.far_max, c.wavelet.far_rms);
    std::printf("  fourier:  max move %.3g, far max %.3g, far RMS %.3g\n", c.fourier.max_displacement,
                c.fourier.far_max, c.fourier.far_rms);
  }
  return 0;
}

std::vector<OptionSpec> fourier_options() {
  std::vector<OptionSpec> specs = {
      {"output", "DIR", "folder for wavelet.glb, fourier.glb and compare.png"},
      {"far-distance", "D",
       "uv distance from the edit beyond which a move counts as spreading (default 0.15)"},
      {"up", "y|z", "the world's up axis of the picture (default y)"},
  };
  for (const OptionSpec& s : proxy_edit_option_specs()) specs.push_back(s);
  for (const OptionSpec& s : session_option_specs())
    if (s.name != "output" && s.name != "as-morph-target") specs.push_back(s);
  return specs;
}

const CommandRegistrar registrar({
    "fourier",
    "the same edit through wavelets and through a 2D Fourier transform, side by side",
    "meshwave fourier IN (--edits E.json | --proxy EDITED.glb) -o DIR [--filter F.json|PRESET] "
    "[--far-distance D] [--prep DIR] [--wavelet W] [--sampling MODE] [--resolution N] [--backend gpu|cpu] "
    "[--json]",
    "Runs the proxy edit through the wavelet synthesizer (as meshwave edit) and through the same\n"
    "synthesizer over a 2D DFT of the grid signals (the filter's gains on dyadic frequency bands;\n"
    "paper Fig. 5j), writes DIR/wavelet.glb, DIR/fourier.glb and DIR/compare.png (both coloured by\n"
    "log10 of the displacement), and reports how much each moves the vertices far from the edit.",
    fourier_options(),
    1,
    1,
    run_fourier,
});

}  // namespace
}  // namespace meshwave::cli
