// `meshwave transfer BASE DETAIL -o OUT [...]`: detail transfer between two
// meshes (paper §4; host/pipeline/transfer.h): BASE keeps its shape and gains
// the finest wavelet levels of DETAIL.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/memory.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/mesh/surface_change.h"
#include "host/pipeline/filter_source.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/transfer.h"
#include "host/synth/filter.h"
#include "host/wavelet/dwt.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

int mesh_index(const Args& args, const std::string& option) {
  const long long mesh = args.int_or(option, -1);
  if (mesh < -1 || mesh > 1000000) throw UsageError("--" + option + " must be a mesh index >= 0");
  return static_cast<int>(mesh);
}

int run_transfer(const Args& args) {
  set_progress_enabled(!args.flag("quiet"));
  const std::filesystem::path base_path = args.positional().at(0), detail_path = args.positional().at(1);
  const auto output = args.value("output");
  if (!output) throw UsageError("transfer needs an output file: -o OUT");
  if (same_file(base_path, *output) || same_file(detail_path, *output))
    throw UsageError("transfer: the output " + *output + " is an input; choose another");

  pipeline::TransferOptions options;
  options.backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  options.sampling = sampling_options_from(args);
  options.wavelet = args.value_or("wavelet", "cdf97");
  pipeline::parse_family(options.wavelet);  // names the families on a typo, before the long work
  options.levels = static_cast<int>(args.int_or("levels", 0));
  options.detail_levels = static_cast<int>(args.int_or("detail-levels", 2));
  options.gain = args.double_or("gain", 1.0);
  options.replace = args.flag("replace");
  options.match_scale = !args.flag("no-match-scale");
  options.frames = pipeline::parse_detail_frames(args.value_or("frames", "normal"));
  options.filter = pipeline::load_filter(args.value_or("filter", "identity"));
  options.transform = pipeline::parse_detail_transform(args.value_or("transform", "wavelet"));
  if (auto path = args.value("landmarks")) {
    const auto bytes = read_file_bytes(*path);
    options.landmarks = pipeline::parse_landmarks_json(std::string(bytes.begin(), bytes.end()), *path);
  }
  if (auto c = args.value("base-corners")) options.base.corners = parse_corners("base-corners", *c);
  if (auto c = args.value("detail-corners")) options.detail.corners = parse_corners("detail-corners", *c);

  progress("transfer", "reading " + base_path.string() + " and " + detail_path.string());
  const io::Asset base_asset = io::load_asset(base_path);
  const io::LoadedMesh& base = io::select_mesh(base_asset, mesh_index(args, "base-mesh"));
  const io::Asset detail_asset = io::load_asset(detail_path);
  const io::LoadedMesh& detail = io::select_mesh(detail_asset, mesh_index(args, "detail-mesh"));
  StageTimes times;
  const pipeline::TransferResult result = pipeline::transfer_details(base.mesh, detail.mesh, options, &times);

  io::WriteOptions write;
  write.as_morph_target = args.flag("as-morph-target");
  io::write_asset(base_asset, base.index, result.positions, *output, write);
  progress("transfer", "wrote " + *output);
  const SurfaceChange change = measure_surface_change(base.mesh, result.positions);
  if (change.folded > 0)
    std::fprintf(stderr, "meshwave: warning: transfer folded %llu of %llu faces (%.3g %%)\n",
                 static_cast<unsigned long long>(change.folded),
                 static_cast<unsigned long long>(change.faces), 100.0 * change.folded_share);
  if (args.flag("json")) {
    nlohmann::json j;
    auto& t = j["transfer"];
    t["surface"] = surface_change_json(change);
    t["fold_repair"] = {{"threshold_degrees", options.fold_repair.fold_degrees},
                        {"turned_before", result.fold_repair.turned_before},
                        {"turned_after", result.fold_repair.turned_after},
                        {"vertices_moved", result.fold_repair.vertices_moved}};
    t["vertices"] = result.positions.size();
    t["detail_vertices"] = detail.mesh.positions.size();
    t["max_displacement"] = result.max_displacement;
    t["scale"] = result.scale;
    t["resolution"] = result.resolution;
    t["sampling"] = sampling::to_string(result.sampling_mode);
    t["wavelet"] = options.wavelet;
    t["levels"] = result.levels;
    t["detail_levels"] = options.detail_levels;
    t["gain"] = options.gain;
    t["replace"] = options.replace;
    t["frames"] = pipeline::to_string(options.frames);
    t["filter"] = options.filter.name;
    t["transform"] = pipeline::to_string(options.transform);
    t["landmarks"] = {{"pairs", options.landmarks.size()},
                      {"largest_offset", result.landmarks.largest_offset},
                      {"largest_error", result.landmarks.largest_error},
                      {"flipped", result.landmarks.flipped}};
    t["backend"] = to_string(options.backend);
    t["flipped"] = {{"base", result.base_param.flipped}, {"detail", result.detail_param.flipped}};
    t["ms"] = {{"parameterize", times.ms("parameterize")},
               {"sample", times.ms("sample")},
               {"locate", times.ms("locate")},
               {"analyse", times.ms("analyse")},
               {"combine", times.ms("combine")},
               {"displace", times.ms("displace")},
               {"total", times.ms("total")}};
    j["output"] = *output;
    j["peak_memory_bytes"] = peak_memory_bytes();
    j["threads"] = host_threads();
    print_json(j.dump());
  }
  return 0;
}

const CommandRegistrar registrar({
    "transfer",
    "transfer the fine wavelet detail of one mesh onto another",
    "meshwave transfer BASE DETAIL -o OUT [--detail-levels K] [--gain G] [--replace] "
    "[--frames normal|local|world] [--filter F.json|PRESET] [--transform wavelet|fourier] [--landmarks "
    "PAIRS.json] [--base-corners "
    "a,b,c,d] [--detail-corners "
    "a,b,c,d] [--resolution N] "
    "[--sampling MODE] [--wavelet W] [--backend gpu|cpu] [--json]",
    "Maps both disc meshes onto the unit square, samples BASE on an N x N grid and DETAIL at the\n"
    "same uv, and adds DETAIL's K finest wavelet levels to BASE (paper §4: the synthesizer with\n"
    "M = BASE, M'_i = DETAIL, M_i = lowpass(DETAIL)). Give matching corners (vertex indices in\n"
    "boundary order, as `meshwave prepare --corners`) so that the two maps correspond; detail\n"
    "vectors are carried along the lowpass surfaces' normals (--frames normal), in their tangent frames "
    "(local) or in xyz.",
    {
        {"output", "OUT", "the base with the detail added (.glb or .gltf)"},
        {"detail-levels", "K", "how many of the finest levels are transferred (default 2)"},
        {"gain", "G", "gain on the transferred detail (default 1)"},
        {"replace", "", "also remove the base's own detail in those levels"},
        {"landmarks", "PAIRS.json",
         "landmark vertex pairs {\"pairs\": [[base_vertex, detail_vertex], ...]}: BASE's map is warped so "
         "each "
         "lands on its partner's uv (interior vertices; docs/TRANSFER.md)"},
        {"transform", "wavelet|fourier",
         "separate the detail by wavelet levels (default) or by the same dyadic bands of a 2D DFT (the "
         "paper's Fig. 6d comparison)"},
        {"filter", "F",
         "filter JSON or preset: g_D on DETAIL's transferred detail, g_M on BASE's own spectrum, per band "
         "and region (default identity; docs/FILTERS.md, docs/TRANSFER.md)"},
        {"frames", "normal|local|world",
         "carry detail along the normals (default), in tangent frames, or in xyz"},
        {"no-match-scale", "", "do not scale the detail by the ratio of bounding-box diagonals"},
        {"base-corners", "a,b,c,d", "corners of the base's parameterization (default automatic)"},
        {"detail-corners", "a,b,c,d", "corners of the detail's parameterization (default automatic)"},
        {"base-mesh", "I", "glTF mesh index of the base (default: its only disc)"},
        {"detail-mesh", "I", "glTF mesh index of the detail (default: its only disc)"},
        {"resolution", "N", "sampling grid N x N, a power of two in 64..4096 (default 256)"},
        {"sampling", "MODE", "sampling of the base: regular, zhou, adaptive (default), adaptive-literal"},
        {"fold-clip", "C",
         "adaptive sampling: the density flow's second pass with g clipped to [1/C, C] where its full "
         "rounds fold (default 8; 0: off; as meshwave resample, docs/SAMPLING.md \"Hard surfaces\")"},
        {"wavelet", "W", "wavelet family: haar, db2, db3, db4, cdf97 (default cdf97)"},
        {"levels", "L", "wavelet levels (default: down to an 8x8 LL band)"},
        {"backend", "gpu|cpu", "where sampling, location and transforms run (default gpu)"},
        {"as-morph-target", "", "write the displacement as a new morph target instead of moving POSITION"},
        {"json", "", "print one JSON object"},
        {"quiet", "", "no progress on stderr"},
    },
    2,
    2,
    run_transfer,
});

}  // namespace
}  // namespace meshwave::cli
