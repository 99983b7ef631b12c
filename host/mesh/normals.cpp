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

std::vector<glm::dvec3> angle_weighted_normals(const Mesh& mesh) {
  std::vector<glm::dvec3> sums(mesh.positions.size(), glm::dvec3(0.0));
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3 t = mesh.triangles[f];
    if (t.x >= sums.size() || t.y >= sums.size() || t.z >= sums.size())
      throw InputError("triangle " + std::to_string(f) + " references a vertex out of range");
    add_angle_weighted_contribution(mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z], sums[t.x],
                                    sums[t.y], sums[t.z]);
  }
  for (glm::dvec3& n : sums) {
    const double length = glm::length(n);
    n = length > 0.0 ? n / length : glm::dvec3(0.0, 0.0, 1.0);
  }
  return sums;
}

}  // namespace meshwave
