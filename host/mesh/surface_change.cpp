#include "host/mesh/surface_change.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/mesh/normals.h"

namespace meshwave {
namespace {

// Vertices on a boundary edge (an edge used by one triangle).
std::vector<char> boundary_vertices(const Mesh& mesh) {
  std::vector<std::pair<uint64_t, int>> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), 1});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<char> on_boundary(mesh.positions.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) {
      on_boundary[edges[i].first >> 32] = 1;
      on_boundary[edges[i].first & 0xffffffffu] = 1;
    }
    i = j;
  }
  return on_boundary;
}

}  // namespace

double roughness(const Mesh& mesh) {
  const std::size_t n = mesh.positions.size();
  std::vector<glm::dvec3> sum(n, glm::dvec3(0.0));
  std::vector<uint32_t> count(n, 0);
  // Each undirected edge once: the uniform Laplacian over distinct neighbours.
  std::vector<uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.push_back((uint64_t(std::min(a, b)) << 32) | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (uint64_t e : edges) {
    const uint32_t a = uint32_t(e >> 32), b = uint32_t(e & 0xffffffffu);
    sum[a] += mesh.positions[b];
    sum[b] += mesh.positions[a];
    ++count[a];
    ++count[b];
  }
  const std::vector<char> on_boundary = boundary_vertices(mesh);
  const std::vector<glm::dvec3> normals = angle_weighted_normals(mesh);
  double energy = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (on_boundary[v] || count[v] == 0) continue;
    const glm::dvec3 laplacian = sum[v] / double(count[v]) - mesh.positions[v];
    const double along = glm::dot(laplacian, normals[v]);
    energy += along * along;
  }
  return energy;
}

SurfaceChange measure_surface_change(const Mesh& before, std::span<const glm::dvec3> after,
                                     const SurfaceChangeOptions& options) {
  if (after.size() != before.positions.size())
    throw InputError("surface change: " + std::to_string(after.size()) + " positions after for " +
                     std::to_string(before.positions.size()) + " vertices before");
  SurfaceChange out;
  const double folded_cos = std::cos(options.folded_degrees * std::numbers::pi / 180.0);
  const double turned_cos = std::cos(options.turned_degrees * std::numbers::pi / 180.0);
  for (const glm::uvec3& t : before.triangles) {
    const glm::dvec3 n0 = glm::cross(before.positions[t.y] - before.positions[t.x],
                                     before.positions[t.z] - before.positions[t.x]);
    const double l0 = glm::length(n0);
    if (!(l0 > 0)) continue;
    ++out.faces;
    const glm::dvec3 n1 = glm::cross(after[t.y] - after[t.x], after[t.z] - after[t.x]);
    const double l1 = glm::length(n1);
    const double cosine = l1 > 0 ? glm::dot(n0, n1) / (l0 * l1) : -1.0;
    if (cosine < folded_cos) ++out.folded;
    if (cosine < turned_cos) ++out.turned;
  }
  if (out.faces > 0) {
    out.folded_share = double(out.folded) / double(out.faces);
    out.turned_share = double(out.turned) / double(out.faces);
  }
  Mesh moved{std::vector<glm::dvec3>(after.begin(), after.end()), before.triangles};
  out.roughness_before = roughness(before);
  out.roughness_after = roughness(moved);
  out.roughness_ratio = out.roughness_before > 0 ? out.roughness_after / out.roughness_before
                                                 : (out.roughness_after > 0 ? INFINITY : 1.0);
  double squares = 0;
  for (std::size_t v = 0; v < after.size(); ++v) {
    const double d = glm::length(after[v] - before.positions[v]);
    out.max_move = std::max(out.max_move, d);
    squares += d * d;
  }
  if (!after.empty()) out.rms_move = std::sqrt(squares / double(after.size()));
  return out;
}

}  // namespace meshwave
