// The cached edit session end to end (parameterize, proxy, sample, DWT,
// synthesize, inverse, inverse sampling) on a generated bumpy disc, on both
// backends: identity edits, translations, locality, region wavelets, and the
// two backends against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/param/parameterize.h"
#include "host/pipeline/edits.h"
#include "host/pipeline/session.h"
#include "host/proxy/proxy.h"
#include "host/sampling/sample.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using pipeline::EditSession;

// One prepared session per backend, shared by the tests (prepare is the slow part).
EditSession& session(Backend backend) {
  static std::unique_ptr<EditSession> sessions[2];
  auto& slot = sessions[backend == Backend::gpu ? 1 : 0];
  if (!slot) {
    pipeline::SessionOptions options;
    options.backend = backend;
    options.sampling.resolution = 64;
    options.proxy.target_vertices = 80;
    slot = std::make_unique<EditSession>(generate::bumpy_disc(16, 48, 6, 7), options);
  }
  return *slot;
}

double diagonal(const EditSession& s) {
  return pipeline::bounding_box_diagonal(s.mesh().positions);
}

// The largest vertex distance (+inf when a position is NaN; tests/support/compare.h).
double max_error(std::span<const glm::dvec3> a, std::span<const glm::dvec3> b, std::size_t* worst = nullptr) {
  const test::Comparison c = test::compare(a, b, 0.0, test::EuclideanDistance{});
  if (worst) *worst = c.argmax;
  return c.max_error;
}

class SessionTest : public test::GpuTest, public ::testing::WithParamInterface<Backend> {};

TEST_P(SessionTest, IdentityEditWithIdentityFilterGivesTheMeshBack) {
  EditSession& s = session(GetParam());
  const auto out = s.edit(s.proxy().mesh.positions, synth::preset_filter("identity"));
  std::size_t worst = 0;
  const double error = max_error(out, s.mesh().positions, &worst);
  EXPECT_LE(error, 1e-5 * diagonal(s)) << "vertex " << worst;
  // The default filter does not touch f_M either.
  const auto smooth = s.edit(s.proxy().mesh.positions, synth::preset_filter("smooth-deformation"));
  EXPECT_LE(max_error(smooth, s.mesh().positions), 1e-5 * diagonal(s));
}

TEST_P(SessionTest, AFilterThatKeepsTheMeshForgetsThePreviousFiltersChange) {
  // Regression: after a filter that changes f_M, one that keeps it (every
  // g_M = 1) used to keep the old filter's per-vertex offset.
  EditSession& s = session(GetParam());
  const auto smoothed = s.edit(s.proxy().mesh.positions, synth::preset_filter("smooth-details=2"));
  EXPECT_GT(max_error(smoothed, s.mesh().positions), 1e-4 * diagonal(s));
  const auto back = s.edit(s.proxy().mesh.positions, synth::preset_filter("smooth-deformation"));
  EXPECT_LE(max_error(back, s.mesh().positions), 1e-5 * diagonal(s));
}

TEST_P(SessionTest, TranslatingTheProxyTranslatesEveryVertex) {
  EditSession& s = session(GetParam());
  const glm::dvec3 t(0.05, -0.12, 0.3);
  std::vector<glm::dvec3> moved = s.proxy().mesh.positions;
  for (auto& p : moved) p += t;
  for (const char* filter : {"identity", "smooth-deformation", "smooth-details=1"}) {
    const auto out = s.edit(moved, synth::preset_filter(filter));
    const auto reference = s.edit(s.proxy().mesh.positions);  // the filter alone (smooth-details moves)
    double worst = 0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double e = glm::length(out[i] - reference[i] - t);
      if (e > worst) worst = e, at = i;
    }
    EXPECT_LE(worst, 1e-4 * diagonal(s)) << filter << ": vertex " << at;
  }
}

TEST_P(SessionTest, LocalEditStaysLocal) {
  EditSession& s = session(GetParam());
  const auto& proxy = s.proxy();
  // The proxy vertex nearest uv (0.5, 0.5), lifted.
  std::size_t handle = 0;
  for (std::size_t i = 0; i < proxy.uv.size(); ++i)
    if (glm::length(proxy.uv[i] - glm::dvec2(0.5)) < glm::length(proxy.uv[handle] - glm::dvec2(0.5)))
      handle = i;
  std::vector<glm::dvec3> moved = proxy.mesh.positions;
  moved[handle].z += 0.2;
  // With the identity filter the deformation is the proxy's own: zero outside
  // the handle's triangles.
  const auto out = s.edit(moved, synth::preset_filter("identity"));
  std::vector<bool> in_ring(proxy.uv.size(), false);
  std::vector<std::array<glm::dvec2, 3>> ring;
  for (const auto& t : proxy.mesh.triangles)
    if (t.x == handle || t.y == handle || t.z == handle)
      ring.push_back({proxy.uv[t.x], proxy.uv[t.y], proxy.uv[t.z]});
  double moved_inside = 0, moved_outside = 0;
  double farthest_moved_uv = 0;
  const glm::dvec2 centre = proxy.uv[handle];
  for (std::size_t v = 0; v < out.size(); ++v) {
    const glm::dvec2 uv = s.parameterization().uv[v];
    double distance = 1e9;
    for (const auto& t : ring)
      distance = std::min(distance, synth::distance_to_triangle(uv, t[0], t[1], t[2]));
    const double d = glm::length(out[v] - s.mesh().positions[v]);
    // One grid cell of slack: the displacement is interpolated in R.
    if (distance > 1.5 / 64) moved_outside = std::max(moved_outside, d);
    if (distance == 0) moved_inside = std::max(moved_inside, d);
    if (d > 1e-4 * diagonal(s)) farthest_moved_uv = std::max(farthest_moved_uv, glm::length(uv - centre));
  }
  EXPECT_GT(moved_inside, 0.1);
  EXPECT_LE(moved_outside, 1e-4 * diagonal(s));
  // Smoothing the deformation spreads it, but only over the filter's reach:
  // smooth-deformation=1 replaces level 1 of the deformation by its
  // projection on the coarser space, cdf97 analysis taps reach 4 samples and
  // synthesis taps 3, so a grid sample more than 7 samples (Chebyshev, index
  // space) from every sample the proxy edit moved cannot move; one more
  // sample of slack for the interpolation at the vertices.
  const auto& grid = s.grid();
  const uint32_t n = grid.resolution;
  std::vector<glm::ivec2> footprint;  // grid samples inside the handle's triangles
  for (uint32_t i = 0; i < n * n; ++i) {
    double distance = 1e9;
    for (const auto& t : ring)
      distance = std::min(distance, synth::distance_to_triangle(grid.uv[i], t[0], t[1], t[2]));
    if (distance == 0) footprint.push_back({int(i % n), int(i / n)});
  }
  ASSERT_FALSE(footprint.empty());
  const auto smooth = s.edit(moved, synth::preset_filter("smooth-deformation=1"));
  double smooth_far = 0, smooth_max = 0;
  std::size_t far_vertices = 0;
  for (std::size_t v = 0; v < smooth.size(); ++v) {
    const double d = glm::length(smooth[v] - s.mesh().positions[v]);
    smooth_max = std::max(smooth_max, d);
    // The vertex's nearest grid sample.
    const glm::dvec2 uv = s.parameterization().uv[v];
    uint32_t nearest = 0;
    for (uint32_t i = 1; i < n * n; ++i)
      if (glm::length(grid.uv[i] - uv) < glm::length(grid.uv[nearest] - uv)) nearest = i;
    int reach = 1 << 20;
    for (const auto& f : footprint)
      reach = std::min(reach, std::max(std::abs(f.x - int(nearest % n)), std::abs(f.y - int(nearest / n))));
    if (reach > 7 + 2) {
      smooth_far = std::max(smooth_far, d);
      ++far_vertices;
    }
  }
  EXPECT_GT(far_vertices, smooth.size() / 4);
  EXPECT_GT(smooth_max, 0.1);
  EXPECT_LE(smooth_far, 1e-4 * diagonal(s));
  // The default (3 levels) reaches further and still moves the handle.
  const auto smooth3 = s.edit(moved, synth::preset_filter("smooth-deformation"));
  EXPECT_GT(pipeline::max_displacement(s.mesh().positions, smooth3), 0.05);
  RecordProperty("farthest_moved_uv_identity", std::to_string(farthest_moved_uv));
}

// Largest change of the dihedral angle (radians) over interior edges whose
// two vertices both moved by more than `moved`: the crease measure.
double largest_dihedral_change(const Mesh& mesh, std::span<const glm::dvec3> after, double moved) {
  auto normal = [](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    return glm::normalize(glm::cross(b - a, c - a));
  };
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> faces_of_edge;
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = mesh.triangles[f][k], b = mesh.triangles[f][(k + 1) % 3];
      faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  double largest = 0;
  for (const auto& entry : faces_of_edge) {
    const auto& edge = entry.first;
    const auto& faces = entry.second;  // a plain reference: clang 14 lambdas cannot capture bindings
    if (faces.size() != 2) continue;
    if (glm::length(after[edge.first] - mesh.positions[edge.first]) <= moved ||
        glm::length(after[edge.second] - mesh.positions[edge.second]) <= moved)
      continue;
    auto angle = [&](std::span<const glm::dvec3> p) {
      const auto& s = mesh.triangles[faces[0]];
      const auto& t = mesh.triangles[faces[1]];
      const double c = glm::dot(normal(p[s.x], p[s.y], p[s.z]), normal(p[t.x], p[t.y], p[t.z]));
      return std::acos(std::clamp(c, -1.0, 1.0));
    };
    largest = std::max(largest, std::abs(angle(after) - angle(mesh.positions)));
  }
  return largest;
}

TEST_P(SessionTest, SmoothDeformationLeavesNoCreaseAlongProxyEdges) {
  EditSession& s = session(GetParam());
  // Lift the proxy vertices around the middle of the disc.
  const auto script = pipeline::parse_edit_script(
      R"([{"select": {"sphere": {"center": [0.1, -0.1, 0], "radius": 0.45}}, "translate": [0, 0, 0.1]}])",
      "e.json");
  pipeline::EditReport report;
  const auto moved = pipeline::apply_edit_script(script, s.proxy().mesh.positions, {}, &report);
  ASSERT_GE(report.selected[0], 3u);
  const double threshold = 1e-3 * diagonal(s);
  const auto identity = s.edit(moved, synth::preset_filter("identity"));
  const auto smooth = s.edit(moved, synth::preset_filter("smooth-deformation"));
  const double crease_identity = largest_dihedral_change(s.mesh(), identity, threshold);
  const double crease_smooth = largest_dihedral_change(s.mesh(), smooth, threshold);
  RecordProperty("crease_identity_degrees", std::to_string(crease_identity * 180 / M_PI));
  RecordProperty("crease_smooth_degrees", std::to_string(crease_smooth * 180 / M_PI));
  // Bound, measured on this mesh and edit (N = 64, CPU, 2026-12): identity
  // 40.3 degrees (the proxy's kinks transferred as they are), smooth-deformation
  // 14.3 degrees. Stated bound 20 degrees, and identity at least 2x larger.
  EXPECT_LT(crease_smooth, 20.0 * M_PI / 180) << "identity " << crease_identity * 180 / M_PI << " deg";
  EXPECT_GT(crease_identity, 2.0 * crease_smooth) << "smooth " << crease_smooth * 180 / M_PI << " deg";
  std::printf("crease: identity %.2f deg, smooth-deformation %.2f deg\n", crease_identity * 180 / M_PI,
              crease_smooth * 180 / M_PI);
}

TEST_P(SessionTest, RegionInAnotherWaveletIsBlendedIn) {
  EditSession& s = session(GetParam());
  const auto filter = synth::parse_filter_json(R"({
      "preset": "smooth-deformation",
      "regions": [{"disc": {"center": [0.5, 0.5], "radius": 0.2}, "soft_edge": 0.1,
                   "wavelet": "haar", "deformation": 1,
                   "original": [{"gain": 0, "levels": [1], "bands": "details"}]}]})",
                                               "region.json");
  s.set_filter(filter);
  ASSERT_EQ(s.plan().separate.size(), 1u);
  const auto out = s.edit(s.proxy().mesh.positions);
  // The region's smoothing acts inside the disc only.
  double inside = 0, outside = 0;
  for (std::size_t v = 0; v < out.size(); ++v) {
    const double d = glm::length(out[v] - s.mesh().positions[v]);
    const double r = glm::length(s.parameterization().uv[v] - glm::dvec2(0.5));
    if (r > 0.32) outside = std::max(outside, d);
    if (r < 0.15) inside = std::max(inside, d);
  }
  // Measured 3.9e-4 x diagonal: the grid (N = 64) is finer than this mesh, and
  // the filter's change is averaged over each vertex's footprint.
  EXPECT_GT(inside, 2e-4 * diagonal(s));
  EXPECT_LE(outside, 1e-5 * diagonal(s));
  // A translation still moves every vertex by t (both syntheses carry it).
  std::vector<glm::dvec3> moved = s.proxy().mesh.positions;
  for (auto& p : moved) p += glm::dvec3(0.1, 0, 0);
  const auto translated = s.edit(moved);
  for (std::size_t v = 0; v < out.size(); ++v)
    ASSERT_LE(glm::length(translated[v] - out[v] - glm::dvec3(0.1, 0, 0)), 1e-4 * diagonal(s)) << v;
  s.set_filter(synth::preset_filter("smooth-deformation"));
}

// Each vertex in the grid's index space: the square onto itself, its border
// onto its border (the relaxation keeps border samples on the border), and
// not the uv where the adaptive grid moved its samples.
TEST_P(SessionTest, GridCoordinatesMapTheSquareOntoItself) {
  EditSession& s = session(GetParam());
  const std::vector<glm::dvec2> grid = s.vertex_grid_coordinates();
  const std::vector<glm::dvec2>& uv = s.parameterization().uv;
  ASSERT_EQ(grid.size(), uv.size());
  double largest_difference = 0;
  for (std::size_t v = 0; v < grid.size(); ++v) {
    EXPECT_TRUE(grid[v].x >= -1e-6 && grid[v].x <= 1 + 1e-6 && grid[v].y >= -1e-6 && grid[v].y <= 1 + 1e-6)
        << "vertex " << v;
    for (int k = 0; k < 2; ++k)
      if (uv[v][k] == 0 || uv[v][k] == 1) {
        EXPECT_NEAR(grid[v][k], uv[v][k], 1e-5) << "border vertex " << v;
      }
    largest_difference = std::max(largest_difference, glm::length(grid[v] - uv[v]));
  }
  EXPECT_GT(largest_difference, 1e-3) << "the adaptive grid moved no sample";
}

TEST_P(SessionTest, RejectsWrongProxyPositions) {
  EditSession& s = session(GetParam());
  std::vector<glm::dvec3> too_few(s.proxy().mesh.positions.size() - 1);
  EXPECT_THROW(s.edit(too_few), InputError);
  std::vector<glm::dvec3> bad = s.proxy().mesh.positions;
  bad[3].y = std::nan("");
  EXPECT_THROW(s.edit(bad), InputError);
  auto unknown = synth::parse_filter_json(R"({"regions": [{"proxy_vertices": [100000]}]})", "f.json");
  EXPECT_THROW(s.set_filter(unknown), InputError);
}

INSTANTIATE_TEST_SUITE_P(Backends, SessionTest, ::testing::Values(Backend::cpu, Backend::gpu),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// ---- edits whose answer is known another way ------------------------------
//
// A bumpy sheet over [0,1]^2: z = kBump sin(2 pi 3 x) sin(2 pi 3 y), 65 x 65
// vertices; one CPU session (regular sampling, N = 128, a 200-vertex proxy).
constexpr double kPi = 3.14159265358979323846;
constexpr double kBump = 0.01;

EditSession& sheet_session() {
  static std::unique_ptr<EditSession> session;
  if (!session) {
    Mesh sheet = generate::square_grid(65);
    for (auto& p : sheet.positions) p.z = kBump * std::sin(2 * kPi * 3 * p.x) * std::sin(2 * kPi * 3 * p.y);
    pipeline::SessionOptions options;
    options.backend = Backend::cpu;
    options.sampling.mode = sampling::SamplingMode::regular;
    options.sampling.resolution = 128;
    options.proxy.target_vertices = 200;
    session = std::make_unique<EditSession>(sheet, options);
  }
  return *session;
}

// The sheet bent a quarter turn about the axis x = 0, z = R (R = 2 / pi: the
// sheet's width becomes a quarter of a cylinder): the base point (x, y)
// goes to the cylinder, a height z above the sheet goes along the bent
// normal (-sin(x / R), 0, cos(x / R)). Not affine. `radius_scale` bends
// it wrongly, for the test that the bound can tell.
glm::dvec3 bend(const glm::dvec3& p, double radius_scale = 1.0) {
  const double r = radius_scale * 2 / kPi, a = p.x / r;
  return {(r - p.z) * std::sin(a), p.y, r - (r - p.z) * std::cos(a)};
}

// Largest distance of out[v] from expected(mesh vertex v), relative to the diagonal.
template <class F>
double relative_error(EditSession& s, const std::vector<glm::dvec3>& out, F expected) {
  double worst = 0;
  for (std::size_t v = 0; v < out.size(); ++v) {
    const double e = glm::length(out[v] - expected(s.mesh().positions[v]));
    if (!(e <= worst)) worst = e;  // NaN sticks
  }
  return worst / diagonal(s);
}

// Moving every proxy vertex by the bend must bend the mesh, its bumps carried
// along the bent normal. The linear synthesis interpolates the proxy's
// displacement over its triangles and adds it in world coordinates, so it is
// not exactly the bend: the bumps (0.01 high) are moved but not turned, which
// costs up to 2 sin(45 deg) x their height above the proxy at the far edge,
// and the bend's curvature is interpolated over proxy triangles. Measured
// (CPU, N = 128, 200-vertex proxy) 6.6e-3 x diagonal with the identity filter
// and 6.8e-3 with smooth-deformation, for a bend that moves the far edge by
// 0.52 x diagonal; the bound is 1e-2. A bend of a radius 5 % off is farther
// than the bound (measured 2.6e-2), so the bound tells such an error apart.
TEST(SessionKnownAnswer, BendingTheProxyBendsTheSheetAndCarriesItsBumps) {
  EditSession& s = sheet_session();
  std::vector<glm::dvec3> bent = s.proxy().mesh.positions;
  for (auto& p : bent) p = bend(p);
  for (const char* filter : {"identity", "smooth-deformation"}) {
    const auto out = s.edit(bent, synth::preset_filter(filter));
    const double error = relative_error(s, out, [](const glm::dvec3& p) { return bend(p); });
    const double moved = pipeline::max_displacement(s.mesh().positions, out) / diagonal(s);
    std::printf("bend, %s: %.3g x diagonal from the analytic bend (mesh moved up to %.3g)\n", filter, error,
                moved);
    RecordProperty(std::string("bend_error_") + filter, std::to_string(error));
    EXPECT_GT(moved, 0.5) << filter;
    EXPECT_LE(error, 1e-2) << filter;
    const double off = relative_error(s, out, [](const glm::dvec3& p) { return bend(p, 1.05); });
    std::printf("bend, %s: %.3g x diagonal from a bend of radius x1.05\n", filter, off);
    EXPECT_GT(off, 1e-2) << filter;
  }
}

// A whole-proxy rotation by 90 degrees. About the sheet's normal (z) the
// details (along z) need no turning, so the world-coordinate synthesis is
// near the rigid rotation; what is left is the in-plane difference between a
// vertex and the proxy's interpolation at its uv: measured 6.0e-4 x
// diagonal, bound 1e-3. About an axis in the sheet (x) the synthesis moves
// the details without turning them (issue 19 "Rotations"): measured 5.4e-3 x
// diagonal from the rigidly rotated mesh (the bumps are 7e-3 x diagonal
// high); the bound is 8e-3. That it is not exact is asserted too (above
// 2.5e-3): when details turn with the proxy this test and docs/FILTERS.md
// are to be updated.
TEST(SessionKnownAnswer, RotatingTheWholeProxyAgainstTheRigidlyRotatedMesh) {
  EditSession& s = sheet_session();
  const glm::dvec3 centre(0.5, 0.5, 0);
  struct Rotation {
    const char* name;
    glm::dvec3 axis;
    double low, bound;
  };
  for (const Rotation& r : {Rotation{"z", {0, 0, 1}, 0.0, 1e-3}, Rotation{"x", {1, 0, 0}, 2.5e-3, 8e-3}}) {
    const double angle = kPi / 2;
    auto rotate = [&](const glm::dvec3& p) {
      const glm::dvec3 q = p - centre, k = r.axis;
      return centre + q * std::cos(angle) + glm::cross(k, q) * std::sin(angle) +
             k * glm::dot(k, q) * (1 - std::cos(angle));
    };
    std::vector<glm::dvec3> turned = s.proxy().mesh.positions;
    for (auto& p : turned) p = rotate(p);
    const auto out = s.edit(turned, synth::preset_filter("identity"));
    const double error = relative_error(s, out, rotate);
    std::printf("rotation by 90 degrees about %s: %.3g x diagonal from the rigidly rotated mesh\n", r.name,
                error);
    RecordProperty(std::string("rotation_error_") + r.name, std::to_string(error));
    EXPECT_LE(error, r.bound) << r.name;
    EXPECT_GE(error, r.low) << r.name;
    EXPECT_GT(pipeline::max_displacement(s.mesh().positions, out), 0.5) << r.name;
  }
}

// Under regular sampling the grid's index space is the uv (float rounding of
// the location aside).
TEST(SessionKnownAnswer, GridCoordinatesAreTheUvUnderRegularSampling) {
  EditSession& s = sheet_session();
  const std::vector<glm::dvec2> grid = s.vertex_grid_coordinates();
  double worst = 0;
  for (std::size_t v = 0; v < grid.size(); ++v)
    worst = std::max(worst, glm::length(grid[v] - s.parameterization().uv[v]));
  EXPECT_LE(worst, 1e-5);
}

// Local frames (SessionOptions::frames, issue 19 "Rotations"): the details
// turn with the proxy's frames, so a rigid motion of the whole proxy is the
// rigid motion of the mesh: to rounding in double (bound 1e-9 x diagonal;
// the issue's bar is 1e-3), whatever the filter, and for motions the world
// synthesis gets wrong by 5.4e-3 (the test above); measured 5e-16. The bend
// carries its bumps along the bent normal too: the mean distance from the
// analytic bend falls from 1.01e-3 to 7.6e-4 x diagonal (the largest, 6.6e-3,
// is the proxy's chord across the bend in both).
TEST(SessionKnownAnswer, LocalFramesMakeARigidMotionOfTheProxyRigid) {
  EditSession& s = sheet_session();
  s.set_frames(pipeline::EditFrames::local);
  const glm::dvec3 centre(0.5, 0.5, 0), shift(0.3, -0.2, 0.7);
  for (const glm::dvec3& axis :
       {glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::normalize(glm::dvec3(1, 2, 3))})
    for (const char* filter : {"identity", "smooth-deformation", "enhance-details"}) {
      const double angle = kPi / 2;
      auto move = [&](const glm::dvec3& p) {
        const glm::dvec3 q = p - centre, k = axis;
        return centre + shift + q * std::cos(angle) + glm::cross(k, q) * std::sin(angle) +
               k * glm::dot(k, q) * (1 - std::cos(angle));
      };
      std::vector<glm::dvec3> moved = s.proxy().mesh.positions;
      for (auto& p : moved) p = move(p);
      const auto out = s.edit(moved, synth::preset_filter(filter));
      // enhance-details changes M itself: its offset turns with the frames.
      const auto in_place = s.edit(s.proxy().mesh.positions, synth::preset_filter(filter));
      double error = 0;
      for (std::size_t v = 0; v < out.size(); ++v) {
        const double e = glm::length(out[v] - move(in_place[v]));
        if (!(e <= error)) error = e;  // NaN sticks
      }
      error /= diagonal(s);
      std::printf("local frames, rigid motion (axis %.2f %.2f %.2f), %s: %.3g x diagonal\n", axis.x, axis.y,
                  axis.z, filter, error);
      EXPECT_LE(error, 1e-9) << filter << " axis " << axis.x << " " << axis.y << " " << axis.z;
    }
  // The bend: the bumps turn with the bent normal.
  std::vector<glm::dvec3> bent = s.proxy().mesh.positions;
  for (auto& p : bent) p = bend(p);
  const auto local = s.edit(bent, synth::preset_filter("identity"));
  s.set_frames(pipeline::EditFrames::world);
  const auto world = s.edit(bent, synth::preset_filter("identity"));
  const auto exact = [](const glm::dvec3& p) { return bend(p); };
  const double local_error = relative_error(s, local, exact), world_error = relative_error(s, world, exact);
  double local_mean = 0, world_mean = 0;
  for (std::size_t v = 0; v < local.size(); ++v) {
    local_mean += glm::length(local[v] - bend(s.mesh().positions[v])) / local.size();
    world_mean += glm::length(world[v] - bend(s.mesh().positions[v])) / local.size();
  }
  std::printf(
      "bend: largest %.3g x diagonal in local frames, %.3g in world coordinates; mean %.3g and %.3g\n",
      local_error, world_error, local_mean / diagonal(s), world_mean / diagonal(s));
  EXPECT_LT(local_mean, 0.9 * world_mean);
}

// A local proxy move in local frames: far from it nothing turns, so the far
// field is what the world synthesis gives there (the frames' rotation is the
// identity where the proxy did not move).
TEST(SessionKnownAnswer, LocalFramesKeepALocalEditLocal) {
  EditSession& s = sheet_session();
  std::vector<glm::dvec3> moved = s.proxy().mesh.positions;
  std::size_t centre = 0;
  for (std::size_t i = 0; i < moved.size(); ++i)
    if (glm::length(moved[i] - glm::dvec3(0.5, 0.5, 0)) <
        glm::length(moved[centre] - glm::dvec3(0.5, 0.5, 0)))
      centre = i;
  moved[centre].z += 0.2;
  s.set_frames(pipeline::EditFrames::local);
  const auto local = s.edit(moved, synth::preset_filter("smooth-deformation"));
  s.set_frames(pipeline::EditFrames::world);
  const auto world = s.edit(moved, synth::preset_filter("smooth-deformation"));
  double far_local = 0, far_world = 0, near_difference = 0;
  for (std::size_t v = 0; v < local.size(); ++v) {
    const glm::dvec3& p = s.mesh().positions[v];
    const double r = glm::length(glm::dvec2(p.x - 0.5, p.y - 0.5));
    if (r > 0.3) {
      far_local = std::max(far_local, glm::length(local[v] - p));
      far_world = std::max(far_world, glm::length(world[v] - p));
    } else {
      near_difference = std::max(near_difference, glm::length(local[v] - world[v]));
    }
  }
  std::printf("local move: far field %.3g (local frames) and %.3g (world); near, frames change %.3g\n",
              far_local, far_world, near_difference);
  EXPECT_LE(far_local, far_world + 1e-12);
  EXPECT_GT(near_difference, 0.0);  // the bump's slope turns the sheet's bumps
}

class SessionBackendsTest : public test::GpuTest {};

TEST_F(SessionBackendsTest, CpuAndGpuAgree) {
  // One prepared grid, the edit run on each backend.
  EditSession& s = session(Backend::cpu);
  const auto script = pipeline::parse_edit_script(R"([
      {"select": {"sphere": {"center": [0.3, 0.2, 0], "radius": 0.5}}, "translate": [0, 0, 0.2]},
      {"select": "all", "rotate": {"axis": [0, 0, 1], "degrees": 10}}])",
                                                  "e.json");
  const auto moved = pipeline::apply_edit_script(script, s.proxy().mesh.positions);
  for (const char* filter : {"smooth-deformation", "enhance-details=2"}) {
    s.set_edit_backend(Backend::cpu);
    const auto a = s.edit(moved, synth::preset_filter(filter));
    s.set_edit_backend(Backend::gpu);
    const auto b = s.edit(moved, synth::preset_filter(filter));
    s.set_edit_backend(Backend::cpu);
    std::size_t worst = 0;
    const double error = max_error(a, b, &worst);
    EXPECT_LE(error, 1e-4 * diagonal(s)) << filter << ": vertex " << worst;
    EXPECT_GT(pipeline::max_displacement(s.mesh().positions, a), 0.05) << filter;
  }
}

// A grid kept with its vertices' places in it (what prepare writes into the cache) gives the
// same edit, bit for bit, as the same grid whose vertices the session locates itself; a kept
// place naming no grid triangle, or a count that does not fit the mesh, is refused.
TEST(SessionKeptGrid, KeptVertexLocationsGiveTheSameEditAndBadOnesAreRefused) {
  const Mesh mesh = generate::bumpy_disc(20, 90, 6, 3);
  param::Parameterization param = param::parameterize(mesh);
  proxy::Options proxy_options;
  proxy_options.target_vertices = 80;
  const proxy::Proxy proxy = proxy::build_proxy(mesh, param, proxy_options);
  pipeline::SessionOptions options;
  options.sampling.resolution = 64;
  options.backend = Backend::cpu;
  const sampling::SampledSurface surface{param.uv, mesh.positions, mesh.triangles};
  const sampling::SamplingGrid grid = sampling::sample(surface, options.sampling, options.backend);
  sampling::GridSamples kept = sampling::keep_grid(grid, options.sampling, options.backend);
  const sampling::SamplingGrid rebuilt =
      sampling::grid_from_samples(surface, kept, options.sampling, options.backend);
  sampling::GridSamples located = kept;
  located.vertices = sampling::locate(param.uv, rebuilt.uv, rebuilt.triangles(), options.backend);
  ASSERT_EQ(located.vertices.size(), mesh.positions.size());

  pipeline::SessionOptions without = options, with = options;
  without.grid = std::make_shared<const sampling::GridSamples>(kept);
  with.grid = std::make_shared<const sampling::GridSamples>(located);
  EditSession a(mesh, param, proxy, without), b(mesh, param, proxy, with);
  ASSERT_TRUE(a.grid_reused() && b.grid_reused());
  std::vector<glm::dvec3> moved = proxy.mesh.positions;
  for (glm::dvec3& p : moved) p.z += 0.1 * p.x;
  const std::vector<glm::dvec3> ea = a.edit(moved), eb = b.edit(moved);
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t v = 0; v < ea.size(); ++v) ASSERT_EQ(ea[v], eb[v]) << "first differing vertex " << v;
  double moved_most = 0;
  for (std::size_t v = 0; v < ea.size(); ++v)
    moved_most = std::max(moved_most, glm::length(ea[v] - mesh.positions[v]));
  EXPECT_GT(moved_most, 1e-3) << "the edit moved nothing";

  sampling::GridSamples bad = located;
  bad.vertices[5].triangle = 2 * 63 * 63;
  pipeline::SessionOptions bad_options = options;
  bad_options.grid = std::make_shared<const sampling::GridSamples>(bad);
  try {
    EditSession c(mesh, param, proxy, bad_options);
    FAIL() << "a kept vertex location outside the grid was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 5"), std::string::npos) << e.what();
  }
  bad = located;
  bad.vertices.pop_back();
  bad_options.grid = std::make_shared<const sampling::GridSamples>(bad);
  EXPECT_THROW(EditSession(mesh, param, proxy, bad_options), InputError);
}

}  // namespace
}  // namespace meshwave
