#include "host/pipeline/landmarks.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "host/common/errors.h"
#include "host/common/json_reader.h"

namespace meshwave::pipeline {
namespace {

double wendland(double r) {
  if (r >= 1.0) return 0.0;
  const double a = 1.0 - r;
  return a * a * a * a * (4.0 * r + 1.0);
}

// 0 on the square's border, 1 at least `radius` inside it, smooth between.
double border_taper(glm::dvec2 u, double radius) {
  const double d = std::min({u.x, u.y, 1.0 - u.x, 1.0 - u.y});
  const double t = std::clamp(d / radius, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

LandmarkWarpReport warp_to_landmarks(std::span<glm::dvec2> uv, const Mesh& mesh,
                                     std::span<const uint32_t> vertices, std::span<const glm::dvec2> targets,
                                     const LandmarkWarpOptions& options) {
  if (uv.size() != mesh.positions.size() || vertices.size() != targets.size())
    throw InputError("landmarks: " + std::to_string(vertices.size()) + " vertices for " +
                     std::to_string(targets.size()) + " targets");
  if (!(options.radius > 0 && options.radius <= 1))
    throw InputError("landmarks: the radius must be in (0, 1]");
  const std::size_t count = vertices.size();
  LandmarkWarpReport report;
  std::vector<glm::dvec2> at(count), offset(count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::string name = "landmark " + std::to_string(k);
    if (vertices[k] >= uv.size())
      throw InputError(name + ": base vertex " + std::to_string(vertices[k]) + " of " +
                       std::to_string(uv.size()));
    const glm::dvec2 t = targets[k];
    if (!(t.x > 0 && t.x < 1 && t.y > 0 && t.y < 1))
      throw InputError(
          name + ": its target uv (" + std::to_string(t.x) + ", " + std::to_string(t.y) +
          ") is not inside the square (landmarks are interior vertices; corners match with --corners)");
    for (std::size_t j = 0; j < k; ++j)
      if (vertices[j] == vertices[k])
        throw InputError(name + ": base vertex " + std::to_string(vertices[k]) + " is also landmark " +
                         std::to_string(j));
    at[k] = uv[vertices[k]];
    offset[k] = t - at[k];
    report.largest_offset = std::max(report.largest_offset, glm::length(offset[k]));
    if (border_taper(at[k], options.radius) < 1e-3)
      throw InputError(name + ": base vertex " + std::to_string(vertices[k]) +
                       " lies on (or within a hair of) the border, which the warp keeps in place");
  }
  if (count == 0) return report;
  Eigen::MatrixXd system(count, count);
  Eigen::MatrixXd rhs(count, 2);
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t k = 0; k < count; ++k)
      system(i, k) =
          border_taper(at[i], options.radius) * wendland(glm::length(at[i] - at[k]) / options.radius);
    rhs(i, 0) = offset[i].x;
    rhs(i, 1) = offset[i].y;
  }
  // Wendland kernels are positive definite; the taper scales rows by positive factors.
  const Eigen::MatrixXd c = system.partialPivLu().solve(rhs);
  if (!c.allFinite())
    throw InputError("landmarks: the warp's system is singular (landmarks too close together)");
  const std::vector<glm::dvec2> before(uv.begin(), uv.end());
  for (std::size_t v = 0; v < uv.size(); ++v) {
    const glm::dvec2 u = before[v];
    const double s = border_taper(u, options.radius);
    if (s == 0) continue;
    glm::dvec2 w(0.0);
    for (std::size_t k = 0; k < count; ++k) {
      const double phi = wendland(glm::length(u - at[k]) / options.radius);
      if (phi > 0) w += phi * glm::dvec2(c(k, 0), c(k, 1));
    }
    uv[v] = u + s * w;
  }
  for (std::size_t k = 0; k < count; ++k)
    report.largest_error = std::max(report.largest_error, glm::length(uv[vertices[k]] - targets[k]));
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec2 a = uv[t.x], b = uv[t.y], c3 = uv[t.z];
    const double area = (b.x - a.x) * (c3.y - a.y) - (b.y - a.y) * (c3.x - a.x);
    if (!(area > 0)) ++report.flipped;
  }
  if (report.flipped > 0) {
    std::copy(before.begin(), before.end(), uv.begin());
    throw InputError("landmarks: warping the base's parameterization onto the landmarks flips " +
                     std::to_string(report.flipped) + " triangles (largest landmark move " +
                     std::to_string(report.largest_offset) + " in uv); use landmarks that agree better");
  }
  return report;
}

std::vector<LandmarkPair> parse_landmarks_json(const std::string& text, const std::string& source) {
  nlohmann::json root = parse_json_document(text, source);
  if (!root.is_object() || !root.contains("pairs") || !root["pairs"].is_array())
    throw InputError(source + ": expected {\"pairs\": [[base_vertex, detail_vertex], ...]}");
  std::vector<LandmarkPair> pairs;
  for (std::size_t i = 0; i < root["pairs"].size(); ++i) {
    const auto& p = root["pairs"][i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number_unsigned() || !p[1].is_number_unsigned() ||
        p[0].get<uint64_t>() > 0xffffffffu || p[1].get<uint64_t>() > 0xffffffffu)
      throw InputError(source + ": pairs[" + std::to_string(i) +
                       "] is not [base_vertex, detail_vertex] (two vertex indices)");
    pairs.push_back({p[0].get<uint32_t>(), p[1].get<uint32_t>()});
  }
  return pairs;
}

}  // namespace meshwave::pipeline
