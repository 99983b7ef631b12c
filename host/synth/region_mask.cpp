#include "host/synth/region_mask.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <string>

#include "host/common/errors.h"

namespace meshwave::synth {

namespace {

double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

double cross(glm::dvec2 a, glm::dvec2 b) {
  return a.x * b.y - a.y * b.x;
}

// Triangles of a proxy_vertices region, bucketed on a uniform grid over their
// bounding box grown by the soft edge, so each sample tests only the
// triangles near it.
class TriangleBuckets {
 public:
  TriangleBuckets(std::vector<std::array<glm::dvec2, 3>> triangles, double reach)
      : triangles_(std::move(triangles)) {
    lo_ = glm::dvec2(std::numeric_limits<double>::max());
    hi_ = glm::dvec2(-std::numeric_limits<double>::max());
    for (const auto& t : triangles_)
      for (const auto& p : t) {
        lo_ = glm::min(lo_, p - reach);
        hi_ = glm::max(hi_, p + reach);
      }
    extent_ = glm::max(hi_ - lo_, glm::dvec2(1e-12));
    buckets_.resize(std::size_t(kSide) * kSide);
    for (uint32_t i = 0; i < triangles_.size(); ++i) {
      glm::dvec2 tlo = triangles_[i][0], thi = triangles_[i][0];
      for (const auto& p : triangles_[i]) {
        tlo = glm::min(tlo, p);
        thi = glm::max(thi, p);
      }
      const auto [x0, y0] = cell(tlo - reach);
      const auto [x1, y1] = cell(thi + reach);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) buckets_[std::size_t(y) * kSide + x].push_back(i);
    }
  }

  // Distance to the union of the triangles, or +inf when none is within reach.
  double distance(glm::dvec2 p) const {
    if (p.x < lo_.x || p.y < lo_.y || p.x > hi_.x || p.y > hi_.y)
      return std::numeric_limits<double>::infinity();
    const auto [x, y] = cell(p);
    double best = std::numeric_limits<double>::infinity();
    for (uint32_t i : buckets_[std::size_t(y) * kSide + x]) {
      const auto& t = triangles_[i];
      best = std::min(best, distance_to_triangle(p, t[0], t[1], t[2]));
      if (best == 0) break;
    }
    return best;
  }

 private:
  static constexpr int kSide = 64;
  std::pair<int, int> cell(glm::dvec2 p) const {
    const glm::dvec2 f = (p - lo_) / extent_ * double(kSide);
    return {std::clamp(int(std::floor(f.x)), 0, kSide - 1), std::clamp(int(std::floor(f.y)), 0, kSide - 1)};
  }
  std::vector<std::array<glm::dvec2, 3>> triangles_;
  std::vector<std::vector<uint32_t>> buckets_;
  glm::dvec2 lo_, hi_, extent_;
};

}  // namespace

double distance_to_disc(glm::dvec2 p, glm::dvec2 center, double radius) {
  return std::max(0.0, glm::length(p - center) - radius);
}

double distance_to_polygon(glm::dvec2 p, std::span<const glm::dvec2> polygon) {
  // Even-odd inside test, then the distance to the nearest edge.
  bool inside = false;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const glm::dvec2 a = polygon[j], b = polygon[i];
    if ((b.y > p.y) != (a.y > p.y) && p.x < (a.x - b.x) * (p.y - b.y) / (a.y - b.y) + b.x) inside = !inside;
    best = std::min(best, distance_to_segment(p, a, b));
  }
  return inside ? 0.0 : best;
}

double distance_to_triangle(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double d1 = cross(b - a, p - a), d2 = cross(c - b, p - b), d3 = cross(a - c, p - c);
  const bool has_negative = d1 < 0 || d2 < 0 || d3 < 0;
  const bool has_positive = d1 > 0 || d2 > 0 || d3 > 0;
  if (!(has_negative && has_positive)) return 0.0;
  return std::min({distance_to_segment(p, a, b), distance_to_segment(p, b, c), distance_to_segment(p, c, a)});
}

double soft_edge_weight(double d, double w) {
  if (d <= 0) return 1.0;
  if (w <= 0 || d >= w) return 0.0;
  const double t = d / w;
  return 1.0 - t * t * (3.0 - 2.0 * t);
}

std::vector<float> region_mask(const Region& region, const RegionGeometry& geometry) {
  const std::size_t count = std::size_t(geometry.resolution) * geometry.resolution;
  if (geometry.sample_uv.size() != count)
    throw InputError("region mask: " + std::to_string(geometry.sample_uv.size()) + " sample uvs for a " +
                     std::to_string(geometry.resolution) + "x" + std::to_string(geometry.resolution) +
                     " grid");
  std::vector<float> mask(count, 0.0f);
  const double w = region.soft_edge;
  switch (region.shape) {
    case RegionShape::disc:
      for (std::size_t i = 0; i < count; ++i)
        mask[i] =
            float(soft_edge_weight(distance_to_disc(geometry.sample_uv[i], region.center, region.radius), w));
      break;
    case RegionShape::polygon:
      for (std::size_t i = 0; i < count; ++i)
        mask[i] = float(soft_edge_weight(distance_to_polygon(geometry.sample_uv[i], region.polygon), w));
      break;
    case RegionShape::proxy_vertices: {
      const std::string label = region.label.empty() ? std::string("region") : region.label;
      if (geometry.proxy_uv.empty() || geometry.proxy_triangles.empty())
        throw InputError(label + ": proxy_vertices needs the proxy (none was given)");
      std::vector<bool> chosen(geometry.proxy_uv.size(), false);
      for (uint32_t v : region.proxy_vertices) {
        if (v >= geometry.proxy_uv.size())
          throw InputError(label + ".proxy_vertices: index " + std::to_string(v) +
                           " is out of range (the proxy has " + std::to_string(geometry.proxy_uv.size()) +
                           " vertices)");
        chosen[v] = true;
      }
      std::vector<std::array<glm::dvec2, 3>> triangles;
      for (const glm::uvec3& t : geometry.proxy_triangles) {
        if (t.x >= chosen.size() || t.y >= chosen.size() || t.z >= chosen.size())
          throw InputError(label + ": proxy triangle index out of range");
        if (chosen[t.x] || chosen[t.y] || chosen[t.z])
          triangles.push_back({geometry.proxy_uv[t.x], geometry.proxy_uv[t.y], geometry.proxy_uv[t.z]});
      }
      if (triangles.empty()) break;  // vertices on no triangle: an empty region
      const TriangleBuckets buckets(std::move(triangles), w);
      for (std::size_t i = 0; i < count; ++i)
        mask[i] = float(soft_edge_weight(buckets.distance(geometry.sample_uv[i]), w));
      break;
    }
  }
  return mask;
}

std::size_t mask_pyramid_size(uint32_t resolution, uint32_t levels) {
  return mask_pyramid_offset(resolution, levels + 1);
}

std::size_t mask_pyramid_offset(uint32_t resolution, uint32_t level) {
  const std::size_t n = resolution, h = std::size_t(resolution) >> (level - 1);
  return (n * n - h * h) / 3;
}

std::vector<float> mask_pyramid(std::span<const float> sample_mask, uint32_t resolution, uint32_t levels) {
  if (sample_mask.size() != std::size_t(resolution) * resolution)
    throw InputError("mask pyramid: " + std::to_string(sample_mask.size()) + " mask values for a " +
                     std::to_string(resolution) + "x" + std::to_string(resolution) + " grid");
  std::vector<float> pyramid(mask_pyramid_size(resolution, levels));
  std::span<const float> finer = sample_mask;
  for (uint32_t l = 1; l <= levels; ++l) {
    const uint32_t side = resolution >> l, finer_side = side * 2;
    float* out = pyramid.data() + mask_pyramid_offset(resolution, l);
    for (uint32_t r = 0; r < side; ++r)
      for (uint32_t c = 0; c < side; ++c) {
        const std::size_t a = std::size_t(2 * r) * finer_side + 2 * c;
        out[std::size_t(r) * side + c] =
            0.25f * (finer[a] + finer[a + 1] + finer[a + finer_side] + finer[a + finer_side + 1]);
      }
    finer = std::span<const float>(out, std::size_t(side) * side);
  }
  return pyramid;
}

}  // namespace meshwave::synth
