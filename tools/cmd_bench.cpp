// `meshwave bench --stage NAME`: runs one stage's benchmark. Stages register
// themselves with a BenchRegistrar (tools/bench/stages.h); each prints medians over
// repeated runs on fresh data, and one JSON object with --json.
#include <cstdio>

#include "host/common/errors.h"
#include "tools/bench/stages.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int run_bench(const Args& args) {
  const std::string stage = args.value_or("stage", "");
  const auto& stages = bench_stages();
  std::string names;
  for (const auto& [name, s] : stages) names += (names.empty() ? "" : ", ") + name;
  if (stage.empty()) throw UsageError("--stage is required (one of: " + names + ")");
  const auto it = stages.find(stage);
  if (it == stages.end()) throw UsageError("unknown stage '" + stage + "' (one of: " + names + ")");
  return it->second.run(args);
}

const CommandRegistrar registrar({
    "bench",
    "benchmark one stage (medians over repeated runs)",
    "meshwave bench --stage STAGE [IN] [--resolution N] [--wavelet W] [--backend gpu|cpu] [--runs K] "
    "[--json]",
    "Each stage reports the median of --runs timed runs after a warm-up, on fresh data.\n"
    "Stages: see --stage with an unknown name for the list compiled in.",
    {
        {"stage", "STAGE", "which stage to benchmark"},
        {"resolution", "N", "grid resolution N (N x N samples)"},
        {"wavelet", "W", "wavelet family (haar, db2, db3, db4, cdf97)"},
        {"mode", "MODE", "wavelet boundary mode (periodization, symmetric)"},
        {"levels", "L", "wavelet levels (default: down to an 8x8 LL band)"},
        {"boundary", "odd|coons",
         "edit stage: the transform's border treatment (default odd; docs/WAVELETS.md)"},
        {"frames", "world|local", "edit stage: details in xyz (default) or turned with the proxy's frames"},
        {"sampling", "MODE", "sampling mode (regular, zhou, adaptive, adaptive-literal)"},
        {"method", "flow|relaxation",
         "sampling stage: adaptive sampling by the density flow (default) or the relaxation "
         "(docs/SAMPLING.md)"},
        {"backend", "gpu|cpu", "which implementation to time (default gpu)"},
        {"runs", "K", "timed runs (default 10, at least 10 for reported medians)"},
        {"iterations", "K", "iteration cap per level of a relaxation (sampling; default 1500)"},
        {"mesh", "I", "glTF mesh index"},
        {"vertices", "N", "size of the generated meshes (param, proxy stages)"},
        {"proxy-vertices", "N",
         "proxy stage: the proxy's size (default 2000; 0: prepare's default, 1% of the vertices)"},
        {"solver", "NAMES",
         "param stage: time only these (comma-separated: amg, umfpack, umfpack-amd, umfpack-nd, sparselu)"},
        {"openmesh", "", "proxy stage: run the OpenMesh DecimaterT variants above 300k vertices too"},
        {"json", "", "print one JSON object"},
        {"quiet", "", "no progress on stderr"},
    },
    0,
    1,
    run_bench,
});

}  // namespace
}  // namespace meshwave::cli
