#include "host/pipeline/resolution.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "host/common/errors.h"

namespace meshwave::pipeline {

uint32_t checked_resolution(long long n, const std::string& label) {
  if (n < 64 || n > 4096 || (n & (n - 1)) != 0)
    throw UsageError(label + " " + std::to_string(n) + ": expected a power of two in 64..4096");
  return static_cast<uint32_t>(n);
}

void check_resolution_memory(uint32_t n, double bytes_per_sample, const std::string& label) {
  double available = 0;
  if (const char* text = std::getenv("MESHWAVE_AVAILABLE_MEMORY")) {
    available = std::strtod(text, nullptr);
  } else {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    double kilobytes = 0;
    std::string unit;
    while (meminfo >> key >> kilobytes >> unit)
      if (key == "MemAvailable:") {
        available = kilobytes * 1024.0;
        break;
      }
  }
  if (!(available > 0)) return;  // unknown: no bound
  const double needed = double(n) * double(n) * bytes_per_sample;
  if (needed > available) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "%s %u needs about %.1f GB for its %u x %u samples (about %.0f bytes each), "
                  "this machine has %.1f GB available",
                  label.c_str(), n, needed / 1e9, n, n, bytes_per_sample, available / 1e9);
    throw InputError(line);
  }
}

}  // namespace meshwave::pipeline
