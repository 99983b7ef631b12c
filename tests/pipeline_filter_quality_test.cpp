// Filters that never damage a surface (issue 14): smooth-details=K and
// enhance-details=2 on generated surfaces of the kinds real assets have, and
// on the real discs of ../shared/data, measured face by face (host/mesh/
// surface_change.h): folded faces (turned past 90 degrees), faces turned past
// 45, the roughness ratio, and on surfaces that are already smooth or whose
// smooth base is known, the distance to it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "host/generate/generate.h"
#include "host/mesh/io.h"
#include "host/mesh/surface_change.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using pipeline::EditSession;

// A half-cylinder of radius 1/pi (unit half-circumference) and length 1,
// meshed from a grid graded toward one corner: smooth, locally refined.
Mesh refined_half_cylinder(uint32_t n) {
  Mesh m = generate::corner_refined_square(n, 2.5);
  for (auto& p : m.positions) {
    const double angle = std::numbers::pi * p.x, r = 1.0 / std::numbers::pi;
    p = glm::dvec3(r * std::cos(angle), p.y, r * std::sin(angle));
  }
  return m;
}

// A smooth base (a gentle saddle over the unit square) plus fine detail of a
// known height: ripples 1/24 of the square long.
glm::dvec3 base_at(double x, double y) {
  return {x, y, 0.2 * (x - 0.5) * (y - 0.5)};
}
double ripple_at(double x, double y) {
  const double k = 2 * std::numbers::pi * 24;
  return 0.004 * std::sin(k * x) * std::sin(k * y);
}
Mesh rippled_saddle(uint32_t n) {
  Mesh m = generate::square_grid(n);
  for (auto& p : m.positions) p = base_at(p.x, p.y) + glm::dvec3(0, 0, ripple_at(p.x, p.y));
  return m;
}

pipeline::SessionOptions options() {
  pipeline::SessionOptions o;
  o.backend = Backend::cpu;
  return o;  // the defaults otherwise: adaptive sampling, N = 256, cdf97
}

SurfaceChange filtered(EditSession& s, const std::string& preset, std::vector<glm::dvec3>* out = nullptr) {
  s.set_filter(synth::preset_filter(preset));
  const std::vector<glm::dvec3> positions = s.edit(s.proxy().mesh.positions);
  if (out) *out = positions;
  return measure_surface_change(s.mesh(), positions);
}

void print(const char* name, const std::string& preset, const SurfaceChange& c, double diagonal) {
  std::printf("%s %s: folded %.3g %%, turned %.3g %%, roughness x%.3g, RMS move %.3g x diagonal\n", name,
              preset.c_str(), 100 * c.folded_share, 100 * c.turned_share, c.roughness_ratio,
              c.rms_move / diagonal);
}

TEST(FilterQuality, AlreadySmoothSurfacesBarelyChange) {
  struct Case {
    const char* name;
    Mesh mesh;
  };
  const Case cases[] = {{"refined half-cylinder", refined_half_cylinder(48)},
                        {"spherical cap", generate::spherical_cap(24, 72, 1.2)}};
  for (const Case& c : cases) {
    EditSession s(c.mesh, options());
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    for (int k = 1; k <= 3; ++k) {
      const std::string preset = "smooth-details=" + std::to_string(k);
      const SurfaceChange change = filtered(s, preset);
      print(c.name, preset, change, diagonal);
      EXPECT_LT(change.max_move, 1e-3 * diagonal) << c.name << " " << preset;
      EXPECT_EQ(change.folded, 0u) << c.name << " " << preset;
    }
  }
}

TEST(FilterQuality, SmoothingARippledSaddleGivesItsKnownBase) {
  EditSession s(rippled_saddle(193), options());
  const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
  double previous_roughness = 1.0;
  for (int k = 1; k <= 3; ++k) {
    const std::string preset = "smooth-details=" + std::to_string(k);
    std::vector<glm::dvec3> out;
    const SurfaceChange change = filtered(s, preset, &out);
    double squares = 0, ripple_squares = 0;
    for (std::size_t v = 0; v < out.size(); ++v) {
      const glm::dvec3 p = s.mesh().positions[v];
      const double r = ripple_at(p.x, p.y);
      const glm::dvec3 base = p - glm::dvec3(0, 0, r);
      squares += glm::dot(out[v] - base, out[v] - base);
      ripple_squares += r * r;
    }
    const double left = std::sqrt(squares / ripple_squares);
    print("rippled saddle", preset, change, diagonal);
    std::printf("  ripple left: %.3g of its RMS\n", left);
    EXPECT_EQ(change.folded, 0u) << preset;
    EXPECT_LE(change.turned_share, 0.005) << preset;
    EXPECT_LE(change.roughness_ratio, previous_roughness) << preset;
    previous_roughness = change.roughness_ratio;
    // The ripple is 8 samples long at N = 256: levels 1 and 2 keep part of
    // it, level 3 removes it.
    if (k == 3) EXPECT_LT(left, 0.25) << preset;  // measured 0.21
  }
}

TEST(FilterQuality, RealDiscs) {
  for (const char* name : {"mushroom.off", "nefertiti.off"}) {
    MESHWAVE_SHARED_DATA_OR_SKIP(path, name);
    const Asset asset = load_asset(path);
    EditSession s(asset.meshes.at(0).mesh, options());
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    for (const std::string preset :
         {"smooth-details=1", "smooth-details=2", "smooth-details=3", "enhance-details=2"}) {
      const SurfaceChange change = filtered(s, preset);
      print(name, preset, change, diagonal);
      EXPECT_LE(change.folded_share, 1e-4) << name << " " << preset;
      EXPECT_LE(change.turned_share, 0.005) << name << " " << preset;
    }
  }
}

// Cycle spinning: a crease crossing the 2^K blocks obliquely comes out lumpy
// from one decimated projection and smooth from the average over shifts.
TEST(FilterQuality, CycleSpinningSmoothsAnObliqueCrease) {
  Mesh crease = generate::square_grid(97);
  const double c = std::cos(0.5), s = std::sin(0.5);
  for (auto& p : crease.positions) p.z = 0.15 * std::abs(c * (p.x - 0.5) + s * (p.y - 0.5));
  double ratio[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    pipeline::SessionOptions o = options();
    o.sampling.resolution = 128;
    o.filter_shifts = k == 0 ? 1 : 2;
    EditSession session(crease, o);
    const SurfaceChange change = filtered(session, "smooth-details=3");
    ratio[k] = change.roughness_ratio;
    EXPECT_EQ(change.folded, 0u);
  }
  std::printf(
      "oblique crease, smooth-details=3 at N = 128: roughness x%.3g without cycle spinning, x%.3g with\n",
      ratio[0], ratio[1]);
  EXPECT_LT(ratio[1], ratio[0]);
  EXPECT_LT(ratio[1], 1.0);
}

// The footprint average: on a mesh much coarser than the grid, a filter that
// rounds a crease within a few samples must not move the crease's vertices
// by the full rounding while their neighbours, several cells away, stay put.
TEST(FilterQuality, ACoarseCreaseIsRoundedEvenly) {
  Mesh crease = generate::square_grid(17);  // 16 cells across: 16 grid samples per mesh edge at N = 256
  for (auto& p : crease.positions) p.z = 0.2 * std::abs(p.x - 0.5);
  pipeline::SessionOptions o = options();
  o.sampling.mode = sampling::SamplingMode::regular;
  o.filter_shifts = 1;
  o.fold_repair.enabled = false;
  EditSession s(crease, o);
  std::vector<glm::dvec3> out;
  filtered(s, "smooth-details=3", &out);
  // Mean move of the crease's interior vertices against their neighbours one column away.
  double on_crease = 0, beside = 0;
  int count = 0;
  for (std::size_t v = 0; v < out.size(); ++v) {
    const glm::dvec3 p = s.mesh().positions[v];
    if (p.y <= 0 || p.y >= 1) continue;
    const double d = glm::length(out[v] - p);
    if (std::abs(p.x - 0.5) < 1e-9) on_crease += d, ++count;
    if (std::abs(std::abs(p.x - 0.5) - 1.0 / 16) < 1e-9) beside += d;
  }
  on_crease /= count;
  beside /= 2 * count;
  std::printf("coarse crease: mean move on the crease %.3g, one column beside it %.3g\n", on_crease, beside);
  EXPECT_GT(on_crease, 0.0);
  // Measured: 3.4e-6 on the crease, 8.8e-7 beside it (a ratio of 0.26); read
  // at the vertices alone, 4.3e-4 against 1.8e-5 (0.04).
  EXPECT_GT(beside, 0.1 * on_crease);
}

}  // namespace
}  // namespace meshwave
