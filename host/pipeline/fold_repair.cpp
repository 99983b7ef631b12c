#include "host/pipeline/fold_repair.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "host/common/errors.h"

namespace meshwave::pipeline {

FoldRepairReport repair_folds(std::span<glm::dvec3> positions, std::span<const glm::dvec3> reference,
                              const Mesh& mesh, const VertexAdjacency& adjacency,
                              const FoldRepairOptions& options) {
  if (positions.size() != mesh.positions.size() || reference.size() != mesh.positions.size() ||
      adjacency.offsets.size() != mesh.positions.size() + 1)
    throw InputError("fold repair: " + std::to_string(positions.size()) + " positions for a mesh of " +
                     std::to_string(mesh.positions.size()) + " vertices");
  FoldRepairReport report;
  const double fold_cos = std::cos(options.fold_degrees * std::numbers::pi / 180.0);
  const std::size_t n = positions.size();
  std::vector<glm::dvec3> normal_before(mesh.triangles.size());
  auto face_normal = [](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    return glm::cross(b - a, c - a);
  };
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const glm::uvec3 t = mesh.triangles[f];
    normal_before[f] = face_normal(reference[t.x], reference[t.y], reference[t.z]);
  }
  auto folded = [&](std::size_t f) {
    const glm::uvec3 t = mesh.triangles[f];
    const glm::dvec3 n0 = normal_before[f];
    const double l0 = glm::length(n0);
    if (!(l0 > 0)) return false;
    const glm::dvec3 n1 = face_normal(positions[t.x], positions[t.y], positions[t.z]);
    const double l1 = glm::length(n1);
    return !(l1 > 0) || glm::dot(n0, n1) < fold_cos * l0 * l1;
  };
  std::vector<uint32_t> folded_faces;
  auto find_folded = [&] {
    folded_faces.clear();
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
      if (folded(f)) folded_faces.push_back(uint32_t(f));
  };
  find_folded();
  report.turned_before = folded_faces.size();
  report.turned_after = folded_faces.size();
  if (!options.enabled || folded_faces.empty()) return report;

  std::vector<glm::dvec3> displacement(n), next(n);
  for (std::size_t v = 0; v < n; ++v) displacement[v] = positions[v] - reference[v];
  std::vector<char> marked(n, 0), ever(n, 0);
  std::vector<uint32_t> active;
  for (int round = 0; round < options.max_rounds && !folded_faces.empty(); ++round) {
    active.clear();
    for (uint32_t f : folded_faces)
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = mesh.triangles[f][k];
        if (!marked[v]) marked[v] = 1, active.push_back(v);
      }
    // Grow the set by `ring` rings, and by one more every 20 rounds a fold survives.
    const int rings = options.ring + round / 20;
    for (int r = 0; r < rings; ++r) {
      const std::size_t end = active.size();
      for (std::size_t i = 0; i < end; ++i)
        for (uint32_t k = adjacency.offsets[active[i]]; k < adjacency.offsets[active[i] + 1]; ++k) {
          const uint32_t w = adjacency.neighbours[k];
          if (!marked[w]) marked[w] = 1, active.push_back(w);
        }
    }
    for (int sweep = 0; sweep < options.sweeps_per_round; ++sweep) {
      for (uint32_t v : active) {
        glm::dvec3 sum = displacement[v];
        const uint32_t begin = adjacency.offsets[v], end = adjacency.offsets[v + 1];
        for (uint32_t k = begin; k < end; ++k) sum += displacement[adjacency.neighbours[k]];
        next[v] = sum / double(end - begin + 1);
      }
      for (uint32_t v : active) {
        displacement[v] = next[v];
        positions[v] = reference[v] + displacement[v];
        ever[v] = 1;
      }
    }
    for (uint32_t v : active) marked[v] = 0;
    find_folded();
    report.rounds = round + 1;
  }
  report.turned_after = folded_faces.size();
  report.vertices_moved = uint64_t(std::count(ever.begin(), ever.end(), 1));
  return report;
}

}  // namespace meshwave::pipeline
