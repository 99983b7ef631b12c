// The paper's claim for adaptive sampling, measured (§3: the filter acts the same
// everywhere on the surface; DESIGN.md §4 "What it buys"): how much of a surface's most
// prominent feature a low-pass filter removes under a given sampling.
//
// The feature is M's peak: the vertex farthest from M's least-squares plane (the plane
// through the centroid normal to the smallest principal axis), its height measured along
// that normal. The filter (a smoothing preset, smooth-details=3 by default) runs through the
// edit session as `meshwave filter` runs it, and the loss is 1 - height after / height
// before at the same vertex. Regular sampling gives a feature that the parameterization
// squeezes into a small uv region few samples, so the low-pass flattens it; samples
// uniform on the surface keep it (DESIGN.md's prototype: 23 % lost regular, 3 % adaptive).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>

#include "host/mesh/mesh.h"
#include "host/pipeline/session.h"

namespace meshwave::pipeline {

struct FeatureLossOptions {
  // The low-pass: a filter preset or JSON file (pipeline::load_filter, host/pipeline/filter_source.h).
  std::string filter = "smooth-details=3";
  // The session the filter runs in (sampling mode and N, backend, wavelet, ...).
  SessionOptions session{};
};

struct FeatureLoss {
  uint32_t peak_vertex = 0;          // M's vertex farthest from its least-squares plane
  glm::dvec3 centroid{0.0};          // the plane's point: M's vertex centroid
  glm::dvec3 normal{0.0, 0.0, 1.0};  // the plane's unit normal (pointing to the peak)
  double height_before = 0;          // the peak's height above the plane
  double height_after = 0;           // the same vertex's height after the filter
  double lost = 0;                   // 1 - height_after / height_before
};

// M's peak and its plane (no filter): height_after = height_before, lost = 0.
FeatureLoss find_peak(const Mesh& mesh);

// The filter's loss of M's peak. Throws what EditSession throws (a mesh that is not a disc, ...).
FeatureLoss feature_loss(const Mesh& mesh, const FeatureLossOptions& options);

}  // namespace meshwave::pipeline
