// `meshwave bench --stage wavelet`: forward and inverse 2D DWT of an N x N x 3
// grid, medians over --runs timed runs after a warm-up, each on freshly
// generated random data (generation and upload are not timed). GPU: one
// command buffer per transform, timed from submit to fence; CPU: the double
// precision reference. Besides wall time it reports the process CPU time of
// each transform (all threads, llvmpipe's included), which a loaded machine
// inflates far less than the wall time. MESHWAVE_WAVELET_PROFILE=1 also
// prints the median GPU time of every pass (one per level) to stderr.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "host/common/backend.h"
#include "host/common/errors.h"
#include "host/common/progress.h"
#include "host/gpu/context.h"
#include "host/gpu/resources.h"
#include "host/pipeline/option_names.h"
#include "host/wavelet/dwt.h"
#include "host/wavelet/dwt_gpu.h"
#include "tools/bench/stages.h"
#include "tools/bench/timing.h"
#include "tools/cli.h"

namespace meshwave::cli {
namespace {

int run_wavelet_bench(const Args& args) {
  const int resolution = static_cast<int>(args.int_or("resolution", 1024));
  wavelet::DwtOptions options;
  options.family = pipeline::parse_family(args.value_or("wavelet", "db3"));
  options.mode =
      args.has("mode") ? pipeline::parse_mode(*args.value("mode")) : wavelet::default_mode(options.family);
  options.levels = static_cast<int>(args.int_or("levels", 0));
  const Backend backend = pipeline::parse_backend(args.value_or("backend", "gpu"));
  const int runs = static_cast<int>(args.int_or("runs", 10));
  if (runs < 1 || runs > 10000) throw UsageError("--runs must be in 1..10000");
  const int levels = wavelet::resolve_levels(resolution, options);
  constexpr int kChannels = 3;
  const std::size_t count = std::size_t(kChannels) * resolution * resolution;
  set_progress_enabled(!args.flag("quiet") && !args.flag("json"));

  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<double> forward_ms, inverse_ms, forward_cpu_ms, inverse_cpu_ms;
  std::string device = "cpu reference (double)";

  if (backend == Backend::gpu) {
    gpu::Context& context = gpu::Context::shared();
    device = context.device_name();
    const wavelet::Dwt2Gpu dwt(context, resolution, kChannels, options);
    gpu::Buffer signal(context, dwt.buffer_bytes()), coefficients(context, dwt.buffer_bytes()),
        back(context, dwt.buffer_bytes());
    std::vector<float> data(count);
    const bool profile = std::getenv("MESHWAVE_WAVELET_PROFILE") != nullptr;
    gpu::CommandRecorder recorder(context, profile ? 2 * (levels + 1) : 0);
    std::vector<std::vector<double>> forward_pass_ms(levels), inverse_pass_ms(levels);
    const auto record_passes = [&](std::vector<std::vector<double>>& out, const std::vector<int>& slots) {
      for (std::size_t p = 1; p < slots.size() && p <= out.size(); ++p)
        out[p - 1].push_back(recorder.elapsed_ms(slots[p - 1], slots[p]));
    };
    for (int run = -1; run < runs; ++run) {  // run -1: warm-up
      for (float& v : data) v = dist(rng);
      signal.upload(std::span<const float>(data));
      recorder.reset();
      std::vector<int> slots;
      if (profile) slots.push_back(recorder.timestamp());
      dwt.record_forward(recorder, coefficients, signal, profile ? &slots : nullptr);
      const auto tf = timed([&] { recorder.submit(); });
      if (profile && run >= 0) record_passes(forward_pass_ms, slots);
      recorder.reset();
      slots.clear();
      if (profile) slots.push_back(recorder.timestamp());
      dwt.record_inverse(recorder, back, coefficients, profile ? &slots : nullptr);
      const auto ti = timed([&] { recorder.submit(); });
      if (profile && run >= 0) record_passes(inverse_pass_ms, slots);
      if (run >= 0) {
        forward_ms.push_back(tf.wall_ms);
        inverse_ms.push_back(ti.wall_ms);
        forward_cpu_ms.push_back(tf.cpu_ms);
        inverse_cpu_ms.push_back(ti.cpu_ms);
      }
      progress("bench", "wavelet run " + std::to_string(run + 1) + "/" + std::to_string(runs));
    }
    if (profile) {
      std::fprintf(stderr, "wavelet passes (median GPU ms), forward level 1..%d:", levels);
      for (auto& v : forward_pass_ms) std::fprintf(stderr, " %.3f", v.empty() ? 0.0 : median(v));
      std::fprintf(stderr, "\nwavelet passes (median GPU ms), inverse level %d..1:", levels);
      for (auto& v : inverse_pass_ms) std::fprintf(stderr, " %.3f", v.empty() ? 0.0 : median(v));
      std::fprintf(stderr, "\n");
    }
  } else {
    std::vector<double> data(count), coefficients(count), back(count);
    for (int run = -1; run < runs; ++run) {
      for (double& v : data) v = dist(rng);
      const auto tf = timed([&] { wavelet::dwt2_forward_cpu(coefficients, data, resolution, options); });
      const auto ti = timed([&] { wavelet::dwt2_inverse_cpu(back, coefficients, resolution, options); });
      if (run >= 0) {
        forward_ms.push_back(tf.wall_ms);
        inverse_ms.push_back(ti.wall_ms);
        forward_cpu_ms.push_back(tf.cpu_ms);
        inverse_cpu_ms.push_back(ti.cpu_ms);
      }
    }
  }

  // Bytes the GPU transform reads plus writes (float32): every level is one
  // pass that reads its n x n band (forward: the plain band; inverse: LL and
  // details) once and writes n x n values once, per channel. (The fused
  // passes also re-read an 8-row halo per 64-row strip, mostly from cache.)
  double forward_bytes = 0;
  for (int l = 1; l <= levels; ++l) {
    const double n = resolution >> (l - 1);
    forward_bytes += 2.0 * kChannels * n * n * 4;
  }
  const double inverse_bytes = forward_bytes;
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
                    {"inverse_bytes", inverse_bytes},
                    {"forward_cpu_ms", median(forward_cpu_ms)},
                    {"inverse_cpu_ms", median(inverse_cpu_ms)}};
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
