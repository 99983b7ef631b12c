// The process's peak resident memory, for the commands' --json reports
// (issue 22: "--json reports the peak").
#pragma once

#include <sys/resource.h>

#include <cstdint>

namespace meshwave {

// The largest resident set this process has had so far, in bytes (getrusage's
// ru_maxrss, which Linux gives in KiB); 0 where the system does not say.
inline uint64_t peak_memory_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0 || usage.ru_maxrss < 0) return 0;
  return uint64_t(usage.ru_maxrss) * 1024u;
}

}  // namespace meshwave
