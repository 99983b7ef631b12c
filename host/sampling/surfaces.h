// Parameterized test surfaces with strongly varying stretch, built directly
// as height fields (or flat maps) over the unit square: uv = (x, y) is an
// exact, valid parameterization, so the sampling stage can be tested without
// the parameterization stage. Deterministic for a given seed.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "host/sampling/sample.h"

namespace meshwave::sampling {

enum class TestSurface {
  bump,            // flat square with a tall narrow Gaussian bump: z = 0.5 exp(-r^2 / (2 * 0.06^2))
  cap,             // deep spherical cap: z = sqrt(0.72^2 - r^2) (slope ~5 at the corners)
  corner_refined,  // flat square, vertices graded toward (0,0) (x^3): uv-uniform is already uniform
  strip,           // long flat strip 8 x 1 whose length is stretched exponentially along u (x7.4)
  bumpy,           // seeded random smooth bumps (used for CPU/GPU agreement)
};

// "bump", "cap", "corner-refined", "strip", "bumpy"; InputError otherwise.
TestSurface parse_test_surface(const std::string& name);
const char* to_string(TestSurface surface);

// A side x side vertex grid over [0,1]^2 (interior vertices jittered by
// `jitter` of a cell, seeded), each cell split along alternating diagonals,
// lifted by the surface's map.
SampledSurface make_test_surface(TestSurface surface, uint32_t side, uint64_t seed = 1, double jitter = 0.3);

// An n x n sampling grid (index y*n + x) for relaxation tests: the regular grid with each
// interior coordinate moved by a seeded uniform amount in [-jitter, jitter] of a cell (border
// samples stay on their sides, corners fixed). Fold-free for jitter < 0.25.
std::vector<glm::vec2> jittered_sampling_grid(uint32_t n, uint32_t seed, float jitter);

}  // namespace meshwave::sampling
