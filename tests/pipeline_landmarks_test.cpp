// Landmark pairs warp BASE's map onto DETAIL's (host/pipeline/landmarks.h):
// exact at the landmarks, the border untouched, flips refused; a transfer
// with a landmark puts DETAIL's feature where the landmark says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <vector>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/pipeline/landmarks.h"
#include "host/pipeline/transfer.h"

namespace meshwave {
namespace {

std::vector<glm::dvec2> identity_uv(const Mesh& m) {
  std::vector<glm::dvec2> uv;
  for (const auto& p : m.positions) uv.push_back(glm::dvec2(p));
  return uv;
}

uint32_t nearest(const Mesh& m, glm::dvec2 at) {
  uint32_t best = 0;
  for (uint32_t v = 1; v < m.positions.size(); ++v)
    if (glm::length(glm::dvec2(m.positions[v]) - at) < glm::length(glm::dvec2(m.positions[best]) - at))
      best = v;
  return best;
}

TEST(Landmarks, WarpIsExactAtTheLandmarksAndKeepsTheBorder) {
  const Mesh m = generate::square_grid(33);
  std::vector<glm::dvec2> uv = identity_uv(m);
  const std::vector<uint32_t> vertices = {nearest(m, {0.4, 0.4}), nearest(m, {0.6, 0.55}),
                                          nearest(m, {0.5, 0.7})};
  const std::vector<glm::dvec2> targets = {{0.43, 0.38}, {0.58, 0.57}, {0.5, 0.66}};
  const std::vector<glm::dvec2> before = uv;
  const auto report = pipeline::warp_to_landmarks(uv, m, vertices, targets);
  EXPECT_LT(report.largest_error, 1e-12);
  EXPECT_GT(report.largest_offset, 0.03);
  EXPECT_EQ(report.flipped, 0);
  for (std::size_t k = 0; k < vertices.size(); ++k)
    EXPECT_LT(glm::length(uv[vertices[k]] - targets[k]), 1e-12);
  for (std::size_t v = 0; v < uv.size(); ++v) {
    const glm::dvec2 u = before[v];
    if (u.x == 0 || u.y == 0 || u.x == 1 || u.y == 1) {
      ASSERT_EQ(uv[v], before[v]) << "border vertex " << v;
    }
  }
}

TEST(Landmarks, BadLandmarksAreRefusedWithTheirIndex) {
  const Mesh m = generate::square_grid(33);
  std::vector<glm::dvec2> uv = identity_uv(m);
  const uint32_t centre = nearest(m, {0.5, 0.5}), other = nearest(m, {0.55, 0.5});
  auto message = [&](std::vector<uint32_t> vertices, std::vector<glm::dvec2> targets) {
    try {
      pipeline::warp_to_landmarks(uv, m, vertices, targets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // Two landmarks that swap places: the warp must fold the map.
  EXPECT_NE(message({centre, other}, {{0.56, 0.5}, {0.49, 0.5}}).find("flips"), std::string::npos);
  EXPECT_EQ(uv, identity_uv(m)) << "a refused warp leaves the map as it was";
  EXPECT_NE(message({centre, centre}, {{0.5, 0.5}, {0.5, 0.5}}).find("landmark 1"), std::string::npos);
  EXPECT_NE(message({nearest(m, {0.0, 0.5})}, {{0.1, 0.5}}).find("border"), std::string::npos);
  EXPECT_NE(message({centre}, {{1.2, 0.5}}).find("not inside the square"), std::string::npos);
  EXPECT_NE(message({100000}, {{0.5, 0.5}}).find("landmark 0"), std::string::npos);
  EXPECT_EQ(pipeline::parse_landmarks_json(R"({"pairs": [[1, 2], [3, 4]]})", "l.json").size(), 2u);
  EXPECT_THROW(pipeline::parse_landmarks_json(R"({"pairs": [[1]]})", "l.json"), InputError);
  EXPECT_THROW(pipeline::parse_landmarks_json(R"([1, 2])", "l.json"), InputError);
  EXPECT_THROW(pipeline::parse_landmarks_json("{", "l.json"), InputError);
  // The edits and filter parsers' fuzz finding, in the third parser of user JSON: a number
  // too large for a double is an InputError, not nlohmann's out_of_range.
  EXPECT_THROW(pipeline::parse_landmarks_json(R"({"pairs": [[1e999, 2]]})", "l.json"), InputError);
}

// DETAIL carries a narrow bump at (0.6, 0.5); a landmark pairing BASE's
// centre with the bump's vertex moves the transferred bump's peak there.
TEST(Landmarks, ATransferFollowsTheLandmark) {
  const Mesh base = generate::square_grid(97);
  Mesh detail = generate::square_grid(129);
  const double sigma = 0.012;
  for (auto& p : detail.positions) {
    const glm::dvec2 d = glm::dvec2(p) - glm::dvec2(0.6, 0.5);
    p.z += 0.01 * std::exp(-glm::dot(d, d) / (2 * sigma * sigma));
  }
  pipeline::TransferOptions options;
  options.sampling.mode = sampling::SamplingMode::regular;
  options.sampling.resolution = 128;
  options.detail_levels = 3;
  options.match_scale = false;
  options.backend = Backend::cpu;
  auto peak = [&](const pipeline::TransferResult& r) {
    std::size_t best = 0;
    for (std::size_t v = 0; v < base.positions.size(); ++v)
      if (r.positions[v].z - base.positions[v].z > r.positions[best].z - base.positions[best].z) best = v;
    return glm::dvec2(base.positions[best]);
  };
  const glm::dvec2 plain = peak(pipeline::transfer_details(base, detail, options));
  options.landmarks = {{nearest(base, {0.5, 0.5}), nearest(detail, {0.6, 0.5})}};
  const auto warped = pipeline::transfer_details(base, detail, options);
  const glm::dvec2 moved = peak(warped);
  std::printf("bump peak without a landmark (%.3f, %.3f), with (%.3f, %.3f)\n", plain.x, plain.y, moved.x,
              moved.y);
  const double spacing = 1.0 / 96;
  EXPECT_LE(glm::length(plain - glm::dvec2(0.6, 0.5)), 1.5 * spacing);
  EXPECT_LE(glm::length(moved - glm::dvec2(0.5, 0.5)), 1.5 * spacing);
  EXPECT_EQ(warped.landmarks.flipped, 0);
  EXPECT_LT(warped.landmarks.largest_error, 1e-12);
  EXPECT_EQ(warped.base_param.flipped, 0);
}

}  // namespace
}  // namespace meshwave
