// Cutting closed, higher-genus and multi-loop meshes to discs
// (host/mesh/cut.h), on generated meshes whose genus and loop count are known
// by construction, and on the closed meshes of ../shared/data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <set>

#include "gltf_io/asset.h"
#include "host/common/errors.h"
#include "host/generate/generate.h"
#include "host/mesh/cut.h"
#include "host/mesh/topology.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

struct Kind {
  const char* name;
  Mesh mesh;
  int genus;
  std::size_t loops;
};

std::vector<Kind> kinds() {
  return {{"sphere", generate::uv_sphere(24, 32, 5, 7), 0, 0},
          {"torus", generate::torus(48, 20, 1.0, 0.4, 0.1), 1, 0},
          {"double torus", generate::double_torus(6), 2, 0},
          {"sharp cube", generate::sharp_cube(8), 0, 0},
          {"annulus", generate::annulus(8, 48), 0, 2},
          {"pants", generate::pants(24, 32), 0, 3}};
}

// The disc's copies map back onto the input: every input triangle is a disc
// triangle with its corners' originals, in order.
void expect_cut_is_consistent(const Mesh& input, const DiscCut& cut, const std::string& what) {
  ASSERT_TRUE(topology(cut.disc).is_disc) << what << ": " << describe(topology(cut.disc));
  ASSERT_EQ(cut.original_of.size(), cut.disc.positions.size()) << what;
  std::multiset<std::tuple<uint32_t, uint32_t, uint32_t>> expected, got;
  for (const glm::uvec3& t : input.triangles) expected.insert({t.x, t.y, t.z});
  std::size_t inserted = 0;
  for (uint32_t d = 0; d < cut.disc.positions.size(); ++d) {
    if (cut.original_of[d] == kNoVertex) {
      ++inserted;
      continue;
    }
    ASSERT_EQ(cut.disc.positions[d], input.positions[cut.original_of[d]]) << what << ": disc vertex " << d;
  }
  EXPECT_EQ(inserted, cut.chords_split) << what;
  if (cut.chords_split == 0) {
    for (const glm::uvec3& t : cut.disc.triangles)
      got.insert({cut.original_of[t.x], cut.original_of[t.y], cut.original_of[t.z]});
    EXPECT_TRUE(expected == got) << what << ": the disc's triangles are not the input's";
  } else {
    // Every split chord turns 2 triangles into 4.
    EXPECT_EQ(cut.disc.triangles.size(), input.triangles.size() + 2 * cut.chords_split) << what;
  }
}

TEST(MeshCut, EveryGeneratedKindBecomesADiscWithItsGenusAndLoops) {
  for (const Kind& kind : kinds()) {
    const TopologyReport before = topology(kind.mesh);
    ASSERT_TRUE(before.genus.has_value()) << kind.name;
    ASSERT_EQ(*before.genus, kind.genus) << kind.name << ": the generator is wrong";
    ASSERT_EQ(before.boundary_loops, kind.loops) << kind.name;
    StageTimes times;
    const DiscCut cut = cut_to_disc(kind.mesh, {}, &times);
    EXPECT_TRUE(cut.was_cut) << kind.name;
    EXPECT_EQ(cut.genus, kind.genus) << kind.name;
    EXPECT_EQ(cut.boundary_loops, kind.loops) << kind.name;
    EXPECT_GT(cut.seam_edges, 0u) << kind.name;
    expect_cut_is_consistent(kind.mesh, cut, kind.name);
    std::printf("%-13s V %6zu  seam edges %4zu  seam vertices %4zu  branches %zu  chords %zu  %.1f ms\n",
                kind.name, kind.mesh.positions.size(), cut.seam_edges, cut.seam_vertices, cut.branches,
                cut.chords_split, times.ms("cut"));
  }
}

TEST(MeshCut, ADiscIsLeftAsItIs) {
  const Mesh disc = generate::bumpy_disc(12, 24, 4, 3);
  const DiscCut cut = cut_to_disc(disc);
  EXPECT_FALSE(cut.was_cut);
  EXPECT_EQ(cut.seam_edges, 0u);
  EXPECT_EQ(cut.disc.triangles, disc.triangles);
}

TEST(MeshCut, TheSeamPrefersTheCubesEdges) {
  // Along a sharp edge the seam cost is 0.6 of a flat edge's: a genus-0 cut
  // between the cube's far corners runs on the cube's edges.
  const Mesh cube = generate::sharp_cube(8);
  CutOptions options;
  options.branch_reach = 0;  // the diameter path only
  const DiscCut cut = cut_to_disc(cube, options);
  std::size_t on_edges = 0;
  auto on_cube_edge = [](const glm::dvec3& p) {
    int extreme = 0;
    for (int k = 0; k < 3; ++k) extreme += std::abs(std::abs(p[k]) - 0.5) < 1e-12;
    return extreme >= 2;
  };
  ASSERT_FALSE(cut.seam_copies.empty());
  for (uint32_t c : cut.seam_copies) on_edges += on_cube_edge(cut.disc.positions[c]);
  EXPECT_EQ(on_edges, cut.seam_copies.size()) << "seam copies off the cube's edges";
}

TEST(MeshCut, PartsAreSplitAndMappedBack) {
  const Mesh a = generate::uv_sphere(6, 8), b = generate::torus(12, 6), c = generate::sharp_cube(1);
  const Mesh all = generate::concatenate({a, b, c});
  const std::vector<MeshPart> parts = split_parts(all);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[0].mesh.triangles.size(), a.triangles.size());
  EXPECT_EQ(parts[1].mesh.triangles.size(), b.triangles.size());
  EXPECT_EQ(parts[2].mesh.triangles.size(), 12u);
  for (const MeshPart& part : parts)
    for (uint32_t v = 0; v < part.mesh.positions.size(); ++v)
      ASSERT_EQ(part.mesh.positions[v], all.positions[part.vertex_of[v]]);
}

// The whole mesh's edge table kept from the manifold check (what the prepare
// step does for a mesh that is its own only part) gives the same cut as the
// part's own; a one-part mesh is its own part, index for index, and a mesh
// with a vertex no triangle uses is not.
TEST(MeshCut, AKeptEdgeTableGivesTheSameCut) {
  for (const Kind& kind : kinds()) {
    const std::vector<MeshPart> parts = split_parts(kind.mesh);
    ASSERT_EQ(parts.size(), 1u) << kind.name;
    EXPECT_EQ(parts[0].mesh.triangles, kind.mesh.triangles) << kind.name;
    EXPECT_EQ(parts[0].mesh.positions, kind.mesh.positions) << kind.name;
    for (uint32_t v = 0; v < parts[0].vertex_of.size(); ++v) ASSERT_EQ(parts[0].vertex_of[v], v) << kind.name;
    const MeshEdgeTable table = mesh_edge_table(kind.mesh);
    EXPECT_EQ(first_manifold_problem(kind.mesh, table), "") << kind.name;
    CutOptions options;
    options.manifold_checked = true;
    const DiscCut own = cut_to_disc(kind.mesh, options), kept = cut_to_disc(kind.mesh, table, options);
    EXPECT_EQ(kept.disc.positions, own.disc.positions) << kind.name;
    EXPECT_EQ(kept.disc.triangles, own.disc.triangles) << kind.name;
    EXPECT_EQ(kept.original_of, own.original_of) << kind.name;
    EXPECT_EQ(kept.seam_edges, own.seam_edges) << kind.name;
  }
  Mesh unused = generate::bumpy_disc(6, 12, 4, 3);
  unused.positions.push_back(glm::dvec3(9.0));
  const std::vector<MeshPart> parts = split_parts(unused);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].mesh.positions.size(), unused.positions.size() - 1);
}

TEST(MeshCut, NonManifoldInputNamesTheFirstOffender) {
  // Three triangles on one edge (0, 1).
  Mesh fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  try {
    cut_to_disc(fin);
    FAIL() << "no error";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold edge (0, 1): 3 triangles"), std::string::npos)
        << e.what();
  }
  // Two cones meeting at vertex 0 (a bow tie of fans).
  Mesh bow;
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  EXPECT_NE(first_manifold_problem(bow).find("non-manifold vertex 0: its triangles form 2 separate fans"),
            std::string::npos)
      << first_manifold_problem(bow);
  // One flipped triangle on a sphere.
  Mesh flipped = generate::uv_sphere(4, 6);
  std::swap(flipped.triangles[3].y, flipped.triangles[3].z);
  EXPECT_NE(first_manifold_problem(flipped).find("inconsistent orientation at edge"), std::string::npos)
      << first_manifold_problem(flipped);
}

TEST(MeshCut, TheSmallestClosedMeshesAreCutToo) {
  // A tetrahedron's diameter is one edge, which alone would leave it closed.
  Mesh tetrahedron;
  tetrahedron.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tetrahedron.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  ASSERT_EQ(topology(tetrahedron).genus, std::optional<int>(0));
  for (double reach : {0.0, 0.35}) {
    CutOptions options;
    options.branch_reach = reach;
    const DiscCut cut = cut_to_disc(tetrahedron, options);
    EXPECT_TRUE(topology(cut.disc).is_disc) << describe(topology(cut.disc));
    EXPECT_GE(cut.seam_edges, 2u);
  }
  const DiscCut sphere = cut_to_disc(generate::uv_sphere(3, 4));
  EXPECT_TRUE(topology(sphere.disc).is_disc) << describe(topology(sphere.disc));
}

TEST(MeshCut, BadIndicesAreInputErrors) {
  Mesh bad = generate::uv_sphere(4, 6);
  bad.triangles[5].y = 999;
  EXPECT_THROW(cut_to_disc(bad), InputError);
  EXPECT_THROW(first_manifold_problem(bad), InputError);
  Mesh repeated = generate::uv_sphere(4, 6);
  repeated.triangles[2].z = repeated.triangles[2].x;
  try {
    first_manifold_problem(repeated);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 2 repeats vertex"), std::string::npos) << e.what();
  }
}

TEST(MeshCut, ClosedMeshesOfSharedData) {
  std::size_t found = 0;
  for (const char* name : {"bunny00.off", "Duck.glb", "Fox.glb"}) {
    const auto path = test::shared_data(name);
    if (path.empty()) continue;
    ++found;
    const io::Asset asset = io::load_asset(path);
    const Mesh& mesh = asset.meshes.at(0).mesh;
    for (const MeshPart& part : split_parts(mesh)) {
      if (part.mesh.triangles.size() < 64) continue;
      StageTimes times;
      const DiscCut cut = cut_to_disc(part.mesh, {}, &times);
      expect_cut_is_consistent(part.mesh, cut, name);
      std::printf(
          "%-28s V %6zu genus %d loops %zu seam edges %4zu (%.3g of the edges) branches %zu chords %zu %.1f "
          "ms\n",
          name, part.mesh.positions.size(), cut.genus, cut.boundary_loops, cut.seam_edges,
          double(cut.seam_edges) / (1.5 * part.mesh.triangles.size()), cut.branches, cut.chords_split,
          times.ms("cut"));
    }
  }
}

}  // namespace
}  // namespace meshwave
