// The area density raster of the coarse levels' patch density
// (host/sampling/area_density.h) against exact values on surfaces where sigma
// is known, and the box resampling's conservation of the mean.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>

#include "host/common/errors.h"
#include "host/sampling/area_density.h"
#include "host/sampling/sample.h"
#include "host/sampling/surfaces.h"
#include "tests/support/test_support.h"

namespace meshwave::sampling {
namespace {

// A flat grid over [0,1]^2 with z = slope * x: sigma = sqrt(1 + slope^2) * scale^2
// everywhere, scale the normalization of prepare_surface (unit bounding-box diagonal).
SampledSurface tilted_plane(uint32_t side, double slope) {
  SampledSurface s;
  for (uint32_t y = 0; y < side; ++y)
    for (uint32_t x = 0; x < side; ++x) {
      const double u = double(x) / (side - 1), v = double(y) / (side - 1);
      s.uv.push_back({u, v});
      s.positions.push_back({u, v, slope * u});
    }
  for (uint32_t y = 0; y + 1 < side; ++y)
    for (uint32_t x = 0; x + 1 < side; ++x) {
      const uint32_t a = y * side + x;
      s.triangles.push_back({a, a + 1, a + side + 1});
      s.triangles.push_back({a, a + side + 1, a + side});
    }
  return s;
}

TEST(SamplingAreaDensity, TiltedPlaneHasItsConstantSigma) {
  const double slope = 0.75;
  const SurfaceData data = prepare_surface(tilted_plane(17, slope));
  const double diagonal = std::sqrt(2.0 + slope * slope);
  const double expected = std::sqrt(1.0 + slope * slope) / (diagonal * diagonal);
  const AreaDensityRaster raster = regular_grid_area_density(data.index, data.vertex_values, 33);
  ASSERT_EQ(raster.side, 32u);
  double worst = 0;
  std::size_t worst_at = 0;
  for (std::size_t k = 0; k < raster.sigma.size(); ++k) {
    const double e = std::abs(raster.sigma[k] / expected - 1.0);
    if (e > worst) {
      worst = e;
      worst_at = k;
    }
  }
  EXPECT_LT(worst, 1e-4) << "texel " << worst_at;
  const AreaDensityRaster coarse = resample_area_density(raster, 10);
  for (std::size_t k = 0; k < coarse.sigma.size(); ++k)
    ASSERT_NEAR(coarse.sigma[k] / expected, 1.0, 1e-4) << "texel " << k;
  EXPECT_NEAR(sample_area_density(coarse, {0.37f, 0.81f}) / expected, 1.0, 1e-4);
}

TEST(SamplingAreaDensity, ResamplingKeepsTheMeanAndInterpolatesBilinearly) {
  const uint32_t seed = test::seed(0);
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(0.5f, 2.0f);
  AreaDensityRaster raster;
  raster.side = 37;
  raster.sigma.resize(37 * 37);
  double mean = 0;
  for (float& x : raster.sigma) mean += (x = value(rng));
  mean /= raster.sigma.size();
  for (uint32_t side : {5u, 16u, 37u, 80u}) {
    const AreaDensityRaster out = resample_area_density(raster, side);
    double out_mean = 0;
    for (float x : out.sigma) out_mean += x;
    out_mean /= out.sigma.size();
    EXPECT_NEAR(out_mean, mean, 1e-5 * mean) << "side " << side;
  }
  // Between the centres of texels (3, 4) and (4, 4): linear in x.
  const float a = raster.sigma[4 * 37 + 3], b = raster.sigma[4 * 37 + 4];
  const glm::vec2 q((3.5f + 0.25f) / 37.0f, 4.5f / 37.0f);
  EXPECT_NEAR(sample_area_density(raster, q), 0.75f * a + 0.25f * b, 1e-5f);
  EXPECT_THROW(resample_area_density(raster, 0), InputError);
}

TEST(SamplingAreaDensity, BumpRaisesSigmaWhereTheSurfaceRises) {
  const SurfaceData data = prepare_surface(make_test_surface(TestSurface::bump, 41, 7, 0.0));
  const AreaDensityRaster raster = regular_grid_area_density(data.index, data.vertex_values, 64);
  float lo = 3e38f, hi = 0;
  for (float x : raster.sigma) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GT(lo, 0.0f);
  EXPECT_GT(hi, 2.0f * lo);  // the bump's flanks carry several times the flat area per uv area
}

}  // namespace
}  // namespace meshwave::sampling
