// Checks of a requested sampling grid side N, shared by the command line
// (--resolution) and the public API (EditSessionOptions::resolution), so both
// refuse the same values with the same message before anything is prepared.
#pragma once

#include <cstdint>
#include <string>

namespace meshwave::pipeline {

// What an edit session keeps per sample (about 1 KB, measured on SheenCloth
// at N = 512 and 1024).
inline constexpr double kSessionBytesPerSample = 1000.0;

// `n` as a grid side: a power of two in 64..4096, else UsageError
// "<label> N: expected a power of two in 64..4096".
uint32_t checked_resolution(long long n, const std::string& label);

// Refuses an N x N sampling grid whose buffers would not fit in the memory
// this machine has available (MemAvailable of /proc/meminfo;
// MESHWAVE_AVAILABLE_MEMORY=BYTES overrides it), before anything is
// allocated: InputError "<label> N needs about ... GB ..." with both figures.
// bytes_per_sample: what the caller keeps per sample (kSessionBytesPerSample
// for an edit session).
void check_resolution_memory(uint32_t n, double bytes_per_sample, const std::string& label = "--resolution");

// What prepare, edit and filter keep per vertex of the mesh at their peak: 876
// and 886 MB at 1M vertices with N = 256 (65 MB of it the grid), 240 MB at
// 250k (docs/BENCHMARKS.md "Large assets"), rounded up.
inline constexpr double kBytesPerVertex = 850.0;

// Refuses a mesh whose vertices and N x N grid would not fit in the memory
// available (as check_resolution_memory reads it), before any work:
// InputError "<what>: <V> vertices need about ... GB ..., this machine has ...".
void check_mesh_memory(const std::string& what, uint64_t vertices, uint32_t n, double bytes_per_sample);

}  // namespace meshwave::pipeline
