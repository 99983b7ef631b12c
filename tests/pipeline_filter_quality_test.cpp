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
#include <random>
#include <string>
#include <vector>

#include "gltf_io/asset.h"
#include "host/generate/generate.h"
#include "host/mesh/surface_change.h"
#include "host/pipeline/option_names.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
#include "host/synth/synthesize.h"
#include "host/wavelet/signal.h"
#include "tests/support/compare.h"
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
      std::printf("  largest move %.3g x diagonal\n", change.max_move / diagonal);
      EXPECT_LT(change.rms_move, 1e-3 * diagonal) << c.name << " " << preset;
      EXPECT_LT(change.max_move, 1e-3 * diagonal) << c.name << " " << preset;
      EXPECT_EQ(change.folded, 0u) << c.name << " " << preset;
    }
  }
}

// The tangent guard at the square's corners (SessionOptions::tangent_guard): where the cap's smooth
// border turns a quarter in uv, the positive lowpass slides the vertices
// along the surface. Keeping only the normal part of the change there is what
// brings smooth-details=3 under 1e-3 x diagonal; without it the corners move
// 1.66e-3 x diagonal (measured, CPU backend), mostly tangentially.
TEST(FilterQuality, TheTangentGuardKeepsACapsCornersOnItsSurface) {
  const Mesh cap = generate::spherical_cap(24, 72, 1.2);
  pipeline::SessionOptions off = options();
  off.tangent_guard.enabled = false;
  EditSession with(cap, options()), without(cap, off);
  const double diagonal = pipeline::bounding_box_diagonal(with.mesh().positions);
  const SurfaceChange kept = filtered(with, "smooth-details=3");
  std::vector<glm::dvec3> slid;
  const SurfaceChange plain = filtered(without, "smooth-details=3", &slid);
  std::printf("cap smooth-details=3: largest move %.3g x diagonal with the tangent guard, %.3g without\n",
              kept.max_move / diagonal, plain.max_move / diagonal);
  EXPECT_GT(plain.max_move, 1.3e-3 * diagonal);
  EXPECT_LT(kept.max_move, 0.6 * plain.max_move);
  // Without it, the largest move is mostly along the surface (the sphere's
  // normal is the position itself: the cap is on the unit sphere).
  std::size_t worst = 0;
  for (std::size_t v = 0; v < slid.size(); ++v)
    if (glm::length(slid[v] - cap.positions[v]) > glm::length(slid[worst] - cap.positions[worst])) worst = v;
  const glm::dvec3 move = slid[worst] - cap.positions[worst], normal = glm::normalize(cap.positions[worst]);
  EXPECT_GT(glm::length(move - glm::dot(move, normal) * normal), 2 * std::abs(glm::dot(move, normal)));
  // The proxy's edits are not touched: an edit's share of the result (the
  // result less the filter's own change) is the same with and without it.
  std::vector<glm::dvec3> lifted = with.proxy().mesh.positions;
  for (glm::dvec3& p : lifted) p.z += 0.05 * std::exp(-8 * (p.x * p.x + p.y * p.y));
  with.set_filter(synth::preset_filter("smooth-details=3"));
  without.set_filter(synth::preset_filter("smooth-details=3"));
  const std::vector<glm::dvec3> a = with.edit(lifted), a0 = with.edit(with.proxy().mesh.positions);
  const std::vector<glm::dvec3> b = without.edit(lifted), b0 = without.edit(without.proxy().mesh.positions);
  double largest = 0, edit = 0;
  for (std::size_t v = 0; v < a.size(); ++v) {
    largest = std::max(largest, glm::length((a[v] - a0[v]) - (b[v] - b0[v])));
    edit = std::max(edit, glm::length(a[v] - a0[v]));
  }
  EXPECT_GT(edit, 1e-2 * diagonal);
  EXPECT_LT(largest, 1e-9 * diagonal);
}

// The tangent guard where the mesh is finer than the grid (opt-in,
// TangentGuardOptions::fine_edge_cells = 3): mannequin-devil's dense regions
// (slivers down to 0.03 degrees). Without it the smoothing's tangential
// field, smooth at the grid's scale, shears the small triangles there:
// measured K = 1..3 folded 0.015 / 0.042 / 0.093 % of the faces and the
// roughness read x0.911 / x0.892 / x0.937 (K = 3 above K = 2); with it
// 0.015 / 0.012 / 0.042 % and x0.918 / x0.891 / x0.839.
TEST(FilterQuality, TheFineMeshTangentGuardLetsMannequinDevilSmoothMoreAsKGrows) {
  MESHWAVE_SHARED_DATA_OR_SKIP(path, "mannequin-devil.off");
  const io::Asset asset = io::load_asset(path);
  pipeline::SessionOptions fine = options(), off = options();
  fine.tangent_guard.fine_edge_cells = 3;
  off.tangent_guard.enabled = false;
  EditSession with(asset.meshes.at(0).mesh, fine), without(asset.meshes.at(0).mesh, off);
  const double diagonal = pipeline::bounding_box_diagonal(with.mesh().positions);
  std::vector<double> roughness;
  for (int k = 1; k <= 3; ++k) {
    const std::string preset = "smooth-details=" + std::to_string(k);
    const SurfaceChange change = filtered(with, preset);
    print("mannequin-devil", preset, change, diagonal);
    std::printf("  the tangent guard turned %zu of %zu vertices\n", with.tangent_guarded_vertices(),
                with.mesh().positions.size());
    EXPECT_GT(with.tangent_guarded_vertices(), 0u) << preset;
    // Under the Taubin anchor the issue sets for this mesh (0.86 %), and
    // under half of what the same filter folds without the guard at K = 3.
    EXPECT_LE(change.folded_share, 6e-4) << preset;
    EXPECT_LE(change.turned_share, 0.005) << preset;
    roughness.push_back(change.roughness_ratio);
    if (k == 3) {
      const SurfaceChange plain = filtered(without, preset);
      print("mannequin-devil without the tangent guard", preset, plain, diagonal);
      EXPECT_EQ(without.tangent_guarded_vertices(), 0u);
      EXPECT_LT(change.folded_share, 0.6 * plain.folded_share);
      EXPECT_LT(change.roughness_ratio, plain.roughness_ratio - 0.05);
    }
  }
  EXPECT_LT(roughness[0], 1.0);
  EXPECT_LT(roughness[1], roughness[0]);
  EXPECT_LT(roughness[2], roughness[1]);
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
    if (k == 3) {
      EXPECT_LT(left, 0.25) << preset;  // measured 0.21
    }
  }
}

TEST(FilterQuality, RealDiscs) {
  for (const char* name : {"mushroom.off", "nefertiti.off"}) {
    MESHWAVE_SHARED_DATA_OR_SKIP(path, name);
    const io::Asset asset = io::load_asset(path);
    EditSession s(asset.meshes.at(0).mesh, options());
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    std::vector<double> roughness;
    for (const std::string preset :
         {"smooth-details=1", "smooth-details=2", "smooth-details=3", "enhance-details=2"}) {
      const SurfaceChange change = filtered(s, preset);
      print(name, preset, change, diagonal);
      EXPECT_LE(change.folded_share, 1e-4) << name << " " << preset;
      EXPECT_LE(change.turned_share, 0.005) << name << " " << preset;
      if (preset.rfind("smooth-details=", 0) == 0) roughness.push_back(change.roughness_ratio);
    }
    // Smoothing never raises the roughness, and K = 2 and 3 lower it more
    // than K = 1 (measured: mushroom x0.989 / x0.969 / x0.971, nefertiti
    // x0.993 / x0.968 / x0.895; with the decimated cdf97 transform the
    // mushroom read x0.9994 / x1.003 / x1.051).
    ASSERT_EQ(roughness.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_LT(roughness[k], 1.0) << name << " smooth-details=" << k + 1;
    EXPECT_LT(roughness[1], roughness[0]) << name;
    EXPECT_LT(roughness[2], roughness[0]) << name;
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
    o.filter_transform = pipeline::FilterTransform::decimated;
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
  // The vertex reading is the subject: on the decimated transform, one
  // shift, the rounding reaches the neighbouring vertices' hats (the
  // stationary one rounds within 7 samples of the crease, well inside the
  // crease vertices' own hats, 16 samples wide).
  o.filter_transform = pipeline::FilterTransform::decimated;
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

// A cap of height 0.3 whose rim is a tanh step 0.012 wide at radius 0.8 of a
// unit disc, meshed as a polar grid whose rings are packed at the rim (24 of
// 44 rings in 0.7..0.9, 5e-3 apart, 0.03 along the steep wall; 160
// segments): locally refined toward a crease, finer than the grid across the
// rim and coarser along it. Smoothing must lower its curvature energy, more
// as K grows. Measured on this mesh with the filter's change summed over the
// grid samples that fall in each vertex's star: x0.88 at K = 2 and x0.97 at
// K = 3; read by quadrature: x0.79 and x0.57 (docs/FILTERS.md has the finer
// graded_rim.off: x0.98 / x1.60 before, x0.77 / x0.55 now).
// A polar grid (a centre vertex and one ring of `segments` vertices per
// radius) over a cap of height 0.3 whose rim is a tanh step `width` wide at
// radius 0.8.
Mesh polar_cap(const std::vector<double>& radii, uint32_t segments, double width) {
  auto place = [width](double x, double y) {
    return glm::dvec3(x, y, 0.15 * (1 - std::tanh((std::hypot(x, y) - 0.8) / width)));
  };
  Mesh m;
  m.positions.push_back(place(0, 0));
  for (double r : radii)
    for (uint32_t j = 0; j < segments; ++j) {
      const double a = 2 * std::numbers::pi * j / segments;
      m.positions.push_back(place(r * std::cos(a), r * std::sin(a)));
    }
  for (uint32_t j = 0; j < segments; ++j) m.triangles.push_back({0, 1 + j, 1 + (j + 1) % segments});
  for (uint32_t i = 0; i + 1 < radii.size(); ++i)
    for (uint32_t j = 0; j < segments; ++j) {
      const uint32_t a = 1 + i * segments + j, b = 1 + i * segments + (j + 1) % segments;
      m.triangles.push_back({a, a + segments, b + segments});
      m.triangles.push_back({a, b + segments, b});
    }
  return m;
}

Mesh graded_rim() {
  std::vector<double> radii;
  for (int i = 1; i <= 14; ++i) radii.push_back(0.7 * i / 15.0);
  for (int i = 0; i <= 24; ++i) radii.push_back(0.7 + 0.2 * i / 24.0);
  for (int i = 1; i <= 5; ++i) radii.push_back(0.9 + 0.1 * i / 5.0);
  return polar_cap(radii, 160, 0.012);
}

// An evenly meshed rounded rim (40 rings 0.025 apart, 96 segments, a step
// 0.03 wide): the decimated cdf97 projection rings across it, its rounded
// crest moving in while its flanks move out, and raises the roughness at
// K = 3 (measured x1.006); the stationary transform's positive lowpass
// lowers it at every K, more as K grows (x0.992 / x0.968 / x0.905).
TEST(FilterQuality, AnEvenlyMeshedRimIsSmoothedWithoutRinging) {
  std::vector<double> radii;
  for (int i = 1; i <= 40; ++i) radii.push_back(i / 40.0);
  const Mesh rim = polar_cap(radii, 96, 0.03);
  double stationary[3] = {0, 0, 0}, decimated = 0;
  {
    EditSession s(rim, options());
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    for (int k = 1; k <= 3; ++k) {
      const std::string preset = "smooth-details=" + std::to_string(k);
      const SurfaceChange change = filtered(s, preset);
      print("even rim", preset, change, diagonal);
      stationary[k - 1] = change.roughness_ratio;
      EXPECT_EQ(change.folded, 0u) << preset;
    }
  }
  {
    pipeline::SessionOptions o = options();
    o.filter_transform = pipeline::FilterTransform::decimated;
    EditSession s(rim, o);
    decimated = filtered(s, "smooth-details=3").roughness_ratio;
  }
  std::printf("even rim, smooth-details=3: roughness x%.4g stationary, x%.4g decimated\n", stationary[2],
              decimated);
  EXPECT_LT(stationary[0], 1.0);
  EXPECT_LT(stationary[1], stationary[0]);
  EXPECT_LT(stationary[2], stationary[1]);
  EXPECT_GT(decimated, stationary[2] + 0.05);
}

TEST(FilterQuality, AGradedRimIsSmoothedWithoutRipples) {
  EditSession s(graded_rim(), options());
  const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
  double previous = 1.0;
  for (int k = 2; k <= 3; ++k) {
    const std::string preset = "smooth-details=" + std::to_string(k);
    const SurfaceChange change = filtered(s, preset);
    print("graded rim", preset, change, diagonal);
    std::printf("  curvature energy x%.3g\n", change.curvature_energy_ratio);
    EXPECT_EQ(change.folded, 0u) << preset;
    EXPECT_LT(change.curvature_energy_ratio, previous) << preset;
    previous = change.curvature_energy_ratio;
  }
  EXPECT_LT(previous, 0.8);
}

// ---- the filters' gains against an independent expectation ------------------
//
// The filter stage as the edit session runs it on the samples (analyse: odd
// extension + DWT; the plan's gains; synthesise: inverse, middle, patch), on
// an N = 128 grid of a smooth saddle plus seeded noise (energy in every band),
// the proxy unmoved (so only g_M acts).
constexpr int kFilterN = 128;

std::vector<glm::dvec3> noisy_saddle() {
  std::mt19937 rng(test::seed(19));
  std::normal_distribution<double> noise(0.0, 0.003);
  std::vector<glm::dvec3> s(std::size_t(kFilterN) * kFilterN);
  for (int y = 0; y < kFilterN; ++y)
    for (int x = 0; x < kFilterN; ++x) {
      const double u = x / double(kFilterN - 1), v = y / double(kFilterN - 1);
      s[std::size_t(y) * kFilterN + x] =
          glm::dvec3(u + noise(rng), v + noise(rng), 0.2 * (u - 0.5) * (v - 0.5) + noise(rng));
    }
  return s;
}

std::vector<glm::dvec3> apply_filter(const std::vector<glm::dvec3>& samples, const std::string& family,
                                     const std::string& preset, wavelet::WaveletSignal* analysed = nullptr) {
  wavelet::SignalTransformOptions options;
  options.dwt.family = pipeline::parse_family(family);
  options.dwt.mode = wavelet::Mode::periodization;
  options.backend = Backend::cpu;
  wavelet::WaveletSignal signal = wavelet::analyse(samples, kFilterN, options);
  if (analysed) *analysed = signal;
  const auto layout = synth::SpectrumLayout::planar(uint32_t(signal.side), uint32_t(signal.levels));
  const auto plan = synth::uniform_plan(
      synth::resolve_global_gains(synth::preset_filter(preset), uint32_t(signal.levels)), layout, family);
  const std::vector<double> f = signal.coefficients;
  synth::synthesize_spectrum_cpu<double>(signal.coefficients, f, f, f, plan);
  std::vector<glm::dvec3> out(samples.size());
  wavelet::synthesise(out, signal, Backend::cpu);
  return out;
}

// Haar's details of levels 1..K are exactly the signal minus its 2^K x 2^K
// block averages, so with the odd extension (blocks aligned with the middle
// N x N, which starts at N / 2) a gain g on levels 1..K gives
//   s' = s + (g - 1) (r - P_K r),   r = s - B(s),
// B the bilinear interpolant of the four corners, P_K the block average:
// computed here without any wavelet code. enhance-details=2.5 scales levels
// 1..3 by 2.5; smooth-details=2 zeroes levels 1..2.
TEST(FilterKnownAnswer, HaarFiltersAreBlockAverageFormulas) {
  const std::vector<glm::dvec3> s = noisy_saddle();
  const int n = kFilterN;
  auto at = [&](const std::vector<glm::dvec3>& v, int x, int y) { return v[std::size_t(y) * n + x]; };
  std::vector<glm::dvec3> r(s.size());
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = x / double(n - 1), v = y / double(n - 1);
      const glm::dvec3 b = (1 - u) * (1 - v) * at(s, 0, 0) + u * (1 - v) * at(s, n - 1, 0) +
                           u * v * at(s, n - 1, n - 1) + (1 - u) * v * at(s, 0, n - 1);
      r[std::size_t(y) * n + x] = at(s, x, y) - b;
    }
  struct Case {
    const char* preset;
    int levels;
    double gain;
  };
  for (const Case c : {Case{"enhance-details=2.5", 3, 2.5}, Case{"smooth-details=2", 2, 0.0}}) {
    const int block = 1 << c.levels;
    std::vector<glm::dvec3> expected(s.size());
    for (int by = 0; by < n; by += block)
      for (int bx = 0; bx < n; bx += block) {
        glm::dvec3 mean(0.0);
        for (int y = by; y < by + block; ++y)
          for (int x = bx; x < bx + block; ++x) mean += at(r, x, y) / double(block * block);
        for (int y = by; y < by + block; ++y)
          for (int x = bx; x < bx + block; ++x) {
            const std::size_t i = std::size_t(y) * n + x;
            expected[i] = s[i] + (c.gain - 1) * (r[i] - mean);
          }
      }
    const std::vector<glm::dvec3> out = apply_filter(s, "haar", c.preset);
    const test::Comparison cmp = test::compare(expected, out, 1e-12, test::EuclideanDistance{});
    std::printf("haar %s: %s\n", c.preset, cmp.describe().c_str());
    EXPECT_TRUE(cmp.ok()) << c.preset << ": " << cmp.describe();
  }
}

// The default family (cdf97, biorthogonal: no block formula). Re-analysing
// the result the same way, the energy of each band of levels 1..K must be
// g^2 times the original's and every other detail band unchanged. (Not LL:
// the filter moves the four corner samples too, so the re-analysis subtracts
// another bilinear patch, which has no detail coefficients away from the
// border (4 vanishing moments) but changes LL: by 21 % and 49 % here.)
// Counted over the coefficients whose support lies inside the real samples
// (kMargin of their level's spacing from the border): the synthesis keeps the
// middle N x N and the re-analysis rebuilds the extension band, which moves
// energy between bands near the border (over the whole extended grid the
// kept bands changed by up to 56 %). Inside, measured at most 4.3e-10
// relative (level 4's bands, whose support comes nearest the border; the
// others 3e-14); the bound is 1e-7.
TEST(FilterKnownAnswer, Cdf97BandEnergiesScaleByTheGainSquared) {
  const std::vector<glm::dvec3> s = noisy_saddle();
  constexpr int kMargin = 3;
  auto energies = [](const wavelet::WaveletSignal& w) {
    std::vector<std::vector<double>> e(w.levels + 1, std::vector<double>(4, 0.0));
    const std::size_t plane = std::size_t(w.side) * w.side;
    for (int level = 1; level <= w.levels; ++level)
      for (int b = 0; b < 4; ++b) {
        const auto band = wavelet::Band(b);
        if (band == wavelet::Band::LL && level != w.levels) continue;
        const wavelet::BandRect rect = wavelet::band_rect(w.side, level, band);
        // Only coefficients whose support lies inside the real N x N samples
        // (away from the extension band, which synthesis drops and analysis
        // rebuilds): at most kMargin samples of level l's spacing from the border.
        const int step = 1 << level, lo = (w.resolution / 2 + kMargin * step) / step,
                  hi = (w.resolution / 2 + w.resolution - kMargin * step) / step;
        for (int c = 0; c < 3; ++c)
          for (int y = rect.y0 + lo; y < rect.y0 + std::min(hi, rect.size); ++y)
            for (int x = rect.x0 + lo; x < rect.x0 + std::min(hi, rect.size); ++x) {
              const double v = w.coefficients[c * plane + std::size_t(y) * w.side + x];
              e[level][b] += v * v;
            }
      }
    return e;
  };
  wavelet::SignalTransformOptions options;
  options.dwt.family = wavelet::Family::cdf97;
  options.dwt.mode = wavelet::Mode::periodization;
  options.backend = Backend::cpu;
  struct Case {
    const char* preset;
    int levels;
    double gain;
  };
  for (const Case c : {Case{"enhance-details=2.5", 3, 2.5}, Case{"smooth-details=2", 2, 0.0}}) {
    wavelet::WaveletSignal before;
    const std::vector<glm::dvec3> out = apply_filter(s, "cdf97", c.preset, &before);
    const auto e0 = energies(before);
    const auto e1 = energies(wavelet::analyse(out, kFilterN, options));
    double worst_scaled = 0, worst_kept = 0;
    int scaled_bands = 0, kept_bands = 0;
    for (int level = 1; level <= before.levels; ++level)
      for (int b = 0; b < 4; ++b) {
        if (e0[level][b] == 0 || wavelet::Band(b) == wavelet::Band::LL) continue;
        const bool scaled = level <= c.levels;
        const double expected = scaled ? c.gain * c.gain * e0[level][b] : e0[level][b];
        // Relative to the band's own energy (zeroed bands: to the original's).
        const double error = std::abs(e1[level][b] - expected) / e0[level][b];
        std::printf("cdf97 %s level %d band %s: energy %.4g -> %.4g (expected %.4g)\n", c.preset, level,
                    wavelet::to_string(wavelet::Band(b)), e0[level][b], e1[level][b], expected);
        double& worst = scaled ? worst_scaled : worst_kept;
        if (!(error <= worst)) worst = error;  // NaN sticks
        ++(scaled ? scaled_bands : kept_bands);
      }
    std::printf("cdf97 %s: worst relative energy error %.3g (%d scaled bands), %.3g (%d other bands)\n",
                c.preset, worst_scaled, scaled_bands, worst_kept, kept_bands);
    EXPECT_EQ(scaled_bands, 3 * c.levels) << c.preset;
    EXPECT_EQ(kept_bands, 3 * (before.levels - c.levels)) << c.preset;  // the coarser levels' details
    EXPECT_LE(worst_scaled, 1e-7) << c.preset;
    EXPECT_LE(worst_kept, 1e-7) << c.preset;
  }
}

}  // namespace
}  // namespace meshwave
