// `meshwave bench --stage edit IN [--resolution N] [--backend gpu|cpu] [--runs K]`: warm edit
// latency of a prepared session (the disc session of IN's mesh, the default filter): the median
// of --runs edits after a warm-up, each of freshly jittered proxy positions, with the median
// time of every stage of the edit.
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "gltf_io/asset.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"
#include "tools/edit_common.h"

namespace meshwave::cli {
namespace {

int run_edit_bench(const Args& args) {
  set_progress_enabled(!args.flag("quiet") && !args.flag("json"));
  if (args.positional().empty())
    throw UsageError("bench --stage edit needs an input mesh: bench --stage edit IN");
  const std::filesystem::path input = args.positional().at(0);
  const int runs = static_cast<int>(args.int_or("runs", 10));
  if (runs < 1 || runs > 10000) throw UsageError("--runs must be in 1..10000");
  const synth::Filter filter = synth::preset_filter(synth::kDefaultFilter);
  const pipeline::SessionOptions options = session_options_from(args, filter);
  const io::Asset asset = io::load_asset(input);
  const io::LoadedMesh& loaded = io::select_mesh(asset, mesh_index_from(args));
  Stopwatch prepare;
  pipeline::EditSession session(loaded.mesh, options);
  const double prepare_ms = prepare.ms();
  session.set_filter(filter);
  const auto& base = session.proxy().mesh.positions;
  const double diagonal = pipeline::bounding_box_diagonal(base);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> jitter(-0.02 * diagonal, 0.02 * diagonal);
  std::vector<double> ms;
  std::map<std::string, std::vector<double>> stage_ms;  // per stage, every timed run
  for (int run = -1; run < runs; ++run) {               // run -1: warm-up
    std::vector<glm::dvec3> moved = base;               // fresh proxy positions every run
    for (auto& p : moved) p += glm::dvec3(jitter(rng), jitter(rng), jitter(rng));
    Stopwatch watch;
    const auto out = session.edit(moved);
    if (run < 0) continue;
    ms.push_back(watch.ms());
    const pipeline::EditTimings& t = session.last_timings();
    for (const auto& [name, value] : {std::pair<const char*, double>{"gather", t.gather},
                                      {"boundary", t.boundary},
                                      {"analyse", t.analyse},
                                      {"synthesize", t.synthesize},
                                      {"inverse", t.inverse},
                                      {"displace", t.displace},
                                      {"frames", t.frames},
                                      {"host", t.host}})
      stage_ms[name].push_back(value);
  }
  nlohmann::json median_stage_ms = nlohmann::json::object();
  for (const auto& [name, values] : stage_ms) median_stage_ms[name] = median(values);
  const std::string device =
      options.backend == Backend::gpu ? gpu::Context::shared().device_name() : std::string("cpu reference");
  nlohmann::json j;
  j["edit"] = {{"resolution", options.sampling.resolution},
               {"vertices", loaded.mesh.positions.size()},
               {"proxy_vertices", base.size()},
               {"warm_ms", median(ms)},
               {"runs", runs},
               {"prepare_ms", prepare_ms},
               {"prepare_stage_ms",
                {{"parameterize", session.prepare_timings().parameterize},
                 {"proxy", session.prepare_timings().proxy},
                 {"sampling", session.prepare_timings().sampling},
                 {"locate", session.prepare_timings().locate},
                 {"analyse", session.prepare_timings().analyse}}},
               {"last_edit_ms",
                {{"gather", session.last_timings().gather},
                 {"boundary", session.last_timings().boundary},
                 {"analyse", session.last_timings().analyse},
                 {"synthesize", session.last_timings().synthesize},
                 {"inverse", session.last_timings().inverse},
                 {"displace", session.last_timings().displace},
                 {"host", session.last_timings().host},
                 {"total", session.last_timings().total}}},
               {"median_stage_ms", median_stage_ms},
               {"backend", to_string(options.backend)},
               {"frames", pipeline::to_string(options.frames)},
               {"device", device},
               {"wavelet", session.wavelet()}};
  if (args.flag("json")) {
    print_json(j.dump());
  } else {
    std::printf("edit: N = %u, %zu vertices, %zu proxy vertices, %s (%s)\n", options.sampling.resolution,
                loaded.mesh.positions.size(), base.size(), to_string(options.backend), device.c_str());
    std::printf("  warm edit: %.2f ms (median of %d)\n  prepare:   %.1f ms\n", median(ms), runs, prepare_ms);
  }
  return 0;
}

const BenchRegistrar bench_registrar({"edit", "warm edit latency of a prepared session (IN required)",
                                      run_edit_bench});

}  // namespace
}  // namespace meshwave::cli
