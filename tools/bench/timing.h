// Timing of the `meshwave bench` stages: wall time with meshwave::Stopwatch
// (host/common/progress.h), CPU time with the two clocks below, and the one
// figure every stage reports, the median of its timed runs.
#pragma once

#include <vector>

#include "host/common/progress.h"

namespace meshwave::cli {

// The median of a stage's timed runs (the mean of the middle two for an even
// count; 0 for none).
double median(std::vector<double> values);

// CPU time of the calling thread, ms (less disturbed than wall time on a
// shared machine).
double thread_cpu_ms();

// CPU time of the whole process, ms: every thread (on lavapipe the GPU's work
// runs in its threads). Unlike wall time it hardly grows when other processes
// share the cores.
double process_cpu_ms();

// Wall time and process CPU time of one call, ms.
struct WallAndCpu {
  double wall_ms = 0;
  double cpu_ms = 0;
};

template <class F>
WallAndCpu timed(F&& f) {
  const double cpu = process_cpu_ms();
  Stopwatch wall;
  f();
  const double wall_ms = wall.ms();
  return {wall_ms, process_cpu_ms() - cpu};
}

}  // namespace meshwave::cli
