// Offscreen rendering (host/render): silhouette areas against the analytic
// ones under the orthographic camera, background where nothing is, identical
// output across runs, the Vulkan rasterizer against the CPU reference on
// seeded meshes, side-by-side panels, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/render/rasterize.h"
#include "host/render/render.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Unit cube [0,1]^3, 12 triangles wound counter-clockwise seen from outside.
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  // Each face as a quad (a, b, c, d) counter-clockwise from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.push_back(glm::uvec3(f[0], f[1], f[2]));
    m.triangles.push_back(glm::uvec3(f[0], f[2], f[3]));
  }
  return m;
}

// UV sphere of `radius` about `center`: `rings` latitude bands, `segments`
// longitudes; `jitter` > 0 moves each vertex radially by a seeded random
// fraction (a fresh but reproducible input).
Mesh uv_sphere(int rings, int segments, double radius = 1.0, glm::dvec3 center = glm::dvec3(0.0),
               double jitter = 0.0, uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> noise(-jitter, jitter);
  Mesh m;
  auto add = [&](glm::dvec3 unit) {
    m.positions.push_back(center + unit * radius * (1.0 + (jitter > 0 ? noise(rng) : 0.0)));
  };
  add({0, 1, 0});  // north pole
  for (int r = 1; r < rings; ++r) {
    const double theta = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      add({std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)});
    }
  }
  add({0, -1, 0});  // south pole
  const uint32_t south = static_cast<uint32_t>(m.positions.size() - 1);
  auto ring_vertex = [&](int r, int s) { return uint32_t(1 + (r - 1) * segments + (s % segments)); };
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0u, ring_vertex(1, s), ring_vertex(1, s + 1)});
  for (int r = 1; r < rings - 1; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = ring_vertex(r, s), b = ring_vertex(r + 1, s), c = ring_vertex(r + 1, s + 1),
                     d = ring_vertex(r, s + 1);
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({a, c, d});
    }
  for (int s = 0; s < segments; ++s)
    m.triangles.push_back({ring_vertex(rings - 1, s), south, ring_vertex(rings - 1, s + 1)});
  return m;
}

double covered_area(const RenderResult& r) {
  double pixels = 0.0;
  for (float c : r.coverage) pixels += c;
  return pixels / (r.camera.pixels_per_unit * r.camera.pixels_per_unit);
}

RenderOptions small_options(int size = 256) {
  RenderOptions o;
  o.width = size;
  o.height = size;
  o.supersample = 1;
  return o;
}

bool is_background(plot::Color c, plot::Color bg) {
  return c.r == bg.r && c.g == bg.g && c.b == bg.b;
}

class RenderTest : public test::GpuTest {};

TEST_F(RenderTest, CubeSilhouetteAreaMatchesProjectedFaces) {
  const Mesh cube = unit_cube();
  for (const char up : {'y', 'z'})
    for (const auto& [azimuth, elevation] :
         {std::pair{30.0, 20.0}, std::pair{-65.0, 40.0}, std::pair{0.0, 0.0}}) {
      RenderOptions o = small_options();
      o.azimuth_deg = azimuth;
      o.elevation_deg = elevation;
      o.up_axis = up;
      const RenderResult r = render_mesh(cube, o);
      // Orthographic projection of a unit cube along unit d: |dx| + |dy| + |dz|.
      const double a = azimuth * kPi / 180, e = elevation * kPi / 180;
      const double analytic =
          std::abs(std::cos(e) * std::sin(a)) + std::abs(std::sin(e)) + std::abs(std::cos(e) * std::cos(a));
      const double measured = covered_area(r);
      EXPECT_NEAR(measured / analytic, 1.0, 0.02)
          << "view " << azimuth << "," << elevation << ": measured " << measured << ", analytic " << analytic;
    }
}

// A frustum 0.2 x 0.2 wide at its base and 1 tall along the up axis, its
// top face a quarter as wide, shows tall on screen with the narrow end up.
TEST_F(RenderTest, UpAxisIsUpOnScreen) {
  for (const char up : {'y', 'z'}) {
    Mesh box = unit_cube();
    for (glm::dvec3& p : box.positions) {
      double& height = up == 'y' ? p.y : p.z;
      double& side = up == 'y' ? p.z : p.y;
      if (height > 0.5) {  // top face: shrink about the axis
        p.x = 0.5 + (p.x - 0.5) * 0.25;
        side = 0.5 + (side - 0.5) * 0.25;
      }
      p.x *= 0.2;
      side *= 0.2;
    }
    RenderOptions o = small_options(128);
    o.up_axis = up;
    o.azimuth_deg = 0;
    o.elevation_deg = 0;
    const RenderResult r = render_mesh(box, o);
    int min_x = o.width, max_x = -1, min_y = o.height, max_y = -1;
    for (int y = 0; y < o.height; ++y)
      for (int x = 0; x < o.width; ++x)
        if (r.coverage[std::size_t(y) * o.width + x] > 0.5f) {
          min_x = std::min(min_x, x), max_x = std::max(max_x, x);
          min_y = std::min(min_y, y), max_y = std::max(max_y, y);
        }
    EXPECT_NEAR(double(max_y - min_y + 1) / (max_x - min_x + 1), 5.0, 0.3) << "up " << up;
    auto row_width = [&](int y) {
      int n = 0;
      for (int x = 0; x < o.width; ++x) n += r.coverage[std::size_t(y) * o.width + x] > 0.5f;
      return n;
    };
    EXPECT_LT(row_width(min_y + 1), row_width(max_y - 1) / 2)
        << "up " << up << ": the narrow top is not on top";
  }
}

TEST_F(RenderTest, SphereSilhouetteIsCentredDiscWithBackgroundAround) {
  const Mesh sphere = uv_sphere(48, 96, 0.7, {0.3, -1.0, 2.0});
  RenderOptions o = small_options();
  o.azimuth_deg = 110;
  o.elevation_deg = -35;
  const RenderResult r = render_mesh(sphere, o);
  const double analytic = kPi * 0.7 * 0.7;
  EXPECT_NEAR(covered_area(r) / analytic, 1.0, 0.02)
      << "measured " << covered_area(r) << ", analytic " << analytic;
  // Framed: centred, the bounding box fills the panel up to the margin.
  const double radius_px = 0.7 * r.camera.pixels_per_unit;
  EXPECT_GT(2 * radius_px, 0.5 * o.width);
  EXPECT_LE(2 * radius_px, (1 - 2 * o.margin) * o.width + 1);
  int checked = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const double dx = x + 0.5 - o.width / 2.0, dy = y + 0.5 - o.height / 2.0;
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d > radius_px + 1.5) {
        ASSERT_TRUE(is_background(r.image.at(x, y), o.background))
            << "pixel (" << x << "," << y << ") outside";
        ASSERT_EQ(r.coverage[std::size_t(y) * o.width + x], 0.0f) << "pixel (" << x << "," << y << ")";
        ++checked;
      } else if (d < radius_px - 1.5) {
        ASSERT_EQ(r.coverage[std::size_t(y) * o.width + x], 1.0f) << "pixel (" << x << "," << y << ") inside";
        ASSERT_FALSE(is_background(r.image.at(x, y), o.background)) << "pixel (" << x << "," << y << ")";
      }
    }
  EXPECT_GT(checked, o.width * o.height / 4);
}

TEST_F(RenderTest, SupersampledAreaStillMatches) {
  RenderOptions o = small_options(160);
  o.supersample = 3;
  o.wireframe = true;
  const RenderResult r = render_mesh(unit_cube(), o);
  EXPECT_EQ(r.supersample, 3);
  const double a = 30 * kPi / 180, e = 20 * kPi / 180;
  const double analytic = std::cos(e) * std::sin(a) + std::sin(e) + std::cos(e) * std::cos(a);
  EXPECT_NEAR(covered_area(r) / analytic, 1.0, 0.02);
  // Supersampling gives way where the larger target would pass the limits.
  for (Backend backend : {Backend::gpu, Backend::cpu}) {
    RenderOptions wide = small_options();
    wide.width = 9000;
    wide.height = 8;
    wide.supersample = 4;
    wide.backend = backend;
    EXPECT_EQ(render_mesh(unit_cube(), wide).supersample, 1) << to_string(backend);
  }
}

TEST_F(RenderTest, IdenticalAcrossRuns) {
  const Mesh sphere = uv_sphere(24, 48, 1.0, glm::dvec3(0.0), 0.05, test::seed(7));
  RenderOptions o = small_options(200);
  o.wireframe = true;
  o.supersample = 2;
  const RenderResult first = render_mesh(sphere, o);
  const RenderResult second = render_mesh(sphere, o);
  ASSERT_EQ(first.image.pixels().size(), second.image.pixels().size());
  for (std::size_t i = 0; i < first.image.pixels().size(); ++i)
    ASSERT_EQ(first.image.pixels()[i], second.image.pixels()[i]) << "byte " << i << " differs between runs";
}

// The Vulkan pipeline against the CPU reference, on fresh seeded meshes, for
// flat and smooth shading with and without the wireframe.
TEST_F(RenderTest, GpuMatchesCpuReference) {
  const uint64_t seed = test::seed(0);
  SCOPED_TRACE("seed " + std::to_string(seed));
  const Mesh sphere = uv_sphere(20, 40, 1.0, glm::dvec3(0.0), 0.08, seed);
  for (Shading shading : {Shading::flat, Shading::smooth})
    for (bool wireframe : {false, true}) {
      RenderOptions o = small_options(192);
      o.shading = shading;
      o.wireframe = wireframe;
      o.azimuth_deg = double(seed % 360);
      o.elevation_deg = double(seed % 120) - 60.0;
      o.backend = Backend::gpu;
      const RenderResult gpu = render_mesh(sphere, o);
      o.backend = Backend::cpu;
      const RenderResult cpu = render_mesh(sphere, o);
      // Pixel centres on edges, depth ties and float rounding may differ by a
      // few pixels; colours elsewhere agree to rounding.
      const auto& a = cpu.image.pixels();
      const auto& b = gpu.image.pixels();
      const test::Comparison d = test::compare(a, b, 2.0);  // channel values; pixel = index / 3
      const std::string what =
          std::string(shading == Shading::flat ? "flat" : "smooth") + (wireframe ? " + wireframe" : "");
      EXPECT_LT(d.failures, a.size() / 200) << what << ": " << d.describe();
      EXPECT_LT(d.mean_error, 0.5) << what << ": " << d.describe();
    }
}

TEST_F(RenderTest, SidePanelsShareCameraAndLight) {
  const Mesh sphere = uv_sphere(16, 32);
  const Mesh bigger = uv_sphere(16, 32, 1.2);
  RenderOptions o = small_options();
  o.width = 300;
  o.height = 150;
  // The same mesh in both panels gives two identical halves.
  const Panel same[2] = {{&sphere, {}, {}}, {&sphere, {}, {}}};
  const RenderResult r = render_panels(same, o);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width / 2; ++x) {
      const plot::Color l = r.image.at(x, y), rr = r.image.at(x + o.width / 2, y);
      ASSERT_TRUE(l.r == rr.r && l.g == rr.g && l.b == rr.b) << "pixel (" << x << "," << y << ")";
    }
  // Displacement colours from values, with a legend below the panels.
  std::vector<double> values(bigger.positions.size(), 0.2);
  const Panel compare[2] = {{&sphere, std::vector<double>(sphere.positions.size(), 0.0), "A"},
                            {&bigger, values, "B"}};
  const RenderResult c = render_panels(compare, o, ColorScale{0.0, 0.2, "distance"});
  // Same scale for both: the bigger sphere covers 1.44 times the area.
  double left = 0, right = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      (x < o.width / 2 ? left : right) += c.coverage[std::size_t(y) * o.width + x];
  EXPECT_NEAR(right / left, 1.44, 0.03);
  // The legend bar spans the colour map: its left end is the map's low colour.
  bool found_low = false;
  for (int y = 0; y < o.height && !found_low; ++y) {
    const plot::Color px = c.image.at(o.width / 10, y);
    const plot::Color low = plot::colormap(0.0);
    found_low = px.r == low.r && px.g == low.g && px.b == low.b &&
                c.coverage[std::size_t(y) * o.width + o.width / 10] == 0.0f;
  }
  EXPECT_TRUE(found_low) << "no legend bar found";
}

TEST_F(RenderTest, BadInputIsRefusedClearly) {
  const Mesh cube = unit_cube();
  auto expect_input_error = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error; expected one mentioning '" << needle << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  Mesh empty;
  expect_input_error([&] { render_mesh(empty, small_options()); }, "empty");
  Mesh only_points;
  only_points.positions = {{0, 0, 0}, {1, 0, 0}};
  expect_input_error([&] { render_mesh(only_points, small_options()); }, "no triangles");
  Mesh bad_index = cube;
  bad_index.triangles[5][1] = 99;
  expect_input_error([&] { render_mesh(bad_index, small_options()); }, "triangle 5 uses vertex 99");
  Mesh not_finite = cube;
  not_finite.positions[3].y = std::nan("");
  expect_input_error([&] { render_mesh(not_finite, small_options()); }, "vertex 3 is not finite");
  RenderOptions zero = small_options();
  zero.width = 0;
  expect_input_error([&] { render_mesh(cube, zero); }, "out of range");
  RenderOptions huge = small_options();
  huge.height = 20000;
  expect_input_error([&] { render_mesh(cube, huge); }, "out of range");
  // The GPU rasterizer itself names the device's limit.
  const glm::ivec2 limit = gpu_max_target_size();
  std::vector<uint8_t> rgba(std::size_t(limit.x + 1) * 4);
  RasterParams params;
  params.width = limit.x + 1;
  params.height = 1;
  expect_input_error([&] { rasterize_gpu(rgba, {}, params); }, "exceeds the device's limit");
  // Unwritable output path.
  const RenderResult r = render_mesh(cube, small_options(32));
  EXPECT_THROW(r.image.write_png("/nonexistent-directory/picture.png"), IoError);
}

}  // namespace
}  // namespace meshwave::render
