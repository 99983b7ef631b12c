// Measures of a sampling grid (DESIGN.md §4 "Measures"), used by the tool,
// the tests and the benchmarks. All CPU, double precision.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>

#include "host/sampling/sample.h"

namespace meshwave::sampling {

struct SamplingMeasures {
  // |R|^-1 sum |D(i) - mean D| / mean D with the quad density (0: uniform).
  double uniformity = 0;
  // Coefficient of variation (std / mean) of M_R's 3D axis-edge lengths.
  double edge_cv = 0;
  // Grid triangles with signed uv area <= 0 (must be 0).
  uint64_t folded_cells = 0;
  // Correspondence distance between M_R and M, relative to M's bounding-box
  // diagonal: |S_R(u) - S_M(u)| at M's vertices (located in R) and at the
  // centroids of R's triangles (located in M) — an upper bound of the
  // two-sided surface distance. RMS and max.
  double fidelity_rms = 0;
  double fidelity_max = 0;
};

// Quad density of DESIGN.md §4 at every sample of an n x n grid of 3D points.
std::vector<double> quad_density(std::span<const glm::dvec3> grid_positions, uint32_t n);
// The same from the chord-quad areas of the (n-1)^2 cells (row-major): the density, and the
// uniformity |R|^-1 sum |D - mean D| / mean D (also the flow's criterion, equalize.h).
std::vector<double> quad_density_of_areas(std::span<const double> quad_area, uint32_t n);
double uniformity_of_areas(std::span<const double> quad_area, uint32_t n);
// Uniformity of an n x n grid of 3D points.
double uniformity(std::span<const glm::dvec3> grid_positions, uint32_t n);
// Coefficient of variation of the axis-edge lengths.
double edge_cv(std::span<const glm::dvec3> grid_positions, uint32_t n);
// Grid triangles of an n x n uv grid with signed area <= 0.
uint64_t folded_cells(std::span<const glm::dvec2> grid_uv, uint32_t n);

// All measures of `grid` sampled from `surface`. `fidelity` false skips the
// (slower) fidelity figures.
SamplingMeasures measure(const SampledSurface& surface, const SamplingGrid& grid, bool fidelity = true);

}  // namespace meshwave::sampling
