// `meshwave bench --stage wavelet`: forward and inverse 2D DWT of an N x N x 3
// grid, medians over --runs timed runs after a warm-up, each on freshly
// generated random data (generation and upload are not timed). GPU: one
// command buffer per transform, timed from submit to fence; CPU: the double
// precision reference.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/wavelet/dwt.h"
#include "host/wavelet/dwt_gpu.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

int run_wavelet_bench(const Args& args) {
  const int resolution = static_cast<int>(args.int_or("resolution", 1024));
  wavelet::DwtOptions options;
  options.family = wavelet::parse_family(args.value_or("wavelet", "db3"));
  options.mode =
      args.has("mode") ? wavelet::parse_mode(*args.value("mode")) : wavelet::default_mode(options.family);
  options.levels = static_cast<int>(args.int_or("levels", 0));
  const Backend backend = parse_backend(args.value_or("backend", "gpu"));
  const int runs = static_cast<int>(args.int_or("runs", 10));
  if (runs < 1 || runs > 10000) throw UsageError("--runs must be in 1..10000");
  const int levels = wavelet::resolve_levels(resolution, options);
  constexpr int kChannels = 3;
  const std::size_t count = std::size_t(kChannels) * resolution * resolution;
  set_progress_enabled(!args.flag("quiet") && !args.flag("json"));

  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<double> forward_ms, inverse_ms;
  std::string device = "cpu reference (double)";

  if (backend == Backend::gpu) {
    gpu::Context& context = gpu::Context::shared();
    device = context.device_name();
    const wavelet::Dwt2Gpu dwt(context, resolution, kChannels, options);
    gpu::Buffer signal(context, dwt.buffer_bytes()), coefficients(context, dwt.buffer_bytes()),
        back(context, dwt.buffer_bytes());
    std::vector<float> data(count);
    gpu::CommandRecorder recorder(context, 0);
    for (int run = -1; run < runs; ++run) {  // run -1: warm-up
      for (float& v : data) v = dist(rng);
      signal.upload(std::span<const float>(data));
      recorder.reset();
      dwt.record_forward(recorder, coefficients, signal);
      Stopwatch f;
      recorder.submit();
      const double tf = f.ms();
      recorder.reset();
      dwt.record_inverse(recorder, back, coefficients);
      Stopwatch i;
      recorder.submit();
      const double ti = i.ms();
      if (run >= 0) {
        forward_ms.push_back(tf);
        inverse_ms.push_back(ti);
      }
      progress("bench", "wavelet run " + std::to_string(run + 1) + "/" + std::to_string(runs));
    }
  } else {
    std::vector<double> data(count), coefficients(count), back(count);
    for (int run = -1; run < runs; ++run) {
      for (double& v : data) v = dist(rng);
      Stopwatch f;
      wavelet::dwt2_forward_cpu(coefficients, data, resolution, options);
      const double tf = f.ms();
      Stopwatch i;
      wavelet::dwt2_inverse_cpu(back, coefficients, resolution, options);
      const double ti = i.ms();
      if (run >= 0) {
        forward_ms.push_back(tf);
        inverse_ms.push_back(ti);
      }
    }
  }

  // Bytes the GPU transform reads plus writes (float32): a level with a band
  // of side n >= 16 runs a row and a column pass, each reading and writing
  // n^2 per channel; the small fused levels read and write theirs once; the
  // inverse first copies the coefficients into the output buffer.
  double forward_bytes = 0;
  for (int l = 1; l <= levels; ++l) {
    const double n = resolution >> (l - 1);
    forward_bytes += (n >= 16 ? 4.0 : 2.0) * kChannels * n * n * 4;
  }
  const double inverse_bytes = forward_bytes + 2.0 * count * 4;
  const double f = median(forward_ms), i = median(inverse_ms);
  if (args.flag("json")) {
    nlohmann::json j;
    j["wavelet"] = {{"resolution", resolution},
                    {"levels", levels},
                    {"forward_ms", f},
                    {"inverse_ms", i},
                    {"backend", to_string(backend)},
                    {"device", device},
                    {"family", wavelet::to_string(options.family)},
                    {"mode", wavelet::to_string(options.mode)},
                    {"channels", kChannels},
                    {"runs", runs},
                    {"forward_bytes", forward_bytes},
                    {"inverse_bytes", inverse_bytes}};
    print_json(j.dump());
  } else {
    std::printf(
        "wavelet %s/%s %dx%dx%d, %d levels, %s (%s): forward %.3f ms, inverse %.3f ms (median of %d)\n",
        wavelet::to_string(options.family), wavelet::to_string(options.mode), resolution, resolution,
        kChannels, levels, to_string(backend), device.c_str(), f, i, runs);
  }
  return 0;
}

const BenchRegistrar registrar({"wavelet", "2D DWT forward and inverse of an N x N x 3 grid",
                                run_wavelet_bench});

}  // namespace
}  // namespace meshwave::cli
