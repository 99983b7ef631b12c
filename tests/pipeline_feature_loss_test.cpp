// The paper's claim for adaptive sampling, measured (host/pipeline/feature_loss.h): a
// low-pass filter flattens a tall bump that the parameterization squeezes into a small uv
// region far less under adaptive sampling than under regular sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "host/generate/generate.h"
#include "host/pipeline/feature_loss.h"
#include "tests/support/test_support.h"

namespace meshwave::pipeline {
namespace {

// A flat square sheet with a tall, narrow Gaussian bump near one corner (the analytic base
// is the plane z = 0, the feature's height is known).
Mesh bump_sheet(uint32_t n, double height, double width) {
  Mesh mesh = generate::square_grid(n);
  for (glm::dvec3& p : mesh.positions) {
    const double dx = p.x - 0.75, dy = p.y - 0.75;
    p.z = height * std::exp(-(dx * dx + dy * dy) / (2 * width * width));
  }
  return mesh;
}

TEST(FeatureLoss, FindsThePeakOfAKnownBump) {
  const Mesh mesh = bump_sheet(41, 0.3, 0.06);
  const FeatureLoss peak = find_peak(mesh);
  const glm::dvec3 top = mesh.positions[peak.peak_vertex];
  EXPECT_NEAR(top.x, 0.75, 0.026);
  EXPECT_NEAR(top.y, 0.75, 0.026);
  EXPECT_NEAR(std::abs(peak.normal.z), 1.0, 0.05);
  EXPECT_GT(peak.height_before, 0.2);
}

TEST(FeatureLoss, AdaptiveSamplingKeepsWhatRegularSamplingLoses) {
  const Mesh mesh = bump_sheet(97, 0.3, 0.05);
  std::map<sampling::SamplingMode, double> lost;
  for (sampling::SamplingMode mode : {sampling::SamplingMode::regular, sampling::SamplingMode::adaptive}) {
    FeatureLossOptions options;
    options.session.backend = Backend::cpu;
    options.session.sampling.mode = mode;
    options.session.sampling.resolution = 128;
    const FeatureLoss loss = feature_loss(mesh, options);
    lost[mode] = loss.lost;
    std::printf("%-9s smooth-details=3 at N = 128: peak %.4f -> %.4f, %.1f %% lost\n",
                sampling::to_string(mode), loss.height_before, loss.height_after, 100 * loss.lost);
  }
  EXPECT_GT(lost[sampling::SamplingMode::regular], 0.05);
  EXPECT_LT(lost[sampling::SamplingMode::adaptive], 0.5 * lost[sampling::SamplingMode::regular]);
}

}  // namespace
}  // namespace meshwave::pipeline
