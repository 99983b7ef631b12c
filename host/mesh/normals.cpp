#include "host/mesh/normals.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "host/common/errors.h"

namespace meshwave {
namespace {

// Interior angle at p between p->q and p->r, robust near 0 and pi.
double angle_at(const glm::dvec3& p, const glm::dvec3& q, const glm::dvec3& r) {
  const glm::dvec3 u = q - p, v = r - p;
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

}  // namespace

void add_angle_weighted_contribution(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                                     glm::dvec3& sum_a, glm::dvec3& sum_b, glm::dvec3& sum_c) {
  const glm::dvec3 cross = glm::cross(b - a, c - a);
  const double length = glm::length(cross);
  if (!(length > 0.0)) return;  // zero-area triangles have no normal
  const glm::dvec3 unit = cross / length;
  sum_a += unit * angle_at(a, b, c);
  sum_b += unit * angle_at(b, c, a);
  sum_c += unit * angle_at(c, a, b);
}

bool angle_weighted_corner(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, int k,
                           glm::dvec3& contribution) {
  const glm::dvec3 cross = glm::cross(b - a, c - a);
  const double length = glm::length(cross);
  if (!(length > 0.0)) return false;
  const glm::dvec3 unit = cross / length;
  contribution = unit * (k == 0 ? angle_at(a, b, c) : k == 1 ? angle_at(b, c, a) : angle_at(c, a, b));
  return true;
}

std::vector<glm::dvec3> angle_weighted_normals(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3 t = mesh.triangles[f];
    if (t.x >= n || t.y >= n || t.z >= n)
      throw InputError("triangle " + std::to_string(f) + " references a vertex out of range");
  }
  const CornerLists lists =
      corner_lists(n, mesh.triangles.size(), [&](std::size_t f, int k) { return mesh.triangles[f][k]; });
  std::vector<glm::dvec3> sums(n, glm::dvec3(0.0));
  gather_angle_weighted_sums(sums, lists, [&](uint32_t f, glm::dvec3* p) {
    const glm::uvec3 t = mesh.triangles[f];
    p[0] = mesh.positions[t.x], p[1] = mesh.positions[t.y], p[2] = mesh.positions[t.z];
  });
  for (glm::dvec3& n : sums) {
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 0.0, 1.0);
  }
  return sums;
}

}  // namespace meshwave
