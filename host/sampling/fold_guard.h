// The fold guard of the relaxation step (DESIGN.md §4: "a step that would fold a grid
// triangle in uv is halved for that sample (a few times at most), else not taken").
// Mirrored by shaders/sampling_fold_guard.glsl (sampling_relax.comp, every colour pass).
#pragma once

#include <algorithm>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <span>
#include <vector>

namespace meshwave::sampling {

// Smallest uv area a grid triangle may keep: 1e-6 of a regular cell's.
inline float fold_guard_min_area(uint32_t n) {
  return 1e-6f / float((n - 1u) * (n - 1u));
}

// A grid node's 6 triangles (the grid's cells split along (x,y)-(x+1,y+1)), each as the offsets
// of its other two nodes (A, B) in counter-clockwise order: the triangle is positive when the
// node lies left of A -> B.
inline constexpr int kGridStarRing[12][2] = {{1, 0},   {1, 1},  {1, 1},  {0, 1},   {0, 1},  {-1, 0},
                                             {-1, -1}, {0, -1}, {-1, 0}, {-1, -1}, {0, -1}, {1, 0}};

// True when every one of sample i's 6 grid triangles (kGridStarRing) has uv area > min_area
// with sample i at `p` and its neighbours in `u`.
inline bool grid_triangles_ok(std::span<const glm::vec2> u, uint32_t n, uint32_t i, glm::vec2 p,
                              float min_area) {
  const auto& ring = kGridStarRing;
  const int x = int(i % n), y = int(i / n), last = int(n) - 1;
  for (int k = 0; k < 6; ++k) {
    const int ax = x + ring[2 * k][0], ay = y + ring[2 * k][1];
    const int bx = x + ring[2 * k + 1][0], by = y + ring[2 * k + 1][1];
    if (ax < 0 || ay < 0 || ax > last || ay > last || bx < 0 || by < 0 || bx > last || by > last) continue;
    const glm::vec2 a = u[uint32_t(ay) * n + uint32_t(ax)] - p, b = u[uint32_t(by) * n + uint32_t(bx)] - p;
    if (!(a.x * b.y - a.y * b.x > min_area)) return false;
  }
  return true;
}

// Sample i's position after the guarded step: u_i + step (clamped to the square), the step
// halved up to max_halvings times while it would fold one of its triangles, else u_i.
inline glm::vec2 guarded_position(std::span<const glm::vec2> u, uint32_t n, uint32_t i, glm::vec2 step,
                                  uint32_t max_halvings) {
  const float min_area = fold_guard_min_area(n);
  for (uint32_t h = 0; h <= max_halvings; ++h) {
    const glm::vec2 candidate = glm::clamp(u[i] + step, glm::vec2(0.0f), glm::vec2(1.0f));
    if (grid_triangles_ok(u, n, i, candidate, min_area)) return candidate;
    step *= 0.5f;
  }
  return u[i];
}

// Samples of an n x n grid (index y*n + x) one of whose grid triangles has uv area <= the
// guard's minimum.
uint32_t grid_samples_on_folds(std::span<const glm::vec2> u, uint32_t n);

// Makes a folded grid fold-free: the bilinear upsample of a fold-free grid (sample.cpp's
// coarse-to-fine step) folds where a coarse cell is far from convex (seen with
// adaptive-literal). The regular n x n grid is moved toward `u` with the guard, colour by
// colour ((x + y) mod 3, as in relax.h), until nothing moves (64 rounds at most); the result,
// written to `u`, has no fold and equals the old `u` wherever the guard let it get there.
// Returns the number of samples left off their old position.
uint32_t untangle_grid(std::vector<glm::vec2>& u, uint32_t n, uint32_t max_halvings = 4);

}  // namespace meshwave::sampling
