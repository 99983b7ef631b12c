#include "host/proxy/locate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace meshwave {
namespace {

// Twice the signed area of (a, b, p), computed in a canonical order of a and b so that
// orient(a, b, p) == -orient(b, a, p) exactly.
double orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& p) {
  const bool ab = a.x < b.x || (a.x == b.x && a.y < b.y);
  if (ab) return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
  return -((a.x - b.x) * (p.y - b.y) - (a.y - b.y) * (p.x - b.x));
}

uint32_t cell_of(double c, uint32_t cells) {
  const double f = std::floor(c * cells);
  return uint32_t(std::clamp(f, 0.0, double(cells - 1)));
}

}  // namespace

UvLocator::UvLocator(std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles)
    : uv_(uv), triangles_(triangles) {
  cells_ = uint32_t(std::clamp(std::sqrt(double(triangles.size()) / 2.0), 1.0, 2048.0));
  const uint32_t total = cells_ * cells_;
  std::vector<uint32_t> count(total + 1, 0);
  auto for_cells = [&](const glm::uvec3& t, auto&& fn) {
    const glm::dvec2 a = uv[t.x], b = uv[t.y], c = uv[t.z];
    const double pad = 1e-12;
    const uint32_t x0 = cell_of(std::min({a.x, b.x, c.x}) - pad, cells_),
                   x1 = cell_of(std::max({a.x, b.x, c.x}) + pad, cells_);
    const uint32_t y0 = cell_of(std::min({a.y, b.y, c.y}) - pad, cells_),
                   y1 = cell_of(std::max({a.y, b.y, c.y}) + pad, cells_);
    for (uint32_t y = y0; y <= y1; ++y)
      for (uint32_t x = x0; x <= x1; ++x) fn(y * cells_ + x);
  };
  for (const glm::uvec3& t : triangles) for_cells(t, [&](uint32_t c) { ++count[c + 1]; });
  for (uint32_t c = 0; c < total; ++c) count[c + 1] += count[c];
  cell_start_ = count;
  cell_triangles_.resize(count[total]);
  std::vector<uint32_t> fill(count.begin(), count.end() - 1);
  for (uint32_t i = 0; i < triangles.size(); ++i)
    for_cells(triangles[i], [&](uint32_t c) { cell_triangles_[fill[c]++] = i; });  // ascending per cell
}

UvLocation UvLocator::locate(const glm::dvec2& p, bool* fallback) const {
  const uint32_t cell = cell_of(p.y, cells_) * cells_ + cell_of(p.x, cells_);
  auto barycentric = [&](uint32_t i) {
    const glm::uvec3 t = triangles_[i];
    const glm::dvec2 a = uv_[t.x], b = uv_[t.y], c = uv_[t.z];
    return glm::dvec3(orient(b, c, p), orient(c, a, p), orient(a, b, p));
  };
  auto normalized = [](const glm::dvec3& w) {
    const double s = w.x + w.y + w.z;
    return s != 0.0 ? w / s : glm::dvec3(1.0 / 3.0);
  };
  for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
    const uint32_t i = cell_triangles_[k];
    const glm::dvec3 w = barycentric(i);
    if (w.x >= 0.0 && w.y >= 0.0 && w.z >= 0.0 && (w.x + w.y + w.z) > 0.0) {
      if (fallback) *fallback = false;
      return {i, normalized(w)};
    }
  }
  // Fallback: the candidate whose smallest normalized barycentric is largest.
  UvLocation best;
  double best_min = -std::numeric_limits<double>::infinity();
  auto consider = [&](uint32_t i) {
    const glm::dvec3 w = normalized(barycentric(i));
    const double m = std::min({w.x, w.y, w.z});
    if (m > best_min) best_min = m, best = {i, w};
  };
  if (cell_start_[cell] < cell_start_[cell + 1])
    for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) consider(cell_triangles_[k]);
  else
    for (uint32_t i = 0; i < triangles_.size(); ++i) consider(i);
  if (fallback) *fallback = true;
  return best;
}

uint32_t locate_points(std::span<UvLocation> out, std::span<const glm::dvec2> points,
                       std::span<const glm::dvec2> uv, std::span<const glm::uvec3> triangles) {
  const UvLocator locator(uv, triangles);
  uint32_t fallbacks = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    bool fb = false;
    out[i] = locator.locate(points[i], &fb);
    fallbacks += fb ? 1 : 0;
  }
  return fallbacks;
}

}  // namespace meshwave
