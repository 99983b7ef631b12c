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
#include <optional>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/mesh/normals.h"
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

nlohmann::json measures_json(const pipeline::FourierComparison::Measures& m, double ms) {
  return {
      {"max_displacement", m.max_displacement}, {"far_max", m.far_max}, {"far_rms", m.far_rms}, {"ms", ms}};
}

// The proxy vertex nearest the middle of the square's bottom side, and the
// one nearest the centre: the two probes of --probe.
void probe_vertices(const pipeline::EditSession& session, uint32_t& border, uint32_t& interior) {
  const auto& uv = session.proxy().uv;
  double best_border = 1e300, best_interior = 1e300;
  for (uint32_t i = 0; i < uv.size(); ++i) {
    const double db = uv[i].y <= 1e-9 ? std::abs(uv[i].x - 0.5) : 1e300;
    const double di = glm::length(uv[i] - glm::dvec2(0.5));
    if (db < best_border) best_border = db, border = i;
    if (di < best_interior) best_interior = di, interior = i;
  }
  if (best_border > 1e299) throw InputError("fourier --probe: the proxy has no vertex on the bottom side");
}

// The proxy with vertex `v` lifted by `lift` along its angle-weighted normal.
std::vector<glm::dvec3> lifted_proxy(const pipeline::EditSession& session, uint32_t v, double lift) {
  std::vector<glm::dvec3> positions = session.proxy().mesh.positions;
  positions[v] += lift * angle_weighted_normals(session.proxy().mesh)[v];
  return positions;
}

void write_comparison(const pipeline::FourierComparison& c, const io::Asset& asset,
                      const io::LoadedMesh& loaded, const pipeline::EditSession& session, const Args& args,
                      Backend backend, const std::filesystem::path& dir, const std::string& prefix) {
  io::write_asset(asset, loaded.index, c.wavelet_positions, dir / (prefix + "wavelet.glb"));
  io::write_asset(asset, loaded.index, c.fourier_positions, dir / (prefix + "fourier.glb"));
  // Both coloured by log10 of the displacement relative to the largest move.
  const double peak = std::max({c.wavelet.max_displacement, c.fourier.max_displacement, 1e-300});
  Mesh wavelet_mesh = loaded.mesh, fourier_mesh = loaded.mesh;
  wavelet_mesh.positions = c.wavelet_positions;
  fourier_mesh.positions = c.fourier_positions;
  const render::Panel panels[] = {
      {&wavelet_mesh, log_displacement(loaded.mesh, c.wavelet_positions, peak),
       "wavelets (" + session.wavelet() + ")"},
      {&fourier_mesh, log_displacement(loaded.mesh, c.fourier_positions, peak), "fourier (2D DFT)"}};
  render::RenderOptions view;
  view.width = 720;
  view.height = 330;
  view.elevation_deg = 35.0;
  view.up_axis = args.value_or("up", "y") == "z" ? 'z' : 'y';
  view.backend = backend;
  const render::ColorScale scale{-6.0, 0.0, "log10(d / max d), d = vertex move"};
  render::render_panels(panels, view, scale).image.write_png(dir / (prefix + "compare.png"));
  progress("fourier", "wrote " + (dir / (prefix + "wavelet.glb")).string() + ", " + prefix +
                          "fourier.glb and " + prefix + "compare.png");
}

// `times`: compare_with_fourier's (the raw deformation is not timed: 0).
nlohmann::json comparison_json(const pipeline::FourierComparison& c, const StageTimes& times) {
  return {{"far_vertices", c.far_vertices},
          {"raw", measures_json(c.raw, 0.0)},
          {"wavelet_synthesis", measures_json(c.wavelet, times.ms("wavelet"))},
          {"fourier_synthesis", measures_json(c.fourier, times.ms("fourier"))}};
}

void print_comparison(const char* what, const pipeline::FourierComparison& c, double far_distance,
                      const char* far_in, std::size_t vertices) {
  std::printf("%sfar vertices (> %.2f in %s from the edit): %zu of %zu\n", what, far_distance, far_in,
              c.far_vertices, vertices);
  std::printf("  wavelets: max move %.3g, far max %.3g, far RMS %.3g\n", c.wavelet.max_displacement,
              c.wavelet.far_max, c.wavelet.far_rms);
  std::printf("  fourier:  max move %.3g, far max %.3g, far RMS %.3g\n", c.fourier.max_displacement,
              c.fourier.far_max, c.fourier.far_rms);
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
  const bool probe = args.flag("probe");
  std::optional<ProxyEditSource> edit_source;
  if (probe) {
    if (args.has("edits") || args.has("proxy"))
      throw UsageError("fourier --probe makes its own edits: give no --edits or --proxy");
  } else {
    edit_source = proxy_edit_from(args, "fourier");
  }
  const double lift_share = args.double_or("lift", 0.05);
  if (!(std::abs(lift_share) > 0 && std::abs(lift_share) < 1))
    throw UsageError("--lift must be a non-zero share of the diagonal in (-1, 1)");

  progress("fourier", "reading " + input.string());
  const io::Asset asset = load_session_input(args, input, options.backend);
  const io::LoadedMesh& loaded = io::select_mesh(asset, mesh_index_from(args));
  auto session = session_from(args, asset, loaded, options);
  pipeline::FourierCompareOptions compare;
  compare.far_distance = far_distance;
  compare.far_in = pipeline::parse_far_distances(args.value_or("far-in", "grid"));
  const std::filesystem::path dir = *output;
  std::filesystem::create_directories(dir);
  nlohmann::json j;
  j["fourier"] = {{"vertices", loaded.mesh.positions.size()},
                  {"far_distance", far_distance},
                  {"far_in", pipeline::to_string(compare.far_in)},
                  {"filter", filter.name},
                  {"wavelet", session->wavelet()},
                  {"boundary", wavelet::to_string(session->options().boundary)},
                  {"resolution", session->grid().resolution},
                  {"backend", to_string(session->edit_backend())}};
  if (probe) {
    uint32_t border = 0, interior = 0;
    probe_vertices(*session, border, interior);
    const double lift = lift_share * pipeline::bounding_box_diagonal(loaded.mesh.positions);
    progress("fourier", "probing border proxy vertex " + std::to_string(border) + " and interior vertex " +
                            std::to_string(interior));
    StageTimes border_times, inside_times;
    const auto at_border = pipeline::compare_with_fourier(*session, lifted_proxy(*session, border, lift),
                                                          filter, compare, &border_times);
    write_comparison(at_border, asset, loaded, *session, args, options.backend, dir, "border-");
    const auto inside = pipeline::compare_with_fourier(*session, lifted_proxy(*session, interior, lift),
                                                       filter, compare, &inside_times);
    write_comparison(inside, asset, loaded, *session, args, options.backend, dir, "interior-");
    j["fourier"]["lift"] = lift;
    j["fourier"]["border"] = comparison_json(at_border, border_times);
    j["fourier"]["border"]["proxy_vertex"] = border;
    j["fourier"]["interior"] = comparison_json(inside, inside_times);
    j["fourier"]["interior"]["proxy_vertex"] = interior;
    if (args.flag("json")) {
      j["output"] = dir.string();
      print_json(j.dump());
    } else if (!args.flag("quiet")) {
      print_comparison("border edit: ", at_border, far_distance, pipeline::to_string(compare.far_in),
                       loaded.mesh.positions.size());
      print_comparison("interior edit: ", inside, far_distance, pipeline::to_string(compare.far_in),
                       loaded.mesh.positions.size());
    }
    return 0;
  }
  const std::vector<glm::dvec3> proxy_positions = edited_proxy_positions(*edit_source, *session);
  progress("fourier", "synthesizing with wavelets (" + session->wavelet() + ") and with the 2D DFT");
  StageTimes times;
  const pipeline::FourierComparison c =
      pipeline::compare_with_fourier(*session, proxy_positions, filter, compare, &times);
  write_comparison(c, asset, loaded, *session, args, options.backend, dir, "");

  if (args.flag("json")) {
    const nlohmann::json measured = comparison_json(c, times);
    for (auto item = measured.begin(); item != measured.end(); ++item)
      j["fourier"][item.key()] = item.value();
    j["output"] = dir.string();
    print_json(j.dump());
  } else if (!args.flag("quiet")) {
    print_comparison("", c, far_distance, pipeline::to_string(compare.far_in), loaded.mesh.positions.size());
  }
  return 0;
}

std::vector<OptionSpec> fourier_options() {
  std::vector<OptionSpec> specs = {
      {"output", "DIR", "folder for wavelet.glb, fourier.glb and compare.png"},
      {"far-distance", "D", "distance from the edit beyond which a move counts as spreading (default 0.15)"},
      {"far-in", "uv|grid",
       "measure that distance in the sampling grid's index space (default), where a filter's reach is a "
       "number of samples, or in uv (the same under regular sampling; docs/FOURIER.md)"},
      {"up", "y|z", "the world's up axis of the picture (default y)"},
      {"probe", "",
       "instead of --edits/--proxy: lift the proxy vertex nearest the middle of the bottom border, then the "
       "one nearest the centre, and report both (border-*.glb/png, interior-*.glb/png)"},
      {"lift", "S", "--probe: the lift along the vertex normal, as a share of the diagonal (default 0.05)"},
  };
  for (const OptionSpec& s : proxy_edit_option_specs()) specs.push_back(s);
  for (const OptionSpec& s : session_option_specs())
    if (s.name != "output" && s.name != "as-morph-target") specs.push_back(s);
  return specs;
}

const CommandRegistrar registrar({
    "fourier",
    "the same edit through wavelets and through a 2D Fourier transform, side by side",
    "meshwave fourier IN (--edits E.json | --proxy EDITED.glb | --probe [--lift S]) -o DIR [--filter "
    "F.json|PRESET] "
    "[--far-distance D] [--prep DIR] [--wavelet W] [--sampling MODE] [--resolution N] [--backend gpu|cpu] "
    "[--json]",
    "Runs the proxy edit through the wavelet synthesizer (as meshwave edit) and through the same\n"
    "synthesizer over a 2D DFT of the grid signals (the filter's gains on dyadic frequency bands;\n"
    "paper Fig. 5j), writes DIR/wavelet.glb, DIR/fourier.glb and DIR/compare.png (both coloured by\n"
    "log10 of the displacement), and reports how much each moves the vertices far from the edit.\n"
    "--probe runs two edits of its own, one on the border and one inside, since a border edit is\n"
    "where a boundary treatment shows (docs/FOURIER.md).",
    fourier_options(),
    1,
    1,
    run_fourier,
});

}  // namespace
}  // namespace meshwave::cli
