// `meshwave bench --stage sampling [IN] [--resolution N] [--sampling MODE] [--runs K] [--json]`:
// a whole relaxation (every level, each to its stop criterion) on the GPU and
// with the single-threaded CPU reference, in one run, with the iterations per
// level. Default input: ../shared/data/SheenCloth/SheenCloth.gltf at N = 512.
// The GPU runs twice: as shipped (levels below RelaxOptions::gpu_min_resolution
// on the CPU reference) and GPU-only. Each run also reports the process CPU time.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/parallel.h"
#include "host/common/progress.h"
#include "host/common/timings.h"
#include "host/gpu/context.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/surface_source.h"
#include "host/sampling/measures.h"
#include "host/sampling/sample.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int run_bench_sampling(const Args& args) {
  std::filesystem::path input;
  if (!args.positional().empty())
    input = args.positional()[0];
  else {
    const auto dir = shared_data_dir();
    if (dir.empty()) throw InputError("bench sampling: no input given and ../shared/data is absent");
    input = dir / "SheenCloth" / "SheenCloth.gltf";
  }
  sampling::SamplingOptions options;
  options.mode = pipeline::parse_sampling_mode(args.value_or("sampling", "adaptive"));
  options.resolution = uint32_t(std::clamp<long long>(args.int_or("resolution", 512), 0, 1 << 20));
  options.flow = parse_adaptive_method(args.value_or("method", "flow"));
  const long long cap = args.int_or("iterations", options.relax.iteration_cap);
  if (cap < 0 || cap > 10'000'000) throw UsageError("--iterations must be an iteration cap per level >= 0");
  options.relax.iteration_cap = uint32_t(cap);
  const long long runs = args.int_or("runs", 1);
  if (runs < 1 || runs > 1000) throw UsageError("--runs must be in [1, 1000]");
  const std::string only = args.value_or("backend", "both");
  if (only != "both" && only != "gpu" && only != "cpu")
    throw UsageError("--backend must be gpu, cpu or both");
  const long long mesh_arg = args.int_or("mesh", -1);

  progress("bench", "reading and parameterizing " + input.string());
  const pipeline::LoadedSurface loaded = pipeline::load_sampled_surface(input, int(mesh_arg));
  nlohmann::json report;
  report["stage"] = "sampling";
  report["input"] = input.string();
  report["vertices"] = loaded.surface.positions.size();
  report["triangles"] = loaded.surface.triangles.size();
  report["mode"] = sampling::to_string(options.mode);
  report["method"] = options.mode == sampling::SamplingMode::adaptive && options.flow ? "flow" : "relaxation";
  report["host_threads"] = host_threads();
  report["resolution"] = options.resolution;
  report["runs"] = runs;
  report["iteration_cap"] = options.relax.iteration_cap;
  // "gpu": the GPU backend as shipped (levels below RelaxOptions::gpu_min_resolution on the CPU
  // reference); "gpu-only": every level on the GPU; "cpu": the single-threaded CPU reference.
  struct Configuration {
    std::string label;
    Backend backend;
    uint32_t gpu_min_resolution;
    std::string device;
  };
  std::vector<Configuration> backends;
  if (only != "cpu") {
    const std::string device = gpu::Context::shared().device_name();
    backends.push_back({"gpu", Backend::gpu, options.relax.gpu_min_resolution, device});
    backends.push_back({"gpu-only", Backend::gpu, 0, device});
  }
  if (only != "gpu") backends.push_back({"cpu", Backend::cpu, 0, "cpu reference (single thread)"});
  report["gpu_min_resolution"] = options.relax.gpu_min_resolution;
  if (only != "cpu") {
    // Untimed warm-up: one iteration per level on the GPU compiles every pipeline variant the
    // timed runs use, so that no configuration pays the compilation.
    sampling::SamplingOptions warm_up = options;
    warm_up.relax.iteration_cap = 1;
    warm_up.relax.gpu_min_resolution = 0;
    progress("bench", "warm-up (one iteration per level, untimed)");
    (void)sampling::sample(loaded.surface, warm_up, Backend::gpu);
  }
  std::map<std::string, double> medians, cpu_medians;
  for (const auto& [label, backend, gpu_min_resolution, device] : backends) {
    std::vector<double> times, cpu_times;
    sampling::SamplingGrid grid;
    StageTimes grid_times;  // of the last run
    sampling::SamplingOptions run_options = options;
    run_options.relax.gpu_min_resolution = gpu_min_resolution;
    for (long long r = 0; r < runs; ++r) {
      const double cpu_start = process_cpu_ms();
      grid_times = {};
      grid = sampling::sample(loaded.surface, run_options, backend, &grid_times);
      cpu_times.push_back(process_cpu_ms() - cpu_start);
      times.push_back(grid_times.ms("sample"));
    }
    const sampling::SamplingMeasures m = sampling::measure(loaded.surface, grid, false);
    nlohmann::json levels = nlohmann::json::array();
    const auto level_ms = [&](std::size_t k) { return grid_times.ms(indexed_stage("level", k)); };
    for (std::size_t k = 0; k < grid.levels.size(); ++k) {
      const sampling::LevelReport& l = grid.levels[k];
      levels.push_back({{"method", sampling::to_string(l.method)},
                        {"resolution", l.resolution},
                        {"iterations", l.iterations},
                        {"converged", l.converged},
                        {"backend", to_string(l.backend)},
                        {"stalled", l.stalled},
                        {"coarse_budget", l.budget},
                        {"ms", level_ms(k)},
                        {"ms_per_iteration", l.iterations ? level_ms(k) / l.iterations : 0.0},
                        {"submissions", l.submissions}});
    }
    const double ms = median(times);
    medians[label] = ms;
    const double cpu_ms = median(cpu_times);
    cpu_medians[label] = cpu_ms;
    report[label] = {{"device", device},
                     {"ms_median", ms},
                     {"ms_min", *std::min_element(times.begin(), times.end())},
                     {"process_cpu_ms_median", cpu_ms},
                     {"iterations", grid.iterations()},
                     {"uniformity", m.uniformity},
                     {"folded_cells", m.folded_cells},
                     {"levels", levels}};
    if (!args.flag("json")) {
      std::printf(
          "%s on %s: %.0f ms (median of %lld; process CPU time %.0f ms), uniformity %.4f, folded %llu, "
          "iterations",
          label.c_str(), device.c_str(), ms, runs, cpu_ms, m.uniformity, (unsigned long long)m.folded_cells);
      for (std::size_t k = 0; k < grid.levels.size(); ++k) {
        const sampling::LevelReport& l = grid.levels[k];
        std::printf(" %u@%u (%s, %.0f ms, %.2f ms/it)", l.iterations, l.resolution, to_string(l.backend),
                    level_ms(k), l.iterations ? level_ms(k) / l.iterations : 0.0);
      }
      std::printf("\n");
    }
  }
  if (medians.count("gpu") && medians.count("cpu")) {
    report["speedup"] = medians["cpu"] / medians["gpu"];
    report["speedup_gpu_only"] = medians["cpu"] / medians["gpu-only"];
    if (!args.flag("json"))
      std::printf("speedup vs cpu: gpu %.2fx, gpu-only %.2fx\n", medians["cpu"] / medians["gpu"],
                  medians["cpu"] / medians["gpu-only"]);
  }
  if (args.flag("json")) print_json(report.dump());
  return 0;
}

const BenchRegistrar registrar({
    "sampling",
    "whole adaptive sampling (flow or relaxation, all levels), GPU vs CPU reference",
    run_bench_sampling,
});

}  // namespace
}  // namespace meshwave::cli
