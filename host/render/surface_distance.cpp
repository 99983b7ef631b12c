#include "host/render/surface_distance.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <numeric>
#include <string>

#include "host/common/errors.h"

namespace meshwave::render {

glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double denom = d1 - d3;
    return denom > 0.0 ? a + ab * (d1 / denom) : a;
  }
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double denom = d2 - d6;
    return denom > 0.0 ? a + ac * (d2 / denom) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double denom = (d4 - d3) + (d5 - d6);
    return denom > 0.0 ? b + (c - b) * ((d4 - d3) / denom) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (collinear) triangle: the nearest of its three edges.
    auto on_segment = [&](const glm::dvec3& s, const glm::dvec3& e) {
      const glm::dvec3 d = e - s;
      const double len2 = glm::dot(d, d);
      const double t = len2 > 0.0 ? std::clamp(glm::dot(p - s, d) / len2, 0.0, 1.0) : 0.0;
      return s + d * t;
    };
    glm::dvec3 best = on_segment(a, b);
    for (const glm::dvec3& q : {on_segment(b, c), on_segment(c, a)})
      if (glm::dot(q - p, q - p) < glm::dot(best - p, best - p)) best = q;
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + ab * v + ac * w;
}

namespace {

void check_surface(std::span<double> distances, std::span<const glm::dvec3> points, const Mesh& surface) {
  if (distances.size() != points.size())
    throw InputError("distances_to_surface: " + std::to_string(distances.size()) + " outputs for " +
                     std::to_string(points.size()) + " points");
  if (surface.triangles.empty()) throw InputError("distance to a mesh with no triangles");
  for (std::size_t v = 0; v < surface.positions.size(); ++v)
    if (!std::isfinite(surface.positions[v].x) || !std::isfinite(surface.positions[v].y) ||
        !std::isfinite(surface.positions[v].z))
      throw InputError("distance to a mesh whose vertex " + std::to_string(v) + " is not finite");
  for (std::size_t t = 0; t < surface.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (surface.triangles[t][k] >= surface.positions.size())
        throw InputError("triangle " + std::to_string(t) + " uses vertex " +
                         std::to_string(surface.triangles[t][k]) + " of " +
                         std::to_string(surface.positions.size()));
}

struct Box {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()};
  glm::dvec3 hi{-std::numeric_limits<double>::infinity()};
  void add(const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void add(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  double distance2(const glm::dvec3& p) const {
    const glm::dvec3 d = glm::max(glm::max(lo - p, p - hi), glm::dvec3(0.0));
    return glm::dot(d, d);
  }
};

struct Node {
  Box box;
  uint32_t first = 0, count = 0;  // leaf: triangles order[first, first + count)
  uint32_t left = 0, right = 0;   // inner: children
};

class Bvh {
 public:
  explicit Bvh(const Mesh& mesh) : mesh_(mesh) {
    const std::size_t n = mesh.triangles.size();
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0u);
    boxes_.resize(n);
    centroids_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      for (int k = 0; k < 3; ++k) boxes_[t].add(mesh.positions[mesh.triangles[t][k]]);
      centroids_[t] = (boxes_[t].lo + boxes_[t].hi) * 0.5;
    }
    nodes_.reserve(2 * n / kLeafSize + 2);
    build(0, static_cast<uint32_t>(n));
  }

  double distance(const glm::dvec3& p) const {
    double best2 = std::numeric_limits<double>::infinity();
    // Depth-first, nearer child first, pruned by the best distance so far.
    uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (node.box.distance2(p) >= best2) continue;
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i) {
          const glm::uvec3& tri = mesh_.triangles[order_[i]];
          const glm::dvec3 q = closest_point_on_triangle(p, mesh_.positions[tri[0]], mesh_.positions[tri[1]],
                                                         mesh_.positions[tri[2]]);
          best2 = std::min(best2, glm::dot(q - p, q - p));
        }
        continue;
      }
      const double dl = nodes_[node.left].box.distance2(p), dr = nodes_[node.right].box.distance2(p);
      const uint32_t near = dl <= dr ? node.left : node.right, far = dl <= dr ? node.right : node.left;
      if (top + 2 > 128) throw Error("surface distance: hierarchy deeper than 128");
      stack[top++] = far;
      stack[top++] = near;
    }
    return std::sqrt(best2);
  }

 private:
  static constexpr uint32_t kLeafSize = 4;

  uint32_t build(uint32_t first, uint32_t count) {
    const uint32_t index = static_cast<uint32_t>(nodes_.size());
    nodes_.push_back({});
    Box box, centroid_box;
    for (uint32_t i = first; i < first + count; ++i) {
      box.add(boxes_[order_[i]]);
      centroid_box.add(centroids_[order_[i]]);
    }
    nodes_[index].box = box;
    const glm::dvec3 extent = centroid_box.hi - centroid_box.lo;
    if (count <= kLeafSize || std::max({extent.x, extent.y, extent.z}) <= 0.0) {
      nodes_[index].first = first;
      nodes_[index].count = count;
      return index;
    }
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const uint32_t middle = first + count / 2;
    std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + first + count,
                     [&](uint32_t a, uint32_t b) { return centroids_[a][axis] < centroids_[b][axis]; });
    const uint32_t left = build(first, middle - first);
    const uint32_t right = build(middle, first + count - middle);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  const Mesh& mesh_;
  std::vector<uint32_t> order_;
  std::vector<Box> boxes_;
  std::vector<glm::dvec3> centroids_;
  std::vector<Node> nodes_;
};

}  // namespace

void distances_to_surface(std::span<double> distances, std::span<const glm::dvec3> points,
                          const Mesh& surface) {
  check_surface(distances, points, surface);
  const Bvh bvh(surface);
  for (std::size_t i = 0; i < points.size(); ++i) distances[i] = bvh.distance(points[i]);
}

void distances_to_surface_brute_force(std::span<double> distances, std::span<const glm::dvec3> points,
                                      const Mesh& surface) {
  check_surface(distances, points, surface);
  for (std::size_t i = 0; i < points.size(); ++i) {
    double best2 = std::numeric_limits<double>::infinity();
    for (const glm::uvec3& tri : surface.triangles) {
      const glm::dvec3 q = closest_point_on_triangle(points[i], surface.positions[tri[0]],
                                                     surface.positions[tri[1]], surface.positions[tri[2]]);
      best2 = std::min(best2, glm::dot(q - points[i], q - points[i]));
    }
    distances[i] = std::sqrt(best2);
  }
}

}  // namespace meshwave::render
