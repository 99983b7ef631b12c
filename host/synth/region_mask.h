// Region masks of the synthesizer (DESIGN.md step 6, "optionally per region
// of the uv square (a mask)"; paper Fig. 5f-h).
//
// A region's mask is a weight in [0, 1] per *sample* of the grid R,
// evaluated at the sample's own uv (the relaxed grid's, so the mask follows
// the surface, not the grid index): 1 on the shape, falling to 0 with a
// smoothstep over `soft_edge` uv units outside it.
//
// How the spatial mask reaches the coefficients: a coefficient of level l
// at band position (r, c) is the response of the 2^l x 2^l block of samples
// rows [r 2^l, (r+1) 2^l), columns [c 2^l, (c+1) 2^l) (its filter's centre;
// the taps reach a few samples further). Its mask value is the mean of the
// sample mask over that block: the mask box-filtered down to each band's
// resolution, level by level (mask_pyramid). The LL band of level L uses
// the level-L mean too. A coefficient's gains are then
// g = g_outside + m (g_region - g_outside), region after region.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "host/synth/filter.h"

namespace meshwave::synth {

// What a region's shape is measured against.
struct RegionGeometry {
  uint32_t resolution = 0;                      // N: sample_uv holds N*N points
  std::span<const glm::dvec2> sample_uv;        // uv of sample (row i, column j) at i*N + j
  std::span<const glm::dvec2> proxy_uv;         // uv of each proxy vertex (for proxy_vertices regions)
  std::span<const glm::uvec3> proxy_triangles;  // the proxy's triangles, indices into proxy_uv
};

// The per-sample mask (N*N floats in [0, 1]). Throws InputError naming the
// region when a proxy vertex index is out of range or a proxy_vertices region
// is used without a proxy.
std::vector<float> region_mask(const Region& region, const RegionGeometry& geometry);

// Distance in uv from `p` to the region's shape (0 inside); used by
// region_mask, exposed for tests.
double distance_to_disc(glm::dvec2 p, glm::dvec2 center, double radius);
double distance_to_polygon(glm::dvec2 p, std::span<const glm::dvec2> polygon);
double distance_to_triangle(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c);

// The mask weight at uv distance `d` outside a shape with soft edge `w`.
double soft_edge_weight(double d, double w);

// Floats of a mask pyramid for levels 1..L: sum over l of (N >> l)^2.
std::size_t mask_pyramid_size(uint32_t resolution, uint32_t levels);
// Offset of level l's (N >> l)^2 block inside the pyramid: (N^2 - (N >> (l-1))^2) / 3.
std::size_t mask_pyramid_offset(uint32_t resolution, uint32_t level);
// The sample mask (N x N) box-filtered to N/2, N/4, ... N >> L, concatenated
// finest first; level l's value at (r, c) is at offset(l) + r * (N >> l) + c.
std::vector<float> mask_pyramid(std::span<const float> sample_mask, uint32_t resolution, uint32_t levels);

}  // namespace meshwave::synth
