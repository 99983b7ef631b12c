#include "host/pipeline/resolution.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "host/common/errors.h"

namespace meshwave::pipeline {

uint32_t checked_resolution(long long n, const std::string& label) {
  if (n < 64 || n > 4096 || (n & (n - 1)) != 0)
    throw UsageError(label + " " + std::to_string(n) + ": expected a power of two in 64..4096");
  return static_cast<uint32_t>(n);
}

namespace {

// MESHWAVE_AVAILABLE_MEMORY if set, else MemAvailable of /proc/meminfo; 0: unknown.
double available_memory() {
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
  return available;
}

}  // namespace

void check_resolution_memory(uint32_t n, double bytes_per_sample, const std::string& label) {
  const double available = available_memory();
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

void check_mesh_memory(const std::string& what, uint64_t vertices, uint32_t n, double bytes_per_sample) {
  const double available = available_memory();
  if (!(available > 0)) return;  // unknown: no bound
  const double grid = double(n) * double(n) * bytes_per_sample;
  const double needed = double(vertices) * kBytesPerVertex + grid;
  if (needed > available) {
    auto size = [](double bytes) {
      char text[32];
      if (bytes >= 1e9)
        std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
      else
        std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
      return std::string(text);
    };
    throw InputError(what + ": " + std::to_string(vertices) + " vertices need about " + size(needed) +
                     " (about " + std::to_string(int(kBytesPerVertex)) + " bytes each, and " + size(grid) +
                     " for the " + std::to_string(n) + " x " + std::to_string(n) +
                     " grid), this machine has " + size(available) + " available");
  }
}

}  // namespace meshwave::pipeline
