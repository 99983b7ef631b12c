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

#include "host/generate/generate.h"
#include "host/mesh/io.h"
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

// Moves proxy vertex `moved` by `lift` along z and measures the RMS move of
// the mesh's vertices farther than kFarDistance in uv from its proxy ring,
// against the same filter with the proxy unmoved (a filter that changes f_M
// moves the whole mesh; only the edit's own spread is measured).
FarField far_field(EditSession& s, uint32_t moved, double lift) {
  const auto& proxy = s.proxy();
  double reach = 0;  // uv radius of the proxy triangles around the vertex
  for (const glm::uvec3& t : proxy.mesh.triangles)
    if (t.x == moved || t.y == moved || t.z == moved)
      for (int k = 0; k < 3; ++k) reach = std::max(reach, glm::length(proxy.uv[t[k]] - proxy.uv[moved]));
  std::vector<glm::dvec3> positions = proxy.mesh.positions;
  const std::vector<glm::dvec3> still = s.edit(positions);
  positions[moved].z += lift;
  const std::vector<glm::dvec3> out = s.edit(positions);
  FarField f;
  double squares = 0;
  const auto& uv = s.parameterization().uv;
  for (std::size_t v = 0; v < out.size(); ++v) {
    if (glm::length(uv[v] - proxy.uv[moved]) <= reach + kFarDistance) continue;
    const double d = glm::length(out[v] - still[v]);
    squares += d * d;
    ++f.vertices;
  }
  f.rms = f.vertices ? std::sqrt(squares / double(f.vertices)) : 0.0;
  return f;
}

// A proxy vertex on the middle of the square's bottom side, and the one
// nearest the centre.
void pick_vertices(const EditSession& s, uint32_t& border, uint32_t& interior) {
  const auto& uv = s.proxy().uv;
  double best_border = 1e9, best_interior = 1e9;
  for (uint32_t i = 0; i < uv.size(); ++i) {
    const double db = uv[i].y < 1e-9 ? std::abs(uv[i].x - 0.5) : 1e9;
    const double di = glm::length(uv[i] - glm::dvec2(0.5));
    if (db < best_border) best_border = db, border = i;
    if (di < best_interior) best_interior = di, interior = i;
  }
  ASSERT_LT(best_border, 0.4) << "no proxy vertex on the bottom side";
}

struct Case {
  FarField border, interior;
};

Case measure(EditSession& s, double lift) {
  uint32_t border = 0, interior = 0;
  pick_vertices(s, border, interior);
  return {far_field(s, border, lift), far_field(s, interior, lift)};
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
    const Asset asset = load_asset(path);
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

// The default session (adaptive sampling) on the OFF discs.
TEST(BorderEdit, RealDiscsWithTheDefaultFilterAndAdaptiveSampling) {
  for (const char* name : {"mushroom.off", "nefertiti.off", "mannequin-devil.off"}) {
    MESHWAVE_SHARED_DATA_OR_SKIP(path, name);
    const Asset asset = load_asset(path);
    pipeline::SessionOptions options = options_for("cdf97", wavelet::BoundaryHandling::odd_extension);
    options.sampling.mode = sampling::SamplingMode::adaptive;
    EditSession s(asset.meshes.at(0).mesh, options);
    const double diagonal = pipeline::bounding_box_diagonal(s.mesh().positions);
    const Case c = measure(s, 0.05 * diagonal);
    std::printf("%s: far RMS border %.3g, interior %.3g (diagonal %.3g)\n", name, c.border.rms,
                c.interior.rms, diagonal);
    EXPECT_LE(c.border.rms, kBorderFactor * c.interior.rms + kFloor * diagonal) << name;
  }
}

}  // namespace
}  // namespace meshwave
