// The coefficient layout the synthesizer reads (Mallat, as host/wavelet/dwt.h
// documents it), region masks over the uv square and their pyramids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <vector>

#include "host/common/errors.h"
#include "host/synth/region_mask.h"
#include "host/synth/spectrum_layout.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using synth::Subband;

// The band rectangles written out independently of SpectrumLayout::site.
TEST(SynthLayout, SiteMatchesTheMallatRectangles) {
  for (uint32_t n : {8u, 32u, 64u}) {
    for (uint32_t levels = 1; (n >> levels) >= 1 && levels <= 5; ++levels) {
      const auto layout = synth::SpectrumLayout::planar(n, levels);
      std::vector<int> hits(n * n, 0);
      auto mark = [&](uint32_t level, Subband band, uint32_t x0, uint32_t y0, uint32_t side) {
        for (uint32_t r = 0; r < side; ++r)
          for (uint32_t c = 0; c < side; ++c) {
            const auto s = layout.site(y0 + r, x0 + c);
            ASSERT_EQ(s.level, level) << "N " << n << " row " << y0 + r << " col " << x0 + c;
            ASSERT_EQ(s.band, band) << "N " << n << " row " << y0 + r << " col " << x0 + c;
            ASSERT_EQ(s.band_row, r);
            ASSERT_EQ(s.band_column, c);
            ++hits[(y0 + r) * n + x0 + c];
          }
      };
      for (uint32_t l = 1; l <= levels; ++l) {
        const uint32_t h = n >> l;
        mark(l, Subband::HL, h, 0, h);
        mark(l, Subband::LH, 0, h, h);
        mark(l, Subband::HH, h, h, h);
      }
      mark(levels, Subband::LL, 0, 0, n >> levels);
      for (int h : hits) ASSERT_EQ(h, 1);  // the bands tile the array
    }
  }
}

TEST(SynthLayout, StridesAndValidation) {
  const auto planar = synth::SpectrumLayout::planar(16, 2);
  EXPECT_EQ(planar.index(2, 3, 5), 2u * 256 + 3 * 16 + 5);
  EXPECT_NO_THROW(planar.validate());
  const auto vec4 = synth::SpectrumLayout::interleaved(16, 2, 4);
  EXPECT_EQ(vec4.index(1, 3, 5), 3u * 64 + 5 * 4 + 1);
  EXPECT_EQ(vec4.element_count, 16u * 16 * 4);
  EXPECT_NO_THROW(vec4.validate());
  EXPECT_THROW(synth::SpectrumLayout::planar(12, 2).validate(), InputError);
  EXPECT_THROW(synth::SpectrumLayout::planar(16, 5).validate(), InputError);
  EXPECT_THROW(synth::SpectrumLayout::planar(16, 0).validate(), InputError);
  auto overlapping = synth::SpectrumLayout::interleaved(16, 2, 2);  // 3 channels in 2 lanes
  EXPECT_THROW(overlapping.validate(), InputError);
  auto short_storage = planar;
  short_storage.element_count -= 1;
  EXPECT_THROW(short_storage.validate(), InputError);
}

TEST(SynthMask, Distances) {
  EXPECT_DOUBLE_EQ(synth::distance_to_disc({0.5, 0.5}, {0.5, 0.5}, 0.1), 0.0);
  EXPECT_NEAR(synth::distance_to_disc({0.8, 0.5}, {0.5, 0.5}, 0.1), 0.2, 1e-15);
  const std::vector<glm::dvec2> square{{0.2, 0.2}, {0.4, 0.2}, {0.4, 0.4}, {0.2, 0.4}};
  EXPECT_EQ(synth::distance_to_polygon({0.3, 0.3}, square), 0.0);
  EXPECT_NEAR(synth::distance_to_polygon({0.5, 0.3}, square), 0.1, 1e-15);
  EXPECT_NEAR(synth::distance_to_polygon({0.5, 0.5}, square), std::sqrt(0.02), 1e-15);
  // A non-convex polygon (an L): the notch is outside.
  const std::vector<glm::dvec2> ell{{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}};
  EXPECT_EQ(synth::distance_to_polygon({0.25, 0.75}, ell), 0.0);
  EXPECT_NEAR(synth::distance_to_polygon({0.75, 0.75}, ell), 0.25, 1e-15);
  // Either orientation of a triangle.
  EXPECT_EQ(synth::distance_to_triangle({0.2, 0.2}, {0, 0}, {1, 0}, {0, 1}), 0.0);
  EXPECT_EQ(synth::distance_to_triangle({0.2, 0.2}, {0, 0}, {0, 1}, {1, 0}), 0.0);
  EXPECT_NEAR(synth::distance_to_triangle({1, 1}, {0, 0}, {1, 0}, {0, 1}), std::sqrt(0.5), 1e-15);
}

TEST(SynthMask, SoftEdgeIsASmoothstepOutsideTheShape) {
  EXPECT_EQ(synth::soft_edge_weight(0.0, 0.1), 1.0);
  EXPECT_EQ(synth::soft_edge_weight(0.1, 0.1), 0.0);
  EXPECT_DOUBLE_EQ(synth::soft_edge_weight(0.05, 0.1), 0.5);
  EXPECT_EQ(synth::soft_edge_weight(1e-9, 0.0), 0.0);  // hard edge
  double previous = 1.0;
  for (int i = 1; i <= 100; ++i) {
    const double w = synth::soft_edge_weight(i * 0.001, 0.1);
    EXPECT_LE(w, previous);
    previous = w;
  }
}

std::vector<glm::dvec2> jittered_grid(uint32_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<glm::dvec2> uv(n * n);
  for (uint32_t i = 0; i < n; ++i)
    for (uint32_t j = 0; j < n; ++j)
      uv[i * n + j] = {(j + 0.5 + jitter(rng)) / n, (i + 0.5 + jitter(rng)) / n};  // u along a row
  return uv;
}

TEST(SynthMask, DiscMaskFollowsTheSampleUvs) {
  const uint32_t n = 32;
  const auto uv = jittered_grid(n, test::seed(11));
  synth::Region disc;
  disc.center = {0.25, 0.75};
  disc.radius = 0.1;
  disc.soft_edge = 0.05;
  const auto mask = synth::region_mask(disc, {n, uv, {}, {}});
  ASSERT_EQ(mask.size(), n * n);
  for (uint32_t i = 0; i < n * n; ++i) {
    const double d = glm::length(uv[i] - disc.center);
    const double expected = d <= 0.1 ? 1.0 : synth::soft_edge_weight(d - 0.1, 0.05);
    ASSERT_NEAR(mask[i], expected, 1e-6) << "sample " << i;
  }
  // Row i = v: the disc at v = 0.75 lights rows near 24, not near 8.
  EXPECT_EQ(mask[24 * n + 8], 1.0f);
  EXPECT_EQ(mask[8 * n + 8], 0.0f);
}

TEST(SynthMask, ProxyVertexRegionIsTheUnionOfIncidentTriangles) {
  // Proxy: the unit square as 2x2 cells, 8 triangles, vertex 4 in the middle.
  std::vector<glm::dvec2> proxy_uv;
  for (int y = 0; y <= 2; ++y)
    for (int x = 0; x <= 2; ++x) proxy_uv.push_back({x * 0.5, y * 0.5});
  std::vector<glm::uvec3> triangles;
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 2; ++x) {
      const uint32_t a = y * 3 + x, b = a + 1, c = a + 3, d = a + 4;
      triangles.push_back({a, b, d});
      triangles.push_back({a, d, c});
    }
  const uint32_t n = 16;
  const auto uv = jittered_grid(n, test::seed(5));
  synth::Region region;
  region.shape = synth::RegionShape::proxy_vertices;
  region.proxy_vertices = {0};  // corner (0,0): triangles {0,1,4} and {0,4,3}: the cell [0,.5]^2
  region.soft_edge = 0.0;
  const auto mask = synth::region_mask(region, {n, uv, proxy_uv, triangles});
  for (uint32_t i = 0; i < n * n; ++i) {
    const bool inside = uv[i].x <= 0.5 && uv[i].y <= 0.5;
    ASSERT_EQ(mask[i], inside ? 1.0f : 0.0f) << "sample " << i << " uv " << uv[i].x << "," << uv[i].y;
  }
  // The middle vertex touches 6 of the 8 triangles: all but the corner
  // triangles (0.5,0)-(1,0)-(1,0.5) and (0,0.5)-(0.5,1)-(0,1).
  region.proxy_vertices = {4};
  const auto middle = synth::region_mask(region, {n, uv, proxy_uv, triangles});
  for (uint32_t i = 0; i < n * n; ++i) {
    const bool inside = !(uv[i].y < uv[i].x - 0.5 || uv[i].y > uv[i].x + 0.5);
    ASSERT_EQ(middle[i], inside ? 1.0f : 0.0f) << "sample " << i << " uv " << uv[i].x << "," << uv[i].y;
  }
  // A soft edge reaches past the union by its width, and no further.
  region.soft_edge = 0.1;
  const auto soft = synth::region_mask(region, {n, uv, proxy_uv, triangles});
  for (uint32_t i = 0; i < n * n; ++i) {
    const double outside = std::max(uv[i].x - 0.5 - uv[i].y, uv[i].y - uv[i].x - 0.5) / std::sqrt(2.0);
    ASSERT_NEAR(soft[i], synth::soft_edge_weight(std::max(0.0, outside), 0.1), 1e-6) << "sample " << i;
  }
  region.soft_edge = 0.0;
  region.proxy_vertices = {9};
  try {
    synth::region_mask(region, {n, uv, proxy_uv, triangles});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("index 9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(synth::region_mask(region, {n, uv, {}, {}}), InputError);
  EXPECT_THROW(synth::region_mask(region, {n + 1, uv, proxy_uv, triangles}), InputError);
}

TEST(SynthMask, PyramidIsTheBlockMeanAtEachLevel) {
  const uint32_t n = 32, levels = 4;
  std::mt19937 rng(test::seed(3));
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<float> mask(n * n);
  for (float& m : mask) m = unit(rng);
  const auto pyramid = synth::mask_pyramid(mask, n, levels);
  EXPECT_EQ(pyramid.size(), 16u * 16 + 8 * 8 + 4 * 4 + 2 * 2);
  EXPECT_EQ(synth::mask_pyramid_offset(n, 1), 0u);
  EXPECT_EQ(synth::mask_pyramid_offset(n, 2), 256u);
  EXPECT_EQ(synth::mask_pyramid_offset(n, 4), 256u + 64 + 16);
  for (uint32_t l = 1; l <= levels; ++l) {
    const uint32_t side = n >> l, block = 1u << l;
    for (uint32_t r = 0; r < side; ++r)
      for (uint32_t c = 0; c < side; ++c) {
        double mean = 0;
        for (uint32_t i = 0; i < block; ++i)
          for (uint32_t j = 0; j < block; ++j) mean += mask[(r * block + i) * n + c * block + j];
        mean /= double(block) * block;
        ASSERT_NEAR(pyramid[synth::mask_pyramid_offset(n, l) + r * side + c], mean, 1e-6)
            << "level " << l << " (" << r << ", " << c << ")";
      }
  }
  EXPECT_THROW(synth::mask_pyramid(std::vector<float>(10), n, levels), InputError);
}

}  // namespace
}  // namespace meshwave
