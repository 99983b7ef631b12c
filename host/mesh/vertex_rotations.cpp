#include "host/mesh/vertex_rotations.h"

#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

#include "host/common/parallel.h"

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

VertexTriangles vertex_triangles(std::span<const glm::uvec3> triangles, std::size_t vertex_count) {
  VertexTriangles around;
  around.offsets.assign(vertex_count + 1, 0);
  for (const glm::uvec3& t : triangles)
    for (int k = 0; k < 3; ++k) ++around.offsets[t[k] + 1];
  for (std::size_t v = 0; v < vertex_count; ++v) around.offsets[v + 1] += around.offsets[v];
  around.triangles.resize(around.offsets.back());
  std::vector<uint32_t> next(around.offsets.begin(), around.offsets.end() - 1);
  for (std::size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) around.triangles[next[triangles[f][k]]++] = static_cast<uint32_t>(f);
  return around;
}

void vertex_rotations(std::span<glm::dmat3> rotations, std::span<const glm::uvec3> triangles,
                      const VertexTriangles& around, std::span<const glm::dvec3> before,
                      std::span<const glm::dvec3> after) {
  assert(before.size() == after.size() && rotations.size() == before.size());
  assert(around.offsets.size() == before.size() + 1);
  parallel_for(
      before.size(),
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
          const uint32_t* first = around.triangles.data() + around.offsets[v];
          const uint32_t* last = around.triangles.data() + around.offsets[v + 1];
          glm::dvec3 n0(0.0), n1(0.0);
          for (const uint32_t* f = first; f != last; ++f) {
            const glm::uvec3& t = triangles[*f];
            n0 += glm::cross(before[t.y] - before[t.x], before[t.z] - before[t.x]);
            n1 += glm::cross(after[t.y] - after[t.x], after[t.z] - after[t.x]);
          }
          const double l0 = glm::length(n0), l1 = glm::length(n1);
          if (!(l0 > 0 && l1 > 0 && std::isfinite(l0) && std::isfinite(l1))) {
            rotations[v] = glm::dmat3(1.0);
            continue;
          }
          n0 /= l0;
          n1 /= l1;
          const glm::dmat3 align = aligning_rotation(n0, n1);
          // The twist: over the vertex's two edges in every triangle around it.
          double along = 0, across = 0;
          for (const uint32_t* f = first; f != last; ++f) {
            const glm::uvec3& t = triangles[*f];
            for (int k = 0; k < 3; ++k) {
              if (t[k] == v) continue;
              const glm::dvec3 b = align * (before[t[k]] - before[v]), a = after[t[k]] - after[v];
              along += glm::dot(b, a) - glm::dot(b, n1) * glm::dot(a, n1);
              across += glm::dot(n1, glm::cross(b, a));
            }
          }
          const double r = std::hypot(along, across);
          rotations[v] = r > 0 ? rotation_cos_sin(n1, along / r, across / r) * align : align;
        }
      },
      4096);
}

void vertex_rotations(std::span<glm::dmat3> rotations, std::span<const glm::uvec3> triangles,
                      std::span<const glm::dvec3> before, std::span<const glm::dvec3> after) {
  vertex_rotations(rotations, triangles, vertex_triangles(triangles, before.size()), before, after);
}

}  // namespace meshwave
