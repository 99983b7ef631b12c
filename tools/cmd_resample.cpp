// `meshwave resample IN --sampling MODE --resolution N [--iterations K]
//  [--backend gpu|cpu] [--mesh I] [--json] [-o DIR]` (issue 4 "Command line"):
// paper step 4 on its own: parameterize the disc, build and relax the
// sampling grid R, report its measures; with -o write DIR/samples.png (R in
// uv over M's parameterization) and DIR/resampled.glb (M_R as a mesh).
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "gltf_io/write.h"
#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/gpu/context.h"
#include "host/pipeline/feature_loss.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/surface_source.h"
#include "host/sampling/measures.h"
#include "host/sampling/sample.h"
#include "host/sampling/samples_plot.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int run_resample(const Args& args) {
  const std::filesystem::path input = args.positional().at(0);
  sampling::SamplingOptions options;
  options.mode = pipeline::parse_sampling_mode(args.value_or("sampling", "adaptive"));
  const long long resolution = args.int_or("resolution", 256);
  if (resolution < 1 || resolution > (1 << 20))
    throw InputError("--resolution " + std::to_string(resolution) + " must be a power of two in [64, 4096]");
  options.resolution = uint32_t(resolution);
  const long long cap = args.int_or("iterations", options.relax.iteration_cap);
  if (cap < 0 || cap > 10'000'000) throw UsageError("--iterations must be an iteration cap per level >= 0");
  options.relax.iteration_cap = uint32_t(cap);
  options.relax.lambda = args.double_or("lambda", options.relax.lambda);
  options.epsilon = args.double_or("epsilon", options.epsilon);
  options.relax.beta = args.double_or("beta", options.relax.beta);
  options.relax.p_relative = args.double_or("density-offset", options.relax.p_relative);
  options.relax.rho_max = args.double_or("rho-max", options.relax.rho_max);
  options.relax.step_shrink = args.double_or("step-shrink", options.relax.step_shrink);
  options.relax.step_grow = args.double_or("step-grow", options.relax.step_grow);
  options.relax.step_scale_min = args.double_or("step-min", options.relax.step_scale_min);
  const long long levels = args.int_or("levels", options.relax.levels);
  if (levels < 0 || levels > 12) throw UsageError("--levels must be in [0, 12] (0: from 16 x 16 up)");
  options.relax.levels = uint32_t(levels);
  if (args.flag("chord-coarse")) options.relax.patch_density = false;
  options.flow = parse_adaptive_method(args.value_or("method", "flow"));
  const long long flow_rounds = args.int_or("flow-rounds", options.flow_options.max_rounds);
  if (flow_rounds < 0 || flow_rounds > 10000) throw UsageError("--flow-rounds must be in [0, 10000]");
  options.flow_options.max_rounds = uint32_t(flow_rounds);
  options.flow_options.damping = args.double_or("flow-damping", options.flow_options.damping);
  options.flow_options.smoothing_step = args.double_or("smoothing-step", options.flow_options.smoothing_step);
  options.flow_options.smoothing_sweeps =
      uint32_t(args.int_or("smoothing-sweeps", options.flow_options.smoothing_sweeps));
  if (!(options.flow_options.damping > 0 && options.flow_options.damping <= 1))
    throw UsageError("--flow-damping must be in (0, 1]");
  options.flow_options.fold_clip = args.double_or("fold-clip", options.flow_options.fold_clip);
  if (!(options.flow_options.fold_clip == 0 || options.flow_options.fold_clip > 1))
    throw UsageError("--fold-clip must be 0 (off) or > 1");
  const long long stall = args.int_or("coarse-stall", options.relax.coarse_stall_window);
  if (stall < 0 || stall > 10'000'000) throw UsageError("--coarse-stall must be a window of iterations >= 0");
  options.relax.coarse_stall_window = uint32_t(stall);
  const long long coarse_cap = args.int_or("coarse-iterations", options.relax.coarse_iteration_cap);
  if (coarse_cap < 0 || coarse_cap > 10'000'000)
    throw UsageError("--coarse-iterations must be an iteration budget per coarse level >= 0");
  options.relax.coarse_iteration_cap = uint32_t(coarse_cap);
  const Backend backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  const long long mesh_arg = args.int_or("mesh", -1);
  if (mesh_arg < -1 || mesh_arg > 1000000) throw UsageError("--mesh must be a mesh index >= 0");
  const auto output = args.value("output");
  const auto feature_filter = args.value("feature-filter");
  // resample keeps uv, locations and positions per sample (a session's ~1 KB with --feature-filter).
  check_resolution_memory(options.resolution, args.value("feature-filter") ? kSessionBytesPerSample : 200.0);
  const sampling::SamplingOptions checked = options;  // validated before any work
  sampling::validate(
      sampling::SampledSurface{{{0, 0}, {1, 0}, {0, 1}}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}},
      checked);
  if (output) {
    std::error_code ec;
    std::filesystem::create_directories(*output, ec);
    if (ec) throw IoError("cannot create output folder " + *output + ": " + ec.message());
  }

  progress("resample", "reading and parameterizing " + input.string());
  StageTimes param_times;
  const pipeline::LoadedSurface loaded = pipeline::load_sampled_surface(input, int(mesh_arg), &param_times);
  progress("resample", "mesh " + std::to_string(loaded.mesh_index) + " (" +
                           std::to_string(loaded.surface.positions.size()) + " V, " +
                           std::to_string(loaded.surface.triangles.size()) + " F) parameterized in " +
                           std::to_string(int(param_times.ms("parameterize"))) + " ms");
  std::string device = "cpu (single thread)";
  if (backend == Backend::gpu) device = gpu::Context::shared().device_name();
  progress("resample", std::string(sampling::to_string(options.mode)) + " sampling at " +
                           std::to_string(options.resolution) + "x" + std::to_string(options.resolution) +
                           " on " + device);
  StageTimes times;
  const sampling::SamplingGrid grid = sampling::sample(loaded.surface, options, backend, &times);
  for (const std::string& w : grid.warnings)
    std::fprintf(stderr, "meshwave resample: warning: %s\n", w.c_str());
  progress("resample", "measuring");
  const sampling::SamplingMeasures m = sampling::measure(loaded.surface, grid, true);

  if (output) {
    const std::filesystem::path dir = *output;
    sampling::SamplesPlotOptions plot;
    const long long plot_size = args.int_or("plot-size", 1024);
    if (plot_size < 64 || plot_size > 8192) throw UsageError("--plot-size must be in [64, 8192] pixels");
    plot.size = int(plot_size);
    plot.density_fill = !args.flag("no-fill");
    plot.title = std::string(sampling::to_string(options.mode)) + " " + std::to_string(options.resolution) +
                 "x" + std::to_string(options.resolution) + "  uniformity " + std::to_string(m.uniformity);
    sampling::write_samples_png(dir / "samples.png", loaded.surface, grid, plot);
    Mesh resampled;
    resampled.positions = grid.positions;
    resampled.triangles = grid.triangles();
    io::PlainMeshOptions mesh_options;
    mesh_options.name = "resampled";
    mesh_options.uv = grid.uv;
    io::write_plain_mesh(dir / "resampled.glb", resampled, mesh_options);
    progress("resample",
             "wrote " + (dir / "samples.png").string() + " and " + (dir / "resampled.glb").string());
  }

  // The paper's claim (host/pipeline/feature_loss.h): how much of M's peak the filter removes here.
  std::optional<pipeline::FeatureLoss> feature;
  if (feature_filter) {
    progress("resample", "filtering with " + *feature_filter + " to measure the peak's loss");
    pipeline::FeatureLossOptions feature_options;
    feature_options.filter = *feature_filter;
    feature_options.session.sampling = options;
    feature_options.session.backend = backend;
    feature =
        pipeline::feature_loss(Mesh{loaded.surface.positions, loaded.surface.triangles}, feature_options);
    if (!args.flag("json"))
      std::printf("feature: %s removes %.1f %% of the peak (vertex %u, height %.4g -> %.4g)\n",
                  feature_filter->c_str(), 100 * feature->lost, feature->peak_vertex, feature->height_before,
                  feature->height_after);
  }

  if (args.flag("json")) {
    nlohmann::json levels_json = nlohmann::json::array();
    for (std::size_t k = 0; k < grid.levels.size(); ++k) {
      const sampling::LevelReport& l = grid.levels[k];
      levels_json.push_back({{"method", sampling::to_string(l.method)},
                             {"resolution", l.resolution},
                             {"iterations", l.iterations},
                             {"retries", l.retries},
                             {"converged", l.converged},
                             {"stalled", l.stalled},
                             {"coarse_budget", l.budget},
                             {"criterion_start", l.first_error},
                             {"criterion", l.error},
                             {"max_step", l.max_step},
                             {"ms", times.ms(indexed_stage("level", k))}});
    }
    nlohmann::json j;
    if (feature) {
      j["feature"] = {{"filter", *feature_filter},
                      {"peak_vertex", feature->peak_vertex},
                      {"height_before", feature->height_before},
                      {"height_after", feature->height_after},
                      {"lost", feature->lost}};
    }
    j["input"] = input.string();
    j["mesh"] = loaded.mesh_index;
    j["sampling"] = {{"mode", sampling::to_string(options.mode)},
                     {"resolution", options.resolution},
                     {"iterations", grid.iterations()},
                     {"max_step", grid.max_step()},
                     {"uniformity", m.uniformity},
                     {"edge_cv", m.edge_cv},
                     {"folded_cells", m.folded_cells},
                     {"fidelity_rms", m.fidelity_rms},
                     {"fidelity_max", m.fidelity_max},
                     {"backend", to_string(backend)},
                     {"device", device},
                     {"ms", times.ms("sample")},
                     {"converged", grid.converged},
                     {"levels", levels_json},
                     {"warnings", grid.warnings}};
    print_json(j.dump());
  } else {
    std::printf(
        "%s %ux%u on %s: uniformity %.4f, edge CV %.3f, folded cells %llu, fidelity rms %.2e max %.2e, "
        "%u iterations (",
        sampling::to_string(options.mode), options.resolution, options.resolution, device.c_str(),
        m.uniformity, m.edge_cv, (unsigned long long)m.folded_cells, m.fidelity_rms, m.fidelity_max,
        grid.iterations());
    for (std::size_t k = 0; k < grid.levels.size(); ++k)
      std::printf("%s%u", k ? "+" : "", grid.levels[k].iterations);
    std::printf("), %.0f ms%s\n", times.ms("sample"), grid.converged ? "" : " (did not converge)");
  }
  return 0;
}

const CommandRegistrar registrar({
    "resample",
    "build and relax the sampling grid of a disc mesh (paper step 4)",
    "meshwave resample IN --sampling regular|zhou|adaptive|adaptive-literal --resolution N [--iterations K] "
    "[--backend gpu|cpu] [--mesh I] [--json] [-o DIR]",
    "Parameterizes the disc IN (mean-value map onto the square), samples it with an N x N grid\n"
    "(N a power of two in [64, 4096]) and relaxes the grid coarse to fine (16, 32, ..., N) until\n"
    "the quad density is uniform on the surface (adaptive; DESIGN.md §4), follows the original\n"
    "vertex density (zhou), or as the paper's equations print (adaptive-literal). Reports\n"
    "uniformity, edge-length CV, folded cells, fidelity and iterations. With -o DIR writes\n"
    "DIR/samples.png and DIR/resampled.glb. A level that reaches its cap prints a warning.",
    {
        {"sampling", "MODE", "regular, zhou, adaptive (default) or adaptive-literal"},
        {"resolution", "N", "grid side, a power of two in [64, 4096] (default 256)"},
        {"method", "flow|relaxation",
         "adaptive: the density flow (default) or the relaxation coarse to fine (docs/SAMPLING.md)"},
        {"flow-rounds", "K", "flow: rounds at most in each cycle of the finest level (default 8)"},
        {"flow-damping", "X", "flow: step of the finest level's rounds after its first (default 0.5)"},
        {"fold-clip", "C",
         "flow: where the flow does not converge and a full round folds with g > 16 (a cut closed scan), a "
         "second pass moves g clipped to [1/C, C] (default 8; 0: off, the relaxation then runs; "
         "docs/SAMPLING.md \"Hard surfaces\")"},
        {"smoothing-step", "X", "flow: step factor of the finest level's area sweeps (default 1.3)"},
        {"smoothing-sweeps", "K", "flow: area sweeps at most on the finest level (default 64)"},
        {"iterations", "K", "relaxation: iteration cap per level (default 1500)"},
        {"feature-filter", "F",
         "also filter the mesh with F (e.g. smooth-details=3) and report how much of its peak it removes"},
        {"levels", "L", "coarse-to-fine levels (default 0: from 16 x 16 up, log2(N/16)+1 levels)"},
        {"chord-coarse", "", "coarse levels on chord quads instead of the patch density (comparison)"},
        {"coarse-stall", "K",
         "a coarse level also stops after K iterations without a 2% gain (default 50, 0: never)"},
        {"coarse-iterations", "K",
         "a coarse level stops after K iterations, without a warning (default 200, 0: the cap)"},
        {"lambda", "X", "step factor (default 1)"},
        {"epsilon", "X", "stop threshold of the density criterion (default 0.005)"},
        {"beta", "X", "exponent of the integrating weight update W <- W r^beta (default 0.1)"},
        {"rho-max", "X", "bound of the stretch ratio rho of each neighbour (default 4, 0: rho = 1)"},
        {"density-offset", "X",
         "p of the weight ratio (T + p) / (D + p), times the mean density (default 0.1)"},
        {"step-shrink", "X",
         "finest level: a sample's step factor is multiplied by X when its step reverses (default 0.2, 0: "
         "off)"},
        {"step-grow", "X",
         "finest level: ... and by X after a turn of 90 degrees or less, linearly in between, up to 1 "
         "(default 1.1)"},
        {"step-min", "X", "finest level: lower bound of a sample's step factor (default 0.2)"},
        {"backend", "gpu|cpu", "GPU kernels or the single-threaded CPU reference (default gpu)"},
        {"mesh", "I", "glTF mesh index (default: the only disc)"},
        {"output", "DIR", "write DIR/samples.png and DIR/resampled.glb"},
        {"plot-size", "PX", "samples.png width and height in pixels (default 1024)"},
        {"no-fill", "", "samples.png without the density colouring of the cells"},
        {"json", "", "print one JSON object"},
        {"quiet", "", "no progress on stderr"},
    },
    1,
    1,
    run_resample,
});

}  // namespace
}  // namespace meshwave::cli
