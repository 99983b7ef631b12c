#include "host/common/progress.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace meshwave {
namespace {
std::atomic<bool> g_progress{false};
const std::chrono::steady_clock::time_point g_loaded = std::chrono::steady_clock::now();
const bool g_trace = std::getenv("MESHWAVE_TRACE") != nullptr;
}  // namespace

void trace(const char* what) {
  if (!g_trace) return;
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - g_loaded).count();
  std::fprintf(stderr, "meshwave: trace: %8.1f ms %s\n", ms, what);
  std::fflush(stderr);
}

void set_progress_enabled(bool enabled) {
  g_progress = enabled;
}
bool progress_enabled() {
  return g_progress;
}

void progress(const std::string& stage, const std::string& message) {
  if (!g_progress) return;
  std::fprintf(stderr, "meshwave: %s: %s\n", stage.c_str(), message.c_str());
  std::fflush(stderr);
}

ProgressMeter::ProgressMeter(std::string stage, std::string what, double total, std::string unit,
                             unsigned check_every)
    : stage_(std::move(stage)),
      what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      check_every_(check_every == 0 ? 1 : check_every),
      enabled_(g_progress),
      start_(std::chrono::steady_clock::now()),
      last_line_(start_) {}

ProgressMeter::~ProgressMeter() {
  if (!finished_) finish(last_done_);
}

void ProgressMeter::finish(double done) {
  if (finished_) return;
  finished_ = true;
  if (enabled_ && printed_) report(done, true);
}

void ProgressMeter::report(double done, bool last) {
  last_done_ = done;
  const auto now = std::chrono::steady_clock::now();
  const double since_start = std::chrono::duration<double>(now - start_).count();
  if (!last && (since_start < 1.0 || std::chrono::duration<double>(now - last_line_).count() < 1.0)) return;
  last_line_ = now;
  printed_ = true;
  const double share = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  shown_share_ = std::max(shown_share_, share);
  const double rate = since_start > 0 ? done / since_start : 0.0;
  char rate_text[64] = "";
  if (!unit_.empty()) std::snprintf(rate_text, sizeof rate_text, " (%.0f %s/s)", rate, unit_.c_str());
  if (last)
    std::fprintf(stderr, "meshwave: %s: %s done in %.1f s%s\n", stage_.c_str(), what_.c_str(), since_start,
                 rate_text);
  else
    std::fprintf(stderr, "meshwave: %s: %s %.0f %%%s\n", stage_.c_str(), what_.c_str(), 100.0 * shown_share_,
                 rate_text);
  std::fflush(stderr);
}

}  // namespace meshwave
