// `meshwave bench --stage sampling [IN] [--resolution N] [--sampling MODE] [--runs K] [--json]`:
// a whole relaxation (every level, each to its stop criterion) on the GPU and
// with the single-threaded CPU reference, in one run, with the iterations per
// level. Default input: ../shared/data/SheenCloth/SheenCloth.gltf at N = 512.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "host/common/errors.h"
#include "host/common/files.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "host/sampling/measures.h"
#include "host/sampling/sample.h"
#include "host/sampling/surface_io.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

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
  options.mode = sampling::parse_sampling_mode(args.value_or("sampling", "adaptive"));
  options.resolution = uint32_t(std::clamp<long long>(args.int_or("resolution", 512), 0, 1 << 20));
  const long long cap = args.int_or("iterations", options.iteration_cap);
  if (cap < 0 || cap > 10'000'000) throw UsageError("--iterations must be an iteration cap per level >= 0");
  options.iteration_cap = uint32_t(cap);
  const long long runs = args.int_or("runs", 1);
  if (runs < 1 || runs > 1000) throw UsageError("--runs must be in [1, 1000]");
  const std::string only = args.value_or("backend", "both");
  if (only != "both" && only != "gpu" && only != "cpu")
    throw UsageError("--backend must be gpu, cpu or both");
  const long long mesh_arg = args.int_or("mesh", -1);

  progress("bench", "reading and parameterizing " + input.string());
  const sampling::LoadedSurface loaded = sampling::load_sampled_surface(input, int(mesh_arg));
  nlohmann::json report;
  report["stage"] = "sampling";
  report["input"] = input.string();
  report["vertices"] = loaded.surface.positions.size();
  report["triangles"] = loaded.surface.triangles.size();
  report["mode"] = sampling::to_string(options.mode);
  report["resolution"] = options.resolution;
  report["runs"] = runs;
  report["iteration_cap"] = options.iteration_cap;
  std::vector<std::pair<Backend, std::string>> backends;
  if (only != "cpu") backends.push_back({Backend::gpu, gpu::Context::shared().device_name()});
  if (only != "gpu") backends.push_back({Backend::cpu, "cpu reference (single thread)"});
  std::map<std::string, double> medians;
  for (const auto& [backend, device] : backends) {
    std::vector<double> times;
    sampling::SamplingGrid grid;
    for (long long r = 0; r < runs; ++r) {
      grid = sampling::sample(loaded.surface, options, backend);
      times.push_back(grid.ms);
    }
    const sampling::SamplingMeasures m = sampling::measure(loaded.surface, grid, false);
    nlohmann::json levels = nlohmann::json::array();
    for (const auto& l : grid.levels)
      levels.push_back({{"resolution", l.resolution},
                        {"iterations", l.iterations},
                        {"converged", l.converged},
                        {"stalled", l.stalled},
                        {"ms", l.ms},
                        {"ms_per_iteration", l.iterations ? l.ms / l.iterations : 0.0},
                        {"submissions", l.submissions}});
    const double ms = median(times);
    medians[to_string(backend)] = ms;
    report[to_string(backend)] = {{"device", device},
                                  {"ms_median", ms},
                                  {"ms_min", *std::min_element(times.begin(), times.end())},
                                  {"iterations", grid.iterations()},
                                  {"uniformity", m.uniformity},
                                  {"folded_cells", m.folded_cells},
                                  {"levels", levels}};
    if (!args.flag("json")) {
      std::printf("%s on %s: %.0f ms (median of %lld), uniformity %.4f, folded %llu, iterations",
                  to_string(backend), device.c_str(), ms, runs, m.uniformity,
                  (unsigned long long)m.folded_cells);
      for (const auto& l : grid.levels)
        std::printf(" %u@%u (%.1f ms/it)", l.iterations, l.resolution,
                    l.iterations ? l.ms / l.iterations : 0.0);
      std::printf("\n");
    }
  }
  if (medians.count("gpu") && medians.count("cpu")) {
    report["speedup"] = medians["cpu"] / medians["gpu"];
    if (!args.flag("json")) std::printf("speedup gpu vs cpu: %.2fx\n", medians["cpu"] / medians["gpu"]);
  }
  if (args.flag("json")) print_json(report.dump());
  return 0;
}

const BenchRegistrar registrar({
    "sampling",
    "whole adaptive relaxation (all levels), GPU vs single-threaded CPU reference",
    run_bench_sampling,
});

}  // namespace
}  // namespace meshwave::cli
