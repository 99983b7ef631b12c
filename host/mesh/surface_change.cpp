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
double roughness(const Mesh& mesh) {
  return roughness(mesh, vertex_adjacency(mesh));
}

namespace {

// The two energies of one state, over vertex normals computed once for both.
double roughness_with(const Mesh& mesh, const VertexAdjacency& adjacency,
                      std::span<const glm::dvec3> normals) {
  double energy = 0;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const uint32_t begin = adjacency.offsets[v], end = adjacency.offsets[v + 1];
    if (adjacency.on_boundary[v] || begin == end) continue;
    glm::dvec3 sum(0.0);
    for (uint32_t k = begin; k < end; ++k) sum += mesh.positions[adjacency.neighbours[k]];
    const double along = glm::dot(sum / double(end - begin) - mesh.positions[v], normals[v]);
    energy += along * along;
  }
  return energy;
}

double curvature_energy_with(const Mesh& mesh, const VertexAdjacency& adjacency,
                             std::span<const glm::dvec3> normals) {
  const std::size_t n = mesh.positions.size();
  std::vector<glm::dvec3> laplacian(n, glm::dvec3(0.0));
  std::vector<double> area(n, 0.0);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 p[3] = {mesh.positions[t.x], mesh.positions[t.y], mesh.positions[t.z]};
    const double doubled_area = glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
    if (!(doubled_area > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      // The corner k is opposite the edge (i, j): its cotangent weighs that edge.
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double cot = glm::dot(p[i] - p[k], p[j] - p[k]) / doubled_area;
      laplacian[t[i]] += 0.5 * cot * (p[j] - p[i]);
      laplacian[t[j]] += 0.5 * cot * (p[i] - p[j]);
      area[t[k]] += doubled_area / 6.0;
    }
  }
  double energy = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (adjacency.on_boundary[v] || !(area[v] > 0)) continue;
    const double along = glm::dot(laplacian[v], normals[v]);
    energy += along * along / area[v];
  }
  return energy;
}

}  // namespace

double roughness(const Mesh& mesh, const VertexAdjacency& adjacency) {
  return roughness_with(mesh, adjacency, angle_weighted_normals(mesh));
}

double curvature_energy(const Mesh& mesh, const VertexAdjacency& adjacency) {
  return curvature_energy_with(mesh, adjacency, angle_weighted_normals(mesh));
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
  double squares = 0;
  for (std::size_t v = 0; v < after.size(); ++v) {
    const double d = glm::length(after[v] - before.positions[v]);
    out.max_move = std::max(out.max_move, d);
    squares += d * d;
  }
  if (!after.empty()) out.rms_move = std::sqrt(squares / double(after.size()));
  if (!options.energies) return out;
  // One adjacency for both states: the connectivity is the same.
  const VertexAdjacency adjacency = vertex_adjacency(before);
  const Mesh moved{std::vector<glm::dvec3>(after.begin(), after.end()), before.triangles};
  const std::vector<glm::dvec3> normals_before = angle_weighted_normals(before),
                                normals_after = angle_weighted_normals(moved);
  out.roughness_before = roughness_with(before, adjacency, normals_before);
  out.roughness_after = roughness_with(moved, adjacency, normals_after);
  out.roughness_ratio = out.roughness_before > 0 ? out.roughness_after / out.roughness_before
                                                 : (out.roughness_after > 0 ? INFINITY : 1.0);
  out.curvature_energy_before = curvature_energy_with(before, adjacency, normals_before);
  out.curvature_energy_after = curvature_energy_with(moved, adjacency, normals_after);
  out.curvature_energy_ratio = out.curvature_energy_before > 0
                                   ? out.curvature_energy_after / out.curvature_energy_before
                                   : (out.curvature_energy_after > 0 ? INFINITY : 1.0);
  return out;
}

}  // namespace meshwave
