// The surface's area density on a uv raster, for the patch density of the
// coarse relaxation levels (docs/SAMPLING.md "Convergence": DESIGN.md §4's
// quad density measured over the cell's surface patch instead of over its 4
// corners).
//
// The finest level's criterion measures M_R with chord quads of about 1/N of
// the square. A coarse cell covers many such quads; its chord quad through 4
// far-apart corners misses the surface that folds in between (docs/SAMPLING.md
// "Convergence" measures by how much), so a coarse level relaxed on chords
// starts the next level far from uniform. The coarse levels instead use sigma,
// the 3D area per unit uv area of S as the finest regular grid sees it: texel
// (i, j) of the (N-1)^2 raster is the chord-quad area of the regular N x N
// grid's cell (i, j) over its uv area. A level of side n box-averages it onto
// 2k(n-1) texels and estimates a cell's patch area as its uv area times the
// mean of sigma sampled bilinearly at k x k points of the cell — smooth in the
// corners' positions and consistent with what the finest level measures.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "host/sampling/locate.h"

namespace meshwave::sampling {

struct AreaDensityRaster {
  uint32_t side = 0;         // side x side texels over [0,1]^2
  std::vector<float> sigma;  // texel (i, j) at j*side + i: mean 3D area per uv area
};

// sigma of S (triangulation `index`, 3D positions vertex_values[k].xyz) as
// the regular n x n grid sees it: (n-1)^2 texels. Throws InputError on n < 2
// or mismatched sizes.
AreaDensityRaster regular_grid_area_density(const LocateIndex& index,
                                            std::span<const glm::vec4> vertex_values, uint32_t n);

// Box average of `raster` (piecewise constant) onto side x side texels (exact overlaps).
AreaDensityRaster resample_area_density(const AreaDensityRaster& raster, uint32_t side);

// Bilinear sample between texel centres, clamped at the border. Mirrors
// area_density() in shaders/sampling_common.glsl (same float arithmetic).
float sample_area_density(const AreaDensityRaster& raster, glm::vec2 uv);

}  // namespace meshwave::sampling
