// The process's peak resident memory, for the commands' --json reports
// (issue 22: "--json reports the peak").
#pragma once

#include <sys/resource.h>

#include <cstdint>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace meshwave {

// Gives the heap's free memory back to the system (glibc's malloc_trim; nothing elsewhere).
// The CLI keeps freed memory for reuse (tools/meshwave.cpp: first touches are slow in a VM);
// a stage that ends a command's largest phase calls this so that the phases after it do not
// stack on top of its freed memory in the peak.
inline void release_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

// The largest resident set this process has had so far, in bytes (getrusage's
// ru_maxrss, which Linux gives in KiB); 0 where the system does not say.
inline uint64_t peak_memory_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0 || usage.ru_maxrss < 0) return 0;
  return uint64_t(usage.ru_maxrss) * 1024u;
}

}  // namespace meshwave
