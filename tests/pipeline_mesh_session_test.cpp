// Editing closed, higher-genus and multi-part meshes (host/pipeline/mesh_session.h):
// identity and translation edits, the welded proxy, the seam bound after
// filters and proxy edits, parts too small to filter, and both backends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <map>
#include <memory>
#include <set>

#include "gltf_io/asset.h"
#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/mesh/cut.h"
#include "host/mesh/surface_change.h"
#include "host/mesh/topology.h"
#include "host/pipeline/mesh_session.h"
#include "host/synth/filter.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using pipeline::MeshSession;

std::unique_ptr<MeshSession> open(const Mesh& mesh, Backend backend, uint32_t resolution = 64,
                                  const pipeline::MeshPartsOptions& parts = {}, bool fold_repair = true,
                                  bool tangent_guard = true) {
  pipeline::SessionOptions options;
  options.fold_repair.enabled = fold_repair;
  options.tangent_guard.enabled = tangent_guard;
  options.backend = backend;
  options.sampling.resolution = resolution;
  pipeline::PreparedMesh prepared = pipeline::cut_parts(mesh, resolution, parts);
  pipeline::parameterize_parts(prepared, options.param, options.proxy);
  return std::make_unique<MeshSession>(mesh, std::move(prepared), options, parts);
}

// The largest vertex distance (+inf when a position is NaN; tests/support/compare.h).
double max_error(std::span<const glm::dvec3> a, std::span<const glm::dvec3> b) {
  return test::compare(a, b, 0.0, test::EuclideanDistance{}).max_error;
}

struct Kind {
  const char* name;
  Mesh mesh;
};
std::vector<Kind> kinds() {
  return {{"sphere", generate::uv_sphere(40, 64, 6, 3)}, {"torus", generate::torus(96, 40, 1.0, 0.4, 0.08)},
          {"double torus", generate::double_torus(10)},  {"sharp cube", generate::sharp_cube(16)},
          {"annulus", generate::annulus(16, 96)},        {"pants", generate::pants(40, 64)}};
}

// Angle between the normals of the two faces of each interior edge.
std::map<std::pair<uint32_t, uint32_t>, double> dihedral(const Mesh& mesh,
                                                         std::span<const glm::dvec3> positions) {
  std::map<std::pair<uint32_t, uint32_t>, std::vector<glm::dvec3>> normals;
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 n =
        glm::normalize(glm::cross(positions[t.y] - positions[t.x], positions[t.z] - positions[t.x]));
    for (int k = 0; k < 3; ++k)
      normals[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}].push_back(n);
  }
  std::map<std::pair<uint32_t, uint32_t>, double> angle;
  for (const auto& [e, n] : normals)
    if (n.size() == 2) angle[e] = std::acos(std::clamp(glm::dot(n[0], n[1]), -1.0, 1.0));
  return angle;
}

struct SeamFigures {
  double seam_max = 0, away_max = 0, seam_p90 = 0, away_p90 = 0;
  std::size_t seam_edges = 0;
};

// The change of the dihedral angles across the seam edges against the edges
// away from the seam (part 0 of a one-part mesh).
SeamFigures seam_figures(const MeshSession& session, std::span<const glm::dvec3> after) {
  const Mesh& mesh = session.mesh();
  const auto before_angles = dihedral(mesh, mesh.positions), after_angles = dihedral(mesh, after);
  std::set<std::pair<uint32_t, uint32_t>> seam;
  for (const glm::uvec2& e : session.prepared().parts[0].cut.seam) seam.insert({e.x, e.y});
  std::vector<double> on, off;
  for (const auto& [e, a] : before_angles) {
    const double change = std::abs(after_angles.at(e) - a);
    (seam.count(e) ? on : off).push_back(change);
  }
  auto p90 = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::size_t(0.9 * (v.size() - 1))];
  };
  SeamFigures f;
  f.seam_edges = on.size();
  EXPECT_GT(on.size(), 0u) << "no seam edge to measure";
  f.seam_max = on.empty() ? 0 : *std::max_element(on.begin(), on.end());
  f.away_max = off.empty() ? 0 : *std::max_element(off.begin(), off.end());
  f.seam_p90 = p90(on), f.away_p90 = p90(off);
  return f;
}

// cut_parts cuts a mesh that is its own only part with the manifold check's
// edge table, and a mesh with a vertex no triangle uses (renumbered by
// split_parts) with the part's own: both give the cut of the part alone.
TEST(MeshParts, TheKeptEdgeTableCutsOnlyAMeshThatIsItsOwnPart) {
  const Mesh sphere = generate::uv_sphere(16, 24, 5, 3);
  Mesh with_unused = sphere;
  with_unused.positions.insert(with_unused.positions.begin(), glm::dvec3(9.0));  // vertex 0, used by none
  for (auto& t : with_unused.triangles) t += glm::uvec3(1);
  const DiscCut alone = cut_to_disc(sphere);
  for (const Mesh* mesh : {&sphere, static_cast<const Mesh*>(&with_unused)}) {
    const pipeline::PreparedMesh prepared = pipeline::cut_parts(*mesh, 64, {});
    ASSERT_EQ(prepared.parts.size(), 1u);
    const DiscCut& cut = prepared.parts[0].cut;
    EXPECT_TRUE(cut.was_cut);
    EXPECT_EQ(cut.disc.triangles, alone.disc.triangles);
    EXPECT_EQ(cut.disc.positions, alone.disc.positions);
    EXPECT_EQ(cut.original_of, alone.original_of);
    EXPECT_EQ(cut.seam_edges, alone.seam_edges);
  }
}

class MeshSessionTest : public test::GpuTest {};

// A part known to be a disc as it is (MeshPartsOptions::known_disc, what an edit from the
// prepare cache says) is taken as its own disc, uncut: the same parts, maps and cut as the
// edge table finds. Only the parts the hook names skip the cut: on a mesh of a disc and a
// sphere, a hook naming the disc leaves the sphere cut as before.
TEST(MeshParts, AKnownDiscIsItsOwnCut) {
  const Mesh disc = generate::bumpy_disc(12, 60, 5, 3);
  Mesh sphere = generate::uv_sphere(20, 32, 6, 3);
  for (auto& p : sphere.positions) p += glm::dvec3(4, 0, 0);
  for (const Mesh& mesh : {disc, generate::concatenate({disc, sphere})}) {
    const pipeline::PreparedMesh plain = pipeline::cut_parts(mesh, 64, {});
    pipeline::MeshPartsOptions known;
    std::vector<std::size_t> asked;
    known.known_disc = [&](std::size_t part, const Mesh& part_mesh) {
      asked.push_back(part);
      return part == 0 && part_mesh.triangles.size() == disc.triangles.size();
    };
    const pipeline::PreparedMesh fast = pipeline::cut_parts(mesh, 64, known);
    ASSERT_EQ(fast.parts.size(), plain.parts.size());
    EXPECT_EQ(fast.editable_vertices, plain.editable_vertices);
    for (std::size_t k = 0; k < plain.parts.size(); ++k) {
      const pipeline::PreparedPart &a = plain.parts[k], &b = fast.parts[k];
      EXPECT_EQ(b.part.mesh.positions, a.part.mesh.positions) << "part " << k;
      EXPECT_EQ(b.part.mesh.triangles, a.part.mesh.triangles) << "part " << k;
      EXPECT_EQ(b.part.vertex_of, a.part.vertex_of) << "part " << k;
      EXPECT_EQ(b.part.triangle_of, a.part.triangle_of) << "part " << k;
      EXPECT_EQ(b.cut.was_cut, a.cut.was_cut) << "part " << k;
      EXPECT_EQ(b.cut.disc.triangles, a.cut.disc.triangles) << "part " << k;
      EXPECT_EQ(b.cut.disc.positions, a.cut.disc.positions) << "part " << k;
      EXPECT_EQ(b.cut.original_of, a.cut.original_of) << "part " << k;
      EXPECT_EQ(b.cut.genus, a.cut.genus) << "part " << k;
      EXPECT_EQ(b.cut.boundary_loops, a.cut.boundary_loops) << "part " << k;
      EXPECT_EQ(b.resolution, a.resolution) << "part " << k;
    }
    EXPECT_FALSE(asked.empty()) << "cut_parts never asked the hook";
  }
}

TEST_F(MeshSessionTest, IdentityAndTranslationOnEveryKind) {
  for (const Kind& kind : kinds()) {
    auto session = open(kind.mesh, Backend::cpu);
    const double diagonal = pipeline::bounding_box_diagonal(kind.mesh.positions);
    const Mesh& proxy = session->proxy();
    // The welded proxy closes up as the mesh does.
    const TopologyReport mesh_topology = topology(kind.mesh), proxy_topology = topology(proxy);
    EXPECT_EQ(proxy_topology.boundary_loops, mesh_topology.boundary_loops) << kind.name;
    EXPECT_EQ(proxy_topology.genus, mesh_topology.genus) << kind.name;
    const std::vector<glm::dvec3> same =
        session->edit(proxy.positions, synth::preset_filter("smooth-deformation"));
    EXPECT_LE(max_error(same, kind.mesh.positions), 1e-5 * diagonal) << kind.name;
    std::vector<glm::dvec3> moved = proxy.positions, expected = kind.mesh.positions;
    const glm::dvec3 shift(0.3, -0.2, 0.1);
    for (auto& p : moved) p += shift;
    for (auto& p : expected) p += shift;
    const std::vector<glm::dvec3> shifted = session->edit(moved);
    EXPECT_LE(max_error(shifted, expected), 1e-4 * diagonal) << kind.name;
    std::printf("%-13s proxy %5zu V (mesh %6zu), identity %.2g, translation %.2g (x diagonal)\n", kind.name,
                proxy.positions.size(), kind.mesh.positions.size(),
                max_error(same, kind.mesh.positions) / diagonal, max_error(shifted, expected) / diagonal);
  }
}

// The tangent guard (docs/FILTERS.md) acts on parts that were not cut: a cut
// part's square sides are its seam, inside the surface.
TEST_F(MeshSessionTest, TheTangentGuardActsOnUncutPartsOnly) {
  const auto closed = open(generate::sharp_cube(16), Backend::cpu, 128);
  const auto disc = open(generate::spherical_cap(24, 72, 1.2), Backend::cpu, 128);
  ASSERT_TRUE(closed->prepared().parts.at(0).cut.was_cut);
  ASSERT_FALSE(disc->prepared().parts.at(0).cut.was_cut);
  closed->edit(closed->proxy().positions, synth::preset_filter("smooth-details=3"));
  disc->edit(disc->proxy().positions, synth::preset_filter("smooth-details=3"));
  EXPECT_EQ(closed->tangent_guarded_vertices(), 0u);
  EXPECT_GT(disc->tangent_guarded_vertices(), 0u);
  EXPECT_EQ(disc->tangent_guarded_vertices(), disc->part_session(0)->tangent_guarded_vertices());
}

TEST_F(MeshSessionTest, NoCreaseAlongTheSeamAfterFiltersAndProxyEdits) {
  for (const Kind& kind : kinds()) {
    // Without the fold guard and the tangent guard (neither is linear), so
    // that the known answer below holds.
    auto session = open(kind.mesh, Backend::cpu, 128, {}, false, false);
    std::vector<glm::dvec3> smoothed;
    for (const char* preset : {"smooth-details=3", "enhance-details=2"}) {
      const std::vector<glm::dvec3> out =
          session->edit(session->proxy().positions, synth::preset_filter(preset));
      const SeamFigures f = seam_figures(*session, out);
      std::printf(
          "%-13s %-18s seam edges %4zu: dihedral change max %.3g p90 %.3g | away max %.3g p90 %.3g (rad)\n",
          kind.name, preset, f.seam_edges, f.seam_max, f.seam_p90, f.away_max, f.away_p90);
      EXPECT_LE(f.seam_max, f.away_max) << kind.name << " " << preset;
      EXPECT_LE(f.seam_p90, 2.0 * f.away_p90 + 1e-6) << kind.name << " " << preset;
      if (smoothed.empty()) {
        smoothed = out;
        continue;
      }
      // Known answer: smooth-details=3 is (0 - 1) D and enhance-details=2 is
      // (2 - 1) D on the same three finest levels, so their displacements are opposite,
      // the seam blend included (it is linear).
      double rms_sum = 0, rms_smooth = 0;
      for (std::size_t v = 0; v < out.size(); ++v) {
        const glm::dvec3 ds = smoothed[v] - kind.mesh.positions[v], de = out[v] - kind.mesh.positions[v];
        rms_sum += glm::dot(ds + de, ds + de), rms_smooth += glm::dot(ds, ds);
      }
      EXPECT_GT(rms_smooth, 0) << kind.name;
      EXPECT_LE(std::sqrt(rms_sum), 0.02 * std::sqrt(rms_smooth)) << kind.name;
    }
    // A smooth twist of the proxy about z.
    std::vector<glm::dvec3> twisted = session->proxy().positions;
    for (auto& p : twisted) {
      const double a = 0.5 * p.z, c = std::cos(a), s = std::sin(a);
      p = glm::dvec3(c * p.x - s * p.y, s * p.x + c * p.y, p.z);
    }
    const std::vector<glm::dvec3> out = session->edit(twisted, synth::preset_filter("smooth-deformation"));
    const SeamFigures f = seam_figures(*session, out);
    std::printf(
        "%-13s %-18s seam edges %4zu: dihedral change max %.3g p90 %.3g | away max %.3g p90 %.3g (rad)\n",
        kind.name, "twist", f.seam_edges, f.seam_max, f.seam_p90, f.away_max, f.away_p90);
    EXPECT_LE(f.seam_max, f.away_max) << kind.name << " twist";
    EXPECT_LE(f.seam_p90, 2.0 * f.away_p90 + 1e-6) << kind.name << " twist";
  }
}

TEST_F(MeshSessionTest, BothBackendsAgreeOnAClosedMesh) {
  const Mesh torus = generate::torus(96, 40, 1.0, 0.4, 0.08);
  auto cpu = open(torus, Backend::cpu), gpu = open(torus, Backend::gpu);
  ASSERT_EQ(cpu->proxy().positions, gpu->proxy().positions);
  std::vector<glm::dvec3> moved = cpu->proxy().positions;
  for (auto& p : moved) p.z += 0.2 * std::exp(-4 * (p.x - 1) * (p.x - 1) - 4 * p.y * p.y);
  const synth::Filter filter = synth::preset_filter("enhance-details=2");
  const auto a = cpu->edit(moved, filter), b = gpu->edit(moved, filter);
  const double diagonal = pipeline::bounding_box_diagonal(torus.positions);
  const test::Comparison d = test::compare(a, b, 1e-4 * diagonal, test::EuclideanDistance{});
  EXPECT_TRUE(d.ok()) << d.describe();
  EXPECT_LE(d.mean_error, 1e-5 * diagonal) << d.describe();
}

TEST_F(MeshSessionTest, SeveralPartsEachOnItsOwnAndSmallPartsFollowTheirProxy) {
  Mesh sphere = generate::uv_sphere(40, 64, 6, 3), cube = generate::sharp_cube(1);
  for (auto& p : cube.positions) p += glm::dvec3(3, 0, 0);
  Mesh torus = generate::torus(48, 20, 1.0, 0.4, 0.08);
  for (auto& p : torus.positions) p += glm::dvec3(-3, 0, 0);
  const Mesh all = generate::concatenate({sphere, cube, torus});
  auto session = open(all, Backend::cpu, 128);
  const auto& parts = session->prepared().parts;
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].action, pipeline::PartAction::edited);
  EXPECT_EQ(parts[1].action, pipeline::PartAction::follows_proxy);
  EXPECT_EQ(parts[2].action, pipeline::PartAction::edited);
  // Grids follow the area: the torus (area 15.8 x 0.4^2 ... smaller) gets a smaller or equal side.
  EXPECT_LE(parts[2].resolution, parts[0].resolution);
  EXPECT_GE(parts[2].resolution, 64u);
  // A filter leaves the cube as it is and changes the others.
  const auto filtered = session->edit(session->proxy().positions, synth::preset_filter("smooth-details=2"));
  for (uint32_t v : parts[1].part.vertex_of) EXPECT_EQ(filtered[v], all.positions[v]);
  EXPECT_GT(max_error(filtered, all.positions), 1e-3);
  // Moving the cube's proxy vertices moves the cube exactly; the other parts stay.
  std::vector<glm::dvec3> moved = session->proxy().positions;
  std::vector<char> is_cube(moved.size(), 0);
  for (std::size_t i = 0; i < moved.size(); ++i)
    if (session->proxy_vertices()[i].part == 1) moved[i] += glm::dvec3(0, 0, 1), is_cube[i] = 1;
  const auto out = session->edit(moved, synth::preset_filter("smooth-deformation"));
  for (uint32_t v : parts[1].part.vertex_of) EXPECT_EQ(out[v], all.positions[v] + glm::dvec3(0, 0, 1));
  for (uint32_t v : parts[0].part.vertex_of) EXPECT_LE(glm::length(out[v] - all.positions[v]), 1e-9);
  // --part 2 only: the sphere stays and has no proxy vertices.
  pipeline::MeshPartsOptions only;
  only.only_part = 2;
  auto one = open(all, Backend::cpu, 64, only);
  EXPECT_EQ(one->prepared().parts[0].action, pipeline::PartAction::not_selected);
  ASSERT_FALSE(one->proxy_vertices().empty());
  for (const auto& pv : one->proxy_vertices()) EXPECT_EQ(pv.part, 2u);
}

TEST_F(MeshSessionTest, ClosedMeshesOfSharedData) {
  std::size_t found = 0;
  for (const char* name : {"bunny00.off", "Duck.glb", "Fox.glb"}) {
    const auto path = test::shared_data(name);
    if (path.empty()) continue;
    ++found;
    const io::Asset asset = io::load_asset(path);
    const Mesh& mesh = asset.meshes.at(0).mesh;
    auto session = open(mesh, Backend::gpu, 128);
    const double diagonal = pipeline::bounding_box_diagonal(mesh.positions);
    const TopologyReport before = topology(mesh), proxy = topology(session->proxy());
    EXPECT_EQ(proxy.genus, before.genus) << name;
    EXPECT_EQ(proxy.boundary_loops, before.boundary_loops) << name;
    const auto same = session->edit(session->proxy().positions, synth::preset_filter("smooth-deformation"));
    EXPECT_LE(max_error(same, mesh.positions), 1e-5 * diagonal) << name;
    for (const char* preset : {"smooth-details=2", "enhance-details=2"}) {
      const auto out = session->edit(session->proxy().positions, synth::preset_filter(preset));
      const SeamFigures f = seam_figures(*session, out);
      const SurfaceChange change = measure_surface_change(mesh, out);
      std::printf(
          "%-12s %-18s seam %4zu edges: max %.3g p90 %.3g | away max %.3g p90 %.3g; roughness x%.3g, folded "
          "%.3g%%\n",
          name, preset, f.seam_edges, f.seam_max, f.seam_p90, f.away_max, f.away_p90, change.roughness_ratio,
          100 * change.folded_share);
      EXPECT_LE(f.seam_max, f.away_max) << name << " " << preset;
      EXPECT_LE(f.seam_p90, 2.0 * f.away_p90 + 1e-6) << name << " " << preset;
    }
  }
  if (found == 0)
    GTEST_SKIP() << "needs ../shared/data (bunny00.off, Duck.glb, Fox.glb; absent in a fresh clone)";
}

TEST_F(MeshSessionTest, MoreKindsThanTheSuiteWasBuiltOn) {
  // Shapes the rest of the suite does not use: genus 3, a sharp frame
  // (genus 1), an L-shaped block, seeded bumpy spheres, a thin torus and a
  // thin annulus. The welded proxy keeps the topology; identity and
  // translation are exact.
  std::vector<Kind> more;
  {
    std::vector<char> slab(7 * 3, 1);
    slab[1 + 7] = slab[3 + 7] = slab[5 + 7] = 0;
    more.push_back({"genus 3", generate::voxel_surface(7, 3, 1, slab, 6, 10)});
    std::vector<char> frame(9, 1);
    frame[4] = 0;
    more.push_back({"frame", generate::voxel_surface(3, 3, 1, frame, 6, 0)});
    std::vector<char> block(8, 1);
    block[1 + 2 * (1 + 2 * 1)] = 0;
    more.push_back({"L block", generate::voxel_surface(2, 2, 2, block, 8, 0)});
  }
  for (uint64_t seed : {11u, 12u})
    more.push_back({"bumpy sphere", generate::uv_sphere(30, 50, 12, seed, 0.25)});
  more.push_back({"thin torus", generate::torus(120, 12, 1.0, 0.1, 0.2)});
  more.push_back({"thin annulus", generate::annulus(4, 200, 0.9, 0.02)});
  for (const Kind& kind : more) {
    auto session = open(kind.mesh, Backend::cpu);
    const TopologyReport before = topology(kind.mesh), proxy = topology(session->proxy());
    EXPECT_EQ(proxy.genus, before.genus) << kind.name;
    EXPECT_EQ(proxy.boundary_loops, before.boundary_loops) << kind.name;
    const double diagonal = pipeline::bounding_box_diagonal(kind.mesh.positions);
    const auto same = session->edit(session->proxy().positions, synth::preset_filter("smooth-deformation"));
    EXPECT_LE(max_error(same, kind.mesh.positions), 1e-9 * diagonal) << kind.name;
    std::vector<glm::dvec3> moved = session->proxy().positions, expected = kind.mesh.positions;
    for (auto& p : moved) p += glm::dvec3(1, 2, 3);
    for (auto& p : expected) p += glm::dvec3(1, 2, 3);
    EXPECT_LE(max_error(session->edit(moved), expected), 1e-9 * diagonal) << kind.name;
    const auto filtered = session->edit(session->proxy().positions, synth::preset_filter("smooth-details=2"));
    EXPECT_EQ(measure_surface_change(kind.mesh, filtered).folded, 0u) << kind.name;
  }
}

}  // namespace
}  // namespace meshwave
