// Meshes shared by tests/pipeline_transfer_test.cpp and tests/cli_transfer_test.cpp.
#pragma once

#include <cmath>

#include "host/generate/generate.h"
#include "host/mesh/mesh.h"

namespace meshwave::test {

constexpr double kTransferWave = 0.005;  // amplitude of the fine waves
constexpr int kTransferCycles = 12;      // waves across the square: in level 3 (8-16 cycles) of a 128 grid

inline double fine_waves(double x, double y) {
  constexpr double pi = 3.14159265358979323846;
  return kTransferWave * std::sin(2 * pi * kTransferCycles * x) * std::sin(2 * pi * kTransferCycles * y);
}

// A 129 x 129 grid over [0,1]^2: a smooth saddle (coarse, must not transfer)
// plus the fine waves (must transfer).
inline Mesh wavy_saddle() {
  Mesh mesh = generate::square_grid(129);
  for (auto& p : mesh.positions) p.z = 0.3 * (p.x - 0.5) * (p.y - 0.5) + fine_waves(p.x, p.y);
  return mesh;
}

}  // namespace meshwave::test
