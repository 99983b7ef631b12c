#include "host/mesh/vertex_rotations.h"

#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

namespace meshwave {

namespace {

// The rotation about the unit `k` whose angle has cosine c and sine s.
glm::dmat3 rotation_cos_sin(const glm::dvec3& k, double c, double s) {
  const double t = 1 - c;
  // Column-major: column j is the image of the j-th basis vector.
  return glm::dmat3(t * k.x * k.x + c, t * k.x * k.y + s * k.z, t * k.x * k.z - s * k.y,  //
                    t * k.x * k.y - s * k.z, t * k.y * k.y + c, t * k.y * k.z + s * k.x,  //
                    t * k.x * k.z + s * k.y, t * k.y * k.z - s * k.x, t * k.z * k.z + c);
}

// The smallest rotation taking unit n0 to unit n1: with k = n0 x n1 and
// c = n0 . n1, R = I + [k]x + [k]x^2 / (1 + c), no trigonometry (the
// per-edit cost is per vertex).
glm::dmat3 aligning_rotation(const glm::dvec3& n0, const glm::dvec3& n1) {
  const glm::dvec3 k = glm::cross(n0, n1);
  const double c = glm::dot(n0, n1);
  if (c > -0.5) {
    const double f = 1 / (1 + c);
    return glm::dmat3(1 - f * (k.y * k.y + k.z * k.z), k.z + f * k.x * k.y, -k.y + f * k.x * k.z,  //
                      -k.z + f * k.x * k.y, 1 - f * (k.x * k.x + k.z * k.z), k.x + f * k.y * k.z,  //
                      k.y + f * k.x * k.z, -k.x + f * k.y * k.z, 1 - f * (k.x * k.x + k.y * k.y));
  }
  const double s = glm::length(k);
  if (s > 1e-12) return rotation_cos_sin(k / s, c, s);
  // Opposite normals: a half turn about any axis normal to n0.
  const glm::dvec3 other = std::abs(n0.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return rotation_cos_sin(glm::normalize(glm::cross(n0, other)), -1, 0);
}

}  // namespace

glm::dmat3 axis_rotation(const glm::dvec3& axis, double angle) {
  return rotation_cos_sin(axis, std::cos(angle), std::sin(angle));
}

void vertex_rotations(std::span<glm::dmat3> rotations, std::span<const glm::uvec3> triangles,
                      std::span<const glm::dvec3> before, std::span<const glm::dvec3> after) {
  assert(before.size() == after.size() && rotations.size() == before.size());
  const std::size_t count = before.size();
  std::vector<glm::dvec3> n0(count, glm::dvec3(0.0)), n1(count, glm::dvec3(0.0));
  for (const glm::uvec3& t : triangles) {
    const glm::dvec3 a0 = glm::cross(before[t.y] - before[t.x], before[t.z] - before[t.x]);
    const glm::dvec3 a1 = glm::cross(after[t.y] - after[t.x], after[t.z] - after[t.x]);
    for (int k = 0; k < 3; ++k) {
      n0[t[k]] += a0;
      n1[t[k]] += a1;
    }
  }
  std::vector<char> has_frame(count, 0);
  for (std::size_t v = 0; v < count; ++v) {
    const double l0 = glm::length(n0[v]), l1 = glm::length(n1[v]);
    if (l0 > 0 && l1 > 0 && std::isfinite(l0) && std::isfinite(l1)) {
      n0[v] /= l0;
      n1[v] /= l1;
      rotations[v] = aligning_rotation(n0[v], n1[v]);
      has_frame[v] = 1;
    } else {
      rotations[v] = glm::dmat3(1.0);
    }
  }
  // The twist: sums over each vertex's two edges in every triangle around it.
  std::vector<double> along(count, 0.0), across(count, 0.0);
  for (const glm::uvec3& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = t[k];
      if (!has_frame[v]) continue;
      const glm::dvec3& n = n1[v];
      for (const uint32_t w : {t[(k + 1) % 3], t[(k + 2) % 3]}) {
        const glm::dvec3 b = rotations[v] * (before[w] - before[v]), a = after[w] - after[v];
        along[v] += glm::dot(b, a) - glm::dot(b, n) * glm::dot(a, n);
        across[v] += glm::dot(n, glm::cross(b, a));
      }
    }
  for (std::size_t v = 0; v < count; ++v) {
    const double r = std::hypot(along[v], across[v]);
    if (has_frame[v] && r > 0)
      rotations[v] = rotation_cos_sin(n1[v], along[v] / r, across[v] / r) * rotations[v];
  }
}

}  // namespace meshwave
