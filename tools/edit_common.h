// Shared by `meshwave edit`, `filter`, `demo` and `bench --stage edit`: the
// options that shape an edit session, parsed from the command line, and the
// JSON report of one edit.
#pragma once

#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/memory.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/gpu/context.h"
#include "host/mesh/surface_change.h"
#include "host/pipeline/edits.h"
#include "host/pipeline/filter_source.h"
#include "host/pipeline/mesh_session.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
#include "tools/cli.h"

namespace meshwave::cli {

// Options every session command takes.
inline std::vector<OptionSpec> session_option_specs() {
  return {
      {"output", "OUT", "the edited glTF (.glb or .gltf)"},
      {"prep", "DIR", "read the parameterization and proxy from DIR/prepare.cache (meshwave prepare)"},
      {"filter", "F",
       "filter JSON file or preset (identity, smooth-deformation[=K], enhance-details[=K], "
       "smooth-details[=K]); docs/FILTERS.md"},
      {"wavelet", "W", "wavelet family: haar, db2, db3, db4, cdf97 (default: the filter's, else cdf97)"},
      {"sampling", "MODE", "sampling: regular, zhou, adaptive (default), adaptive-literal"},
      {"resolution", "N", "sampling grid N x N, a power of two in 64..4096 (default 256)"},
      {"fold-clip", "C",
       "adaptive sampling: where the density flow does not converge and its full rounds fold (a cut "
       "closed scan), a second pass with g clipped to [1/C, C] (default 8; 0: off, the relaxation then "
       "runs; docs/SAMPLING.md \"Hard surfaces\")"},
      {"levels", "L", "wavelet levels (default: down to an 8x8 LL band)"},
      {"no-fold-repair", "", "leave folded faces as the synthesis gives them (no fold guard)"},
      {"filter-transform", "stationary|decimated",
       "transform the filter's gains on the mesh's own details act on: the stationary Haar transform "
       "(default; translation invariant, does not ring at creases) or the wavelet family's DWT "
       "(docs/FILTERS.md)"},
      {"filter-shifts", "S",
       "decimated filter transform: circular shifts per axis the filter's change of the mesh is averaged "
       "over (cycle spinning; default 2, 1: none; docs/FILTERS.md)"},
      {"no-tangent-guard", "",
       "keep the whole of a filter's change of each vertex (default: only its normal part near the "
       "square's corners and sides, on parts not cut to a disc; docs/FILTERS.md)"},
      {"boundary", "odd|coons",
       "how the transform treats the square's border: odd extension (default, local) or the Coons "
       "residual (for comparison; docs/WAVELETS.md)"},
      {"proxy-vertices", "N", "proxy size when preparing (as meshwave prepare; default 1% of the vertices)"},
      {"param", "METHOD",
       "parameterization when preparing: meanvalue (default), uniform, cotangent, stretch"},
      {"corners", "a,b,c,d", "corner vertices when preparing (as meshwave prepare; default automatic)"},
      {"solver", "NAME",
       "linear solver when preparing: amg (default), umfpack or sparselu (as meshwave prepare)"},
      {"backend", "gpu|cpu", "where the edit runs (default gpu)"},
      {"frames", "world|local",
       "how details move with the proxy: added in xyz as the paper does (default), or turned with the "
       "proxy's local frames, so that a rigid motion of the proxy moves the mesh rigidly (docs/FILTERS.md)"},
      {"mesh", "I", "glTF mesh index (default: every mesh of the asset)"},
      {"part", "K",
       "only part K of the mesh (its connected components, numbered as `meshwave info` lists them); "
       "needs --mesh when the asset has several meshes"},
      {"as-morph-target", "", "write the displacement as a new morph target instead of moving POSITION"},
      {"json", "", "print one JSON object"},
      {"quiet", "", "no progress on stderr"},
  };
}

// The filter the options name (default smooth-deformation) and the wavelet
// the session uses: --wavelet, else the filter's, else cdf97.
inline synth::Filter filter_from(const Args& args) {
  return pipeline::load_filter(args.value_or("filter", synth::kDefaultFilter));
}

// --sampling (default adaptive), --resolution (default 256) and --fold-clip (default 8)
// on top of the sampling defaults.
inline sampling::SamplingOptions sampling_options_from(const Args& args) {
  sampling::SamplingOptions options;
  options.mode = pipeline::parse_sampling_mode(args.value_or("sampling", "adaptive"));
  options.resolution = pipeline::checked_resolution(args.int_or("resolution", 256), "--resolution");
  check_resolution_memory(options.resolution, kSessionBytesPerSample);
  options.flow_options.fold_clip = args.double_or("fold-clip", options.flow_options.fold_clip);
  if (!(options.flow_options.fold_clip == 0 || options.flow_options.fold_clip > 1))
    throw UsageError("--fold-clip must be 0 (off) or > 1");
  return options;
}

inline pipeline::SessionOptions session_options_from(const Args& args, const synth::Filter& filter) {
  pipeline::SessionOptions options;
  options.backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  options.sampling = sampling_options_from(args);
  options.levels = static_cast<int>(args.int_or("levels", 0));
  const std::string boundary = args.value_or("boundary", "odd");
  if (boundary != "odd" && boundary != "coons")
    throw UsageError("--boundary " + boundary + ": expected odd or coons");
  options.boundary = wavelet::parse_boundary_handling(boundary);
  options.fold_repair.enabled = !args.flag("no-fold-repair");
  options.frames = pipeline::parse_edit_frames(args.value_or("frames", "world"));
  const long long shifts = args.int_or("filter-shifts", 2);
  if (shifts < 1 || shifts > 64) throw UsageError("--filter-shifts must be in 1..64");
  options.filter_shifts = static_cast<int>(shifts);
  options.tangent_guard.enabled = !args.flag("no-tangent-guard");
  // The stationary transform reads the odd extension; with the Coons residual the change is decimated.
  const bool odd = options.boundary == wavelet::BoundaryHandling::odd_extension;
  options.filter_transform =
      pipeline::parse_filter_transform(args.value_or("filter-transform", odd ? "stationary" : "decimated"));
  if (!odd && options.filter_transform == pipeline::FilterTransform::stationary)
    throw UsageError("--filter-transform stationary needs the odd extension (--boundary odd)");
  options.wavelet =
      args.value_or("wavelet", filter.wavelet.empty() ? synth::kDefaultWavelet : filter.wavelet);
  pipeline::parse_family(options.wavelet);  // a clear error naming the families, before preparing
  const long long proxy = args.int_or("proxy-vertices", 0);
  if (args.has("proxy-vertices") && (proxy < 4 || proxy > 0xffffffffll))
    throw InputError("--proxy-vertices " + std::to_string(proxy) + " is out of range (a vertex count >= 4)");
  options.proxy.target_vertices = static_cast<uint32_t>(proxy);
  options.param.method = pipeline::parse_param_method(args.value_or("param", "meanvalue"));
  // --prep: these must match the options the cache was prepared with (its key covers them).
  if (auto c = args.value("corners")) options.param.corners = parse_corners("corners", *c);
  options.param.solver =
      pipeline::parse_param_solver(args.value_or("solver", to_string(param::ParameterizeOptions{}.solver)));
  return options;
}

// The session of `loaded`: prepared from scratch, or from --prep DIR's cache.
inline std::unique_ptr<pipeline::EditSession> session_from(const Args& args, const io::Asset& asset,
                                                           const io::LoadedMesh& loaded,
                                                           const pipeline::SessionOptions& options) {
  const std::filesystem::path prep = args.value_or("prep", "");
  return pipeline::open_session(asset, loaded, args.has("prep") ? &prep : nullptr, options);
}

inline int mesh_index_from(const Args& args) {
  const long long mesh = args.int_or("mesh", -1);
  if (mesh < -1 || mesh > 1000000) throw UsageError("--mesh must be a mesh index >= 0");
  return static_cast<int>(mesh);
}

// The proxy edit a command was given: exactly one of --edits E.json (the
// script, read and checked before the long work) or --proxy EDITED.glb.
struct ProxyEditSource {
  std::optional<pipeline::EditScript> script;
  std::string edited_proxy;  // the edited proxy.glb when there is no script
};

inline ProxyEditSource proxy_edit_from(const Args& args, const std::string& command) {
  const bool has_edits = args.has("edits"), has_proxy = args.has("proxy");
  if (has_edits == has_proxy)
    throw UsageError(command + " needs exactly one of --edits E.json or --proxy EDITED.glb");
  ProxyEditSource source;
  if (has_edits)
    source.script = pipeline::load_edit_script(*args.value("edits"));
  else
    source.edited_proxy = *args.value("proxy");
  return source;
}

// The edited proxy positions (warnings of the script on stderr).
inline std::vector<glm::dvec3> edited_proxy_positions(const ProxyEditSource& source,
                                                      const pipeline::EditSession& session) {
  if (!source.script) return pipeline::read_edited_proxy(source.edited_proxy, session.proxy().mesh);
  pipeline::EditReport report;
  auto positions = pipeline::apply_edit_script(*source.script, session.proxy().mesh.positions, {}, &report);
  for (const auto& w : report.warnings) std::fprintf(stderr, "meshwave: warning: %s\n", w.c_str());
  return positions;
}

inline std::vector<OptionSpec> proxy_edit_option_specs() {
  return {{"edits", "E.json", "proxy edits script (docs/EDITS.md)"},
          {"proxy", "EDITED.glb", "an edited copy of DIR/proxy.glb (same vertex order)"}};
}

// What an edit did to the surface (host/mesh/surface_change.h), for --json.
inline nlohmann::json surface_change_json(const SurfaceChange& change) {
  return {{"faces", change.faces},
          {"folded", change.folded},
          {"folded_share", change.folded_share},
          {"turned_45", change.turned},
          {"turned_45_share", change.turned_share},
          {"roughness_before", change.roughness_before},
          {"roughness_after", change.roughness_after},
          {"roughness_ratio", change.roughness_ratio},
          {"curvature_energy_before", change.curvature_energy_before},
          {"curvature_energy_after", change.curvature_energy_after},
          {"curvature_energy_ratio", change.curvature_energy_ratio},
          {"rms_move", change.rms_move},
          {"max_move", change.max_move}};
}

// ---- every mesh, every part (host/pipeline/mesh_session.h) ---------------------

// The meshes a command works on: --mesh I, or every mesh with triangles.
inline std::vector<const io::LoadedMesh*> meshes_from(const Args& args, const io::Asset& asset) {
  const int index = mesh_index_from(args);
  std::vector<const io::LoadedMesh*> meshes;
  if (index >= 0) {
    meshes.push_back(&io::select_mesh(asset, index));
  } else {
    for (const io::LoadedMesh& lm : asset.meshes)
      if (!lm.mesh.triangles.empty()) meshes.push_back(&lm);
  }
  if (meshes.empty()) throw InputError(asset.path.string() + ": no mesh has triangles");
  if (args.has("part") && index < 0 && meshes.size() > 1)
    throw UsageError("--part K needs --mesh I: " + asset.path.string() + " has " +
                     std::to_string(meshes.size()) + " meshes");
  // Meshes are worked one after the other: each must fit, with its grid,
  // before any work starts (issue 22).
  const uint32_t n = pipeline::checked_resolution(args.int_or("resolution", 256), "--resolution");
  for (const io::LoadedMesh* m : meshes)
    pipeline::check_mesh_memory(asset.path.string() + ": mesh " + std::to_string(m->index),
                                m->mesh.positions.size(), n, kSessionBytesPerSample);
  return meshes;
}

inline pipeline::MeshPartsOptions parts_options_from(const Args& args) {
  pipeline::MeshPartsOptions parts;
  const long long part = args.int_or("part", -1);
  if (args.has("part") && (part < 0 || part > 100000000))
    throw UsageError("--part must be a part index >= 0");
  parts.only_part = static_cast<int>(part);
  return parts;
}

// Reads the input of a command that opens a session (edit, filter, fourier): with --prep it
// hashes the bytes it reads for the prepare cache's key, and on the GPU backend the device
// starts on another thread meanwhile (waited for before returning; the session needs it next).
inline io::Asset load_session_input(const Args& args, const std::filesystem::path& input, Backend backend) {
  const std::future<void> gpu_start =
      backend == Backend::gpu ? gpu::Context::warm_up_shared() : std::future<void>();
  io::LoadOptions load;
  load.hash_file = args.has("prep");
  return io::load_asset(input, load);
}

inline std::unique_ptr<pipeline::MeshSession> mesh_session_from(const Args& args, const io::Asset& asset,
                                                                const io::LoadedMesh& loaded,
                                                                const pipeline::SessionOptions& options) {
  const std::filesystem::path prep = args.value_or("prep", "");
  return pipeline::open_mesh_session(asset, loaded, args.has("prep") ? &prep : nullptr, options,
                                     parts_options_from(args));
}

// The edited welded proxy of one mesh. With several meshes an edits script
// runs on each mesh's proxy (in that mesh's space), so it may not name
// vertices by index.
inline std::vector<glm::dvec3> edited_proxy_positions(const ProxyEditSource& source,
                                                      const pipeline::MeshSession& session,
                                                      std::size_t meshes) {
  if (!source.script) {
    if (meshes > 1)
      throw UsageError(
          "--proxy EDITED.glb edits one mesh: add --mesh I (meshwave prepare wrote "
          "DIR/proxy_mesh<I>.glb for each mesh)");
    return pipeline::read_edited_proxy(source.edited_proxy, session.proxy());
  }
  if (meshes > 1)
    for (const auto& op : source.script->operations)
      if (op.selection.kind == pipeline::SelectionKind::indices)
        throw UsageError(source.script->source + ": " + op.label +
                         " selects proxy vertices by index, which names one mesh's proxy: add --mesh I");
  pipeline::EditReport report;
  auto positions = pipeline::apply_edit_script(*source.script, session.proxy().positions, {}, &report);
  for (const auto& w : report.warnings) std::fprintf(stderr, "meshwave: warning: %s\n", w.c_str());
  return positions;
}

// What was done to each part, for --json and `info`; `times`: of making `prepared`
// (cut_parts, parameterize_parts).
inline nlohmann::json parts_json(const pipeline::PreparedMesh& prepared, const StageTimes& times) {
  nlohmann::json parts = nlohmann::json::array();
  for (std::size_t k = 0; k < prepared.parts.size(); ++k) {
    const pipeline::PreparedPart& p = prepared.parts[k];
    nlohmann::json j;
    j["part"] = k;
    j["action"] = pipeline::to_string(p.action);
    if (!p.reason.empty()) j["reason"] = p.reason;
    j["vertices"] = p.part.mesh.positions.size();
    j["faces"] = p.part.mesh.triangles.size();
    j["genus"] = p.topology.genus ? nlohmann::json(*p.topology.genus) : nlohmann::json(nullptr);
    j["boundary_loops"] = p.topology.boundary_loops;
    j["area"] = p.area;
    if (p.action == pipeline::PartAction::edited) {
      j["shape"] = p.cut.was_cut ? "cut" : "disc";
      j["resolution"] = p.resolution;
      if (p.cut.was_cut)
        j["cut"] = {{"seam_edges", p.cut.seam_edges},     {"seam_vertices", p.cut.seam_vertices},
                    {"seam_length", p.cut.seam_length},   {"branches", p.cut.branches},
                    {"chords_split", p.cut.chords_split}, {"ms", times.ms(pipeline::part_stage(k, "cut"))}};
      if (!p.proxy.mesh.positions.empty())
        // Of the cut disc: a seam vertex counts once per copy.
        j["disc_proxy"] = {{"vertices", p.proxy.mesh.positions.size()},
                           {"faces", p.proxy.mesh.triangles.size()},
                           {"flipped", p.proxy.flipped},
                           {"target_vertices", p.proxy.target_vertices}};
      if (!p.param.uv.empty())
        j["parameterization"] = {{"flipped", p.param.flipped},
                                 {"stretch_l2", p.param.stretch_l2},
                                 {"ms", times.ms(pipeline::part_stage(k, "parameterize"))}};
      nlohmann::json grids = nlohmann::json::array();
      for (const auto& g : p.grids) {
        uint32_t iterations = 0;
        bool converged = true;
        double criterion = 0;
        for (const auto& l : g.levels)
          iterations += l.iterations, converged = converged && l.converged, criterion = l.error;
        grids.push_back({{"resolution", g.resolution},
                         {"iterations", iterations},
                         {"converged", converged},
                         {"criterion", criterion},
                         {"key", g.key}});
      }
      if (!grids.empty()) j["kept_grids"] = grids;
    }
    parts.push_back(j);
  }
  return parts;
}

// The contract's "edit" object of one mesh's session.
inline nlohmann::json mesh_edit_report(const pipeline::MeshSession& session,
                                       std::span<const glm::dvec3> positions) {
  const auto& report = session.last_report();
  const auto& t = report.timings;
  nlohmann::json j;
  j["vertices"] = positions.size();
  j["max_displacement"] = pipeline::max_displacement(session.mesh().positions, positions);
  j["diagonal"] = pipeline::bounding_box_diagonal(session.mesh().positions);
  j["backend"] = to_string(session.options().backend);
  j["frames"] = pipeline::to_string(session.options().frames);
  j["filter_transform"] = pipeline::to_string(session.options().filter_transform);
  // Enabled as asked; `vertices` counts where it acted (none on parts cut to a disc).
  j["tangent_guard"] = {{"enabled", session.options().tangent_guard.enabled},
                        {"vertices", session.tangent_guarded_vertices()}};
  j["ms"] = {{"gather", t.gather},
             {"boundary", t.boundary},
             {"analyse", t.analyse},
             {"synthesize", t.synthesize},
             {"inverse", t.inverse},
             {"displace", t.displace},
             {"repair", t.repair},
             {"frames", t.frames},
             {"host", t.host},
             {"seams", report.seam_blend_ms},
             {"total", t.total + report.seam_blend_ms}};
  const auto& r = report.fold_repair;
  j["fold_repair"] = {{"threshold_degrees", session.options().fold_repair.fold_degrees},
                      {"enabled", session.options().fold_repair.enabled},
                      {"turned_before", r.turned_before},
                      {"turned_after", r.turned_after},
                      {"vertices_moved", r.vertices_moved},
                      {"rounds", r.rounds}};
  uint32_t resolution = 0;
  std::string wavelet;
  for (std::size_t k = 0; k < session.prepared().parts.size(); ++k)
    if (const auto* s = session.part_session(k)) {
      resolution = std::max(resolution, s->grid().resolution);
      if (wavelet.empty()) wavelet = s->wavelet();
    }
  j["resolution"] = resolution;
  j["wavelet"] = wavelet.empty() ? session.options().wavelet : wavelet;
  j["proxy_vertices"] = session.proxy().positions.size();
  j["largest_seam_gap"] = report.largest_seam_gap;
  j["sampling"] = {{"relaxation_iterations", session.relaxation_iterations()},
                   {"grids_reused", session.grids_reused()},
                   {"grids_added_to_cache", session.grids_added()}};
  const pipeline::PrepareTimings p = session.prepare_timings();
  // Parameterization and proxy: made before the parts' sessions (0 when read from --prep).
  const StageTimes& times = session.prepare_times();
  const double cut_ms = times.ms("cut"), parameterize_ms = times.ms("parameterize"),
               proxy_ms = times.ms("proxy");
  j["prepare_ms"] = {{"cut", cut_ms},
                     {"parameterize", parameterize_ms},
                     {"proxy", proxy_ms},
                     {"sampling", p.sampling},
                     {"locate", p.locate},
                     {"analyse", p.analyse},
                     {"total", cut_ms + parameterize_ms + proxy_ms + p.total}};
  j["parts"] = parts_json(session.prepared(), times);
  return j;
}

// One mesh's result: its new positions and its report (the session is freed
// before the next mesh is prepared).
struct MeshResult {
  int mesh_index = 0;
  std::vector<glm::dvec3> positions;
  nlohmann::json report;
};

// The result of one mesh's session; warns on stderr of folds. The roughness and
// curvature energy are measured only for the --json report (`energies`).
inline MeshResult mesh_result(const std::string& command, const io::LoadedMesh& loaded,
                              const pipeline::MeshSession& session, std::vector<glm::dvec3> positions,
                              const std::string& filter_name, bool energies) {
  MeshResult r;
  r.mesh_index = loaded.index;
  SurfaceChangeOptions measure;
  measure.energies = energies;
  const SurfaceChange change = measure_surface_change(session.mesh(), positions, measure);
  const auto& repair = session.last_report().fold_repair;
  if (command == "filter" && change.folded > 0)
    std::fprintf(
        stderr,
        "meshwave: warning: %s folded %llu of %llu faces of mesh %d (%.3g %%; %.3g %% turned past 45 "
        "degrees); a higher --resolution resolves more of the mesh\n",
        command.c_str(), static_cast<unsigned long long>(change.folded),
        static_cast<unsigned long long>(change.faces), loaded.index, 100.0 * change.folded_share,
        100.0 * change.turned_share);
  else if (repair.turned_after > 0)
    std::fprintf(stderr,
                 "meshwave: warning: %s: the fold guard left %llu faces of mesh %d turned past %g degrees "
                 "against the deformation alone (%llu folded past 90 against the input); a higher "
                 "--resolution resolves more of the mesh\n",
                 command.c_str(), static_cast<unsigned long long>(repair.turned_after), loaded.index,
                 session.options().fold_repair.fold_degrees, static_cast<unsigned long long>(change.folded));
  r.report = mesh_edit_report(session, positions);
  r.report["filter"] = filter_name;
  r.report["surface"] = surface_change_json(change);
  r.report["mesh"] = loaded.index;
  r.positions = std::move(positions);
  return r;
}

// Writes the edited asset (every mesh's POSITION, or morph targets with
// --as-morph-target) and, with --json, the report: "meshes" lists every
// mesh; "edit" is the mesh's report when there is one mesh.
inline void write_mesh_results(const Args& args, const std::string& command, const io::Asset& asset,
                               const std::vector<MeshResult>& results, const std::string& output) {
  io::WriteOptions write;
  write.as_morph_target = args.flag("as-morph-target");
  std::vector<io::MeshPositions> edits;
  for (const MeshResult& r : results) edits.push_back({r.mesh_index, r.positions});
  io::write_asset(asset, edits, output, write);
  progress(command, "wrote " + output);
  if (args.flag("json")) {
    nlohmann::json meshes = nlohmann::json::array();
    for (const MeshResult& r : results) meshes.push_back(r.report);
    nlohmann::json j;
    if (results.size() == 1) j["edit"] = meshes[0];
    j["meshes"] = meshes;
    j["output"] = output;
    j["peak_memory_bytes"] = peak_memory_bytes();
    j["threads"] = host_threads();
    print_json(j.dump());
  }
}

}  // namespace meshwave::cli
