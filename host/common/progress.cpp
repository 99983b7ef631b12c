#include "host/common/progress.h"

#include <atomic>
#include <cstdio>

namespace meshwave {
namespace {
std::atomic<bool> g_progress{false};
}

void set_progress_enabled(bool enabled) { g_progress = enabled; }
bool progress_enabled() { return g_progress; }

void progress(const std::string& stage, const std::string& message) {
  if (!g_progress) return;
  std::fprintf(stderr, "meshwave: %s: %s\n", stage.c_str(), message.c_str());
  std::fflush(stderr);
}

}  // namespace meshwave
