// `meshwave bench --stage render [IN] [--resolution N] [--backend gpu|cpu] [--runs K]`:
// median wall time of one N x N picture (default 512; the whole render_mesh
// call: pipeline creation, upload, draw, read-back, downsampling), of IN or of
// a seeded 128 x 256 bumpy disc (32 770 triangles).
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/generate/generate.h"
#include "host/gpu/context.h"
#include "host/pipeline/option_names.h"
#include "host/render/render.h"
#include "host/render/world_mesh.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"
#include "tools/render_input.h"

namespace meshwave::cli {
namespace {

int bench_render(const Args& args) {
  const bool quiet = args.flag("quiet");
  set_progress_enabled(!quiet);
  Mesh mesh;
  std::string source;
  if (!args.positional().empty()) {
    source = args.positional()[0];
    mesh = render::world_space_mesh(load_for_render(source, static_cast<int>(args.int_or("mesh", -1))));
  } else {
    source = "bumpy_disc(128, 256, 12 bumps, seed 1)";
    mesh = generate::bumpy_disc(128, 256, 12, 1);
  }
  render::RenderOptions options;
  const long long n = args.int_or("resolution", 512);
  if (n < 1 || n > 16384)
    throw UsageError("--resolution must be in 1..16384 (got " + std::to_string(n) + ")");
  options.width = options.height = static_cast<int>(n);
  options.backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  const long long runs = args.int_or("runs", 10);
  if (runs < 1) throw UsageError("--runs must be >= 1");
  (void)render::render_mesh(mesh, options);  // warm-up (device creation, shader compilation caches)
  std::vector<double> ms;
  for (long long r = 0; r < runs; ++r) {
    Stopwatch clock;
    (void)render::render_mesh(mesh, options);
    ms.push_back(clock.ms());
  }
  std::sort(ms.begin(), ms.end());  // min_ms and max_ms are its ends
  const double median_ms = median(ms);
  const std::string device =
      options.backend == Backend::gpu ? gpu::Context::shared().device_name() : std::string("cpu");
  if (args.flag("json")) {
    nlohmann::json j{{"stage", "render"},
                     {"mesh", source},
                     {"triangles", mesh.triangles.size()},
                     {"resolution", n},
                     {"supersample", options.supersample},
                     {"backend", to_string(options.backend)},
                     {"device", device},
                     {"runs", runs},
                     {"median_ms", median_ms},
                     {"min_ms", ms.front()},
                     {"max_ms", ms.back()}};
    print_json(j.dump());
  } else {
    std::printf(
        "render %lldx%lld (supersample %d), %zu triangles, %s on %s: median %.1f ms over %lld runs "
        "(min %.1f, max %.1f)\n",
        n, n, options.supersample, mesh.triangles.size(), to_string(options.backend), device.c_str(),
        median_ms, runs, ms.front(), ms.back());
  }
  return 0;
}

const BenchRegistrar bench_registrar({
    "render",
    "one N x N picture of a mesh (offscreen Vulkan pipeline or CPU reference)",
    bench_render,
});

}  // namespace
}  // namespace meshwave::cli
