// A minimal parallel loop for host stages whose items are independent (each item's result
// depends only on its inputs, so the output is the same for every thread count).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <thread>
#include <vector>

namespace meshwave {

// An override of the thread count for the whole process (the command line's
// --threads N); 0: none.
inline unsigned& host_threads_override() {
  static unsigned threads = 0;
  return threads;
}
inline void set_host_threads(unsigned threads) {
  host_threads_override() = threads;
}

// Threads host loops use: set_host_threads's count if set, else MESHWAVE_THREADS if set (>= 1),
// else the hardware's, at most 16.
inline unsigned host_threads() {
  if (host_threads_override() > 0) return host_threads_override();
  if (const char* text = std::getenv("MESHWAVE_THREADS")) {
    const int n = std::atoi(text);
    if (n >= 1) return unsigned(std::min(n, 64));
  }
  return std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
}

// Calls body(begin, end) over [0, count) split into contiguous chunks, one per thread; runs
// inline when count is below min_per_thread x 2 or one thread is configured.
template <class Body>
void parallel_for(std::size_t count, Body&& body, std::size_t min_per_thread = 1) {
  const std::size_t threads = std::min<std::size_t>(
      host_threads(), std::max<std::size_t>(1, count / std::max<std::size_t>(1, min_per_thread)));
  if (threads <= 1) {
    body(std::size_t(0), count);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(threads - 1);
  const std::size_t chunk = (count + threads - 1) / threads;
  for (std::size_t t = 1; t < threads; ++t) {
    const std::size_t begin = std::min(count, t * chunk), end = std::min(count, begin + chunk);
    workers.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(std::size_t(0), std::min(count, chunk));
  for (auto& worker : workers) worker.join();
}

}  // namespace meshwave
