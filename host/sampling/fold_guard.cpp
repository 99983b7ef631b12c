#include "host/sampling/fold_guard.h"

namespace meshwave::sampling {

uint32_t grid_samples_on_folds(std::span<const glm::vec2> u, uint32_t n) {
  const float min_area = fold_guard_min_area(n);
  uint32_t count = 0;
  for (uint32_t i = 0; i < n * n; ++i)
    if (!grid_triangles_ok(u, n, i, u[i], min_area)) ++count;
  return count;
}

uint32_t untangle_grid(std::vector<glm::vec2>& u, uint32_t n, uint32_t max_halvings) {
  const std::vector<glm::vec2> target = u;
  for (uint32_t y = 0; y < n; ++y)
    for (uint32_t x = 0; x < n; ++x)
      u[std::size_t(y) * n + x] = glm::vec2(float(x) / float(n - 1), float(y) / float(n - 1));
  const int last = int(n) - 1;
  for (int round = 0; round < 64; ++round) {
    bool moved = false;
    for (uint32_t colour = 0; colour < 3; ++colour)
      for (uint32_t i = 0; i < n * n; ++i) {
        const int x = int(i % n), y = int(i / n);
        if (uint32_t(x + y) % 3u != colour || ((x == 0 || x == last) && (y == 0 || y == last))) continue;
        if (u[i] == target[i]) continue;
        const glm::vec2 before = u[i];
        u[i] = guarded_position(u, n, i, target[i] - u[i], max_halvings);
        moved = moved || u[i] != before;
      }
    if (!moved) break;
  }
  uint32_t off = 0;
  for (uint32_t i = 0; i < n * n; ++i) off += u[i] != target[i] ? 1u : 0u;
  return off;
}

}  // namespace meshwave::sampling
