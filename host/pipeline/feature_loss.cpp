#include "host/pipeline/feature_loss.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "host/common/errors.h"
#include "host/pipeline/filter_source.h"
#include "host/synth/filter.h"

namespace meshwave::pipeline {
namespace {

// The unit eigenvector of the symmetric 3x3 matrix `a` for its smallest eigenvalue (Jacobi rotations).
glm::dvec3 smallest_axis(double a[3][3]) {
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::abs(a[p][q]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  int smallest = 0;
  for (int k = 1; k < 3; ++k)
    if (a[k][k] < a[smallest][smallest]) smallest = k;
  return glm::normalize(glm::dvec3(v[0][smallest], v[1][smallest], v[2][smallest]));
}

}  // namespace

FeatureLoss find_peak(const Mesh& mesh) {
  if (mesh.positions.empty()) throw InputError("feature loss: the mesh has no vertices");
  glm::dvec3 centroid(0.0);
  for (const glm::dvec3& p : mesh.positions) centroid += p;
  centroid /= double(mesh.positions.size());
  double covariance[3][3] = {};
  for (const glm::dvec3& p : mesh.positions) {
    const glm::dvec3 d = p - centroid;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) covariance[r][c] += d[r] * d[c];
  }
  FeatureLoss loss;
  loss.centroid = centroid;
  loss.normal = smallest_axis(covariance);
  double best = -1;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const double h = glm::dot(mesh.positions[i] - centroid, loss.normal);
    if (std::abs(h) > best) {
      best = std::abs(h);
      loss.peak_vertex = uint32_t(i);
      loss.height_before = h;
    }
  }
  if (loss.height_before < 0) {
    loss.normal = -loss.normal;
    loss.height_before = -loss.height_before;
  }
  loss.height_after = loss.height_before;
  return loss;
}

FeatureLoss feature_loss(const Mesh& mesh, const FeatureLossOptions& options) {
  FeatureLoss loss = find_peak(mesh);
  EditSession session(mesh, options.session);
  const synth::Filter filter = load_filter(options.filter);
  const std::vector<glm::dvec3> filtered = session.edit(session.proxy().mesh.positions, filter);
  loss.height_after = glm::dot(filtered.at(loss.peak_vertex) - loss.centroid, loss.normal);
  loss.lost = loss.height_before > 0 ? 1 - loss.height_after / loss.height_before : 0.0;
  return loss;
}

}  // namespace meshwave::pipeline
