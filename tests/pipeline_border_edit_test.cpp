// Edits stay local at the border (issue 15; DESIGN.md §5-7, host/wavelet/signal.h):
// moving one boundary proxy vertex must disturb the far field no more than
// moving an interior one does (within kBorderFactor), for every filter preset
// and every wavelet family, with the odd extension; the Coons residual, kept
// for comparison, must fail the same measure (so the measure can fail).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <memory>
#include <vector>

#include "gltf_io/asset.h"
#include "host/generate/generate.h"
#include "host/pipeline/session.h"
#include "host/synth/filter.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using pipeline::EditSession;

// The far field of a border edit may exceed an interior edit's by at most
// this factor, plus an absolute floor for what float rounding leaves
// (relative to the bounding-box diagonal).
constexpr double kBorderFactor = 10.0;
constexpr double kFloor = 1e-6;
constexpr double kFarDistance = 0.15;  // uv distance from the moved vertex's proxy ring

struct FarField {
  double rms = 0;
  std::size_t vertices = 0;
};

// Where distances are measured: in the parameterization's uv (the issue's
// measure), or in the sampling grid's index space, where the transform works
// and its filters' reach is a number of samples (the same as uv for regular
// sampling; under adaptive sampling, uniform on the surface).
enum class Distances { uv, grid };

// Moves proxy vertex `moved` by `lift` along z and measures the RMS move of
// the mesh's vertices farther than kFarDistance from its proxy ring,
// against the same filter with the proxy unmoved (a filter that changes f_M
// moves the whole mesh; only the edit's own spread is measured).
FarField far_field(EditSession& s, uint32_t moved, double lift, Distances distances = Distances::uv) {
  const auto& proxy = s.proxy();
  const std::vector<glm::dvec2> grid = s.vertex_grid_coordinates();
  const std::vector<glm::dvec2>& uv = distances == Distances::uv ? s.parameterization().uv : grid;
  auto at = [&](uint32_t proxy_vertex) { return uv[proxy.original_vertex[proxy_vertex]]; };
  double reach = 0;  // radius of the proxy triangles around the vertex
  for (const glm::uvec3& t : proxy.mesh.triangles)
    if (t.x == moved || t.y == moved || t.z == moved)
      for (int k = 0; k < 3; ++k) reach = std::max(reach, glm::length(at(t[k]) - at(moved)));
  std::vector<glm::dvec3> positions = proxy.mesh.positions;
  const std::vector<glm::dvec3> still = s.edit(positions);
  positions[moved].z += lift;
  const std::vector<glm::dvec3> out = s.edit(positions);
  FarField f;
  double squares = 0;
  for (std::size_t v = 0; v < out.size(); ++v) {
    if (glm::length(uv[v] - at(moved)) <= reach + kFarDistance) continue;
    const double d = glm::length(out[v] - still[v]);
    squares += d * d;
    ++f.vertices;
  }
  f.rms = f.vertices ? std::sqrt(squares / double(f.vertices)) : 0.0;
  return f;
}

// A proxy vertex on the middle of the square's bottom side (or, where the
// decimation kept none there but the corners, of the first other side that
// has one), and the one nearest the centre.
void pick_vertices(const EditSession& s, uint32_t& border, uint32_t& interior) {
  const auto& uv = s.proxy().uv;
  double best_interior = 1e9;
  for (uint32_t i = 0; i < uv.size(); ++i) {
    const double di = glm::length(uv[i] - glm::dvec2(0.5));
    if (di < best_interior) best_interior = di, interior = i;
  }
  // Sides as (coordinate that is fixed, its value): bottom, left, top, right.
  const std::pair<int, double> sides[] = {{1, 0.0}, {0, 0.0}, {1, 1.0}, {0, 1.0}};
  for (const auto& [fixed, value] : sides) {
    double best_border = 1e9;
    for (uint32_t i = 0; i < uv.size(); ++i) {
      const double db = std::abs(uv[i][fixed] - value) < 1e-9 ? std::abs(uv[i][1 - fixed] - 0.5) : 1e9;
      if (db < best_border) best_border = db, border = i;
    }
    if (best_border < 0.4) return;
  }
  FAIL() << "no proxy vertex on a side of the square but its corners";
}

struct Case {
  FarField border, interior;
};

Case measure(EditSession& s, double lift, Distances distances = Distances::uv) {
  uint32_t border = 0, interior = 0;
  pick_vertices(s, border, interior);
  return {far_field(s, border, lift, distances), far_field(s, interior, lift, distances)};
}

pipeline::SessionOptions options_for(const std::string& wavelet, wavelet::BoundaryHandling boundary) {
  pipeline::SessionOptions options;
  options.backend = Backend::cpu;
  options.sampling.resolution = 128;
  options.sampling.mode = sampling::SamplingMode::regular;
  options.proxy.target_vertices = 200;
  options.wavelet = wavelet;
  options.boundary = boundary;
  options.fold_repair.enabled = false;  // the synthesis itself is measured
  return options;
}

const std::vector<std::string> kPresets = {"smooth-deformation", "smooth-deformation=4", "enhance-details=2",
                                           "smooth-details=2"};

TEST(BorderEdit, FarFieldOfABorderEditIsNoWorseThanAnInteriorOneForEveryFamilyAndPreset) {
  const Mesh disc = generate::bumpy_disc(40, 120, 10, 3);
  const double lift = 0.2;
  for (const char* family : {"haar", "db2", "db3", "db4", "cdf97"}) {
    EditSession s(disc, options_for(family, wavelet::BoundaryHandling::odd_extension));
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    for (const std::string& preset : kPresets) {
      s.set_filter(synth::preset_filter(preset));
      const Case c = measure(s, lift);
      std::printf("%s %s: far RMS border %.3g, interior %.3g (%zu, %zu vertices)\n", family, preset.c_str(),
                  c.border.rms, c.interior.rms, c.border.vertices, c.interior.vertices);
      ASSERT_GT(c.border.vertices, 1000u);
      EXPECT_LE(c.border.rms, kBorderFactor * c.interior.rms + kFloor * diagonal) << family << " " << preset;
    }
  }
}

TEST(BorderEdit, TheCoonsResidualSpreadsABorderEditSoTheMeasureCanFail) {
  const Mesh disc = generate::bumpy_disc(40, 120, 10, 3);
  EditSession s(disc, options_for("cdf97", wavelet::BoundaryHandling::coons_residual));
  const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
  const Case c = measure(s, 0.2);
  std::printf("coons cdf97 smooth-deformation: far RMS border %.3g, interior %.3g\n", c.border.rms,
              c.interior.rms);
  EXPECT_GT(c.border.rms, kBorderFactor * c.interior.rms + kFloor * diagonal);
}

// Every disc of ../shared/data, every family and preset (regular sampling:
// the border treatment does not depend on where the samples sit), with the
// proxy a user gets (1 % of the vertices).
TEST(BorderEdit, EveryRealDiscEveryFamilyAndPreset) {
  struct Disc {
    const char* file;
    int mesh;
  };
  const Disc discs[] = {{"mushroom.off", 0},
                        {"nefertiti.off", 0},
                        {"mannequin-devil.off", 0},
                        {"SheenCloth/SheenCloth.gltf", 0},
                        {"SimpleSparseAccessor.gltf", 0},
                        {"MorphPrimitivesTest.glb", 0},
                        {"TransmissionTest.glb", 0}};
  for (const Disc& disc : discs) {
    MESHWAVE_SHARED_DATA_OR_SKIP(path, disc.file);
    const io::Asset asset = io::load_asset(path);
    const Mesh& mesh = asset.meshes.at(disc.mesh).mesh;
    for (const char* family : {"haar", "db2", "db3", "db4", "cdf97"}) {
      pipeline::SessionOptions options = options_for(family, wavelet::BoundaryHandling::odd_extension);
      options.proxy.target_vertices = 0;
      EditSession s(mesh, options);
      const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
      for (const std::string& preset : kPresets) {
        s.set_filter(synth::preset_filter(preset));
        const Case c = measure(s, 0.05 * diagonal);
        if (std::string(family) == "cdf97")
          std::printf("%s %s: far RMS border %.3g, interior %.3g (%zu, %zu vertices; diagonal %.3g)\n",
                      disc.file, preset.c_str(), c.border.rms, c.interior.rms, c.border.vertices,
                      c.interior.vertices, diagonal);
        EXPECT_LE(c.border.rms, kBorderFactor * c.interior.rms + kFloor * diagonal)
            << disc.file << " " << family << " " << preset;
      }
    }
  }
}

// Adaptive sampling on generated discs of the kinds the real ones are (a
// bumpy disc, a deep cap whose border the map stretches like the mushroom's
// skirt, a disc with slivers), the far field
// measured in the grid's index space, where the filter's reach is a number
// of samples: under adaptive sampling a uv distance near a stretched border
// spans few samples (docs/FOURIER.md), so uv is not the space locality is
// defined in. Runs without ../shared.
TEST(BorderEdit, GeneratedDiscsUnderAdaptiveSamplingInTheGridsSpace) {
  struct Generated {
    const char* name;
    Mesh mesh;
  };
  const Generated discs[] = {{"bumpy disc", generate::bumpy_disc(40, 120, 10, test::seed(21))},
                             {"deep spherical cap", generate::spherical_cap(24, 72, 0.8 * 3.14159265358979)},
                             {"sliver disc", generate::sliver_disc(16, 48, 40, test::seed(22))}};
  for (const Generated& disc : discs) {
    SCOPED_TRACE(disc.name);
    pipeline::SessionOptions options = options_for("cdf97", wavelet::BoundaryHandling::odd_extension);
    options.sampling.mode = sampling::SamplingMode::adaptive;
    EditSession s(disc.mesh, options);
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    const Case g = measure(s, 0.05 * diagonal, Distances::grid);
    const Case u = measure(s, 0.05 * diagonal);
    std::printf("%s: far RMS in the grid border %.3g, interior %.3g (in uv %.3g, %.3g; diagonal %.3g)\n",
                disc.name, g.border.rms, g.interior.rms, u.border.rms, u.interior.rms, diagonal);
    EXPECT_GT(g.border.vertices, 0u) << disc.name;
    EXPECT_LE(g.border.rms, kBorderFactor * g.interior.rms + kFloor * diagonal) << disc.name;
  }
}

// The default session (adaptive sampling) on the OFF discs.
TEST(BorderEdit, RealDiscsWithTheDefaultFilterAndAdaptiveSampling) {
  for (const char* name : {"mushroom.off", "nefertiti.off", "mannequin-devil.off"}) {
    MESHWAVE_SHARED_DATA_OR_SKIP(path, name);
    const io::Asset asset = io::load_asset(path);
    pipeline::SessionOptions options = options_for("cdf97", wavelet::BoundaryHandling::odd_extension);
    options.sampling.mode = sampling::SamplingMode::adaptive;
    EditSession s(asset.meshes.at(0).mesh, options);
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    const Case c = measure(s, 0.05 * diagonal);
    const Case g = measure(s, 0.05 * diagonal, Distances::grid);
    std::printf("%s: far RMS border %.3g, interior %.3g in uv; %.3g and %.3g in the grid (diagonal %.3g)\n",
                name, c.border.rms, c.interior.rms, g.border.rms, g.interior.rms, diagonal);
    EXPECT_LE(c.border.rms, kBorderFactor * c.interior.rms + kFloor * diagonal) << name;
    EXPECT_LE(g.border.rms, kBorderFactor * g.interior.rms + kFloor * diagonal) << name;
  }
}

}  // namespace
}  // namespace meshwave
