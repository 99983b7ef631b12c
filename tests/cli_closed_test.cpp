// Closed, higher-genus and multi-part assets through the command line
// (docs/CLOSED_MESHES.md): the Duck, the Fox, bunny00, TransmissionTest and
// NegativeScaleTest of ../shared/data, and generated closed meshes written as
// glTF. Identity through proxy.glb and translation against known answers, the
// welded topology unchanged, UV-seam copies kept at one position, skin and
// animation kept, the validator on every output, and the per-part report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/generate/generate.h"
#include "host/mesh/topology.h"
#include "host/pipeline/session.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kFast = {"--resolution", "64", "--sampling", "regular", "--quiet"};
std::vector<std::string> with_fast(std::vector<std::string> args) {
  args.insert(args.end(), kFast.begin(), kFast.end());
  return args;
}

std::string write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

double max_error(const Mesh& a, const Mesh& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    m = std::max(m, glm::length(a.positions[i] - b.positions[i]));
  return m;
}

// The output's meshes keep the input's welded topology, vertex for vertex.
void expect_same_topology(const io::Asset& in, const io::Asset& out, const std::string& what) {
  ASSERT_EQ(in.meshes.size(), out.meshes.size()) << what;
  for (std::size_t m = 0; m < in.meshes.size(); ++m) {
    EXPECT_EQ(in.meshes[m].mesh.triangles, out.meshes[m].mesh.triangles) << what << " mesh " << m;
    EXPECT_EQ(in.meshes[m].mesh.positions.size(), out.meshes[m].mesh.positions.size())
        << what << " mesh " << m;
  }
}

// Raw glTF vertices that shared a position in the input share one in the output, bit for bit.
void expect_copies_together(const io::Asset& in, const io::Asset& out, const std::string& what) {
  for (std::size_t m = 0; m < in.meshes.size(); ++m) {
    std::map<std::tuple<double, double, double>, glm::dvec3> moved_to;
    std::size_t shared = 0;
    for (std::size_t p = 0; p < in.meshes[m].primitives.size(); ++p) {
      const auto& before = in.meshes[m].primitives[p].positions;
      const auto& after = out.meshes[m].primitives[p].positions;
      ASSERT_EQ(before.size(), after.size()) << what;
      for (std::size_t v = 0; v < before.size(); ++v) {
        auto [it, added] = moved_to.try_emplace({before[v].x, before[v].y, before[v].z}, after[v]);
        if (!added) {
          ++shared;
          ASSERT_EQ(it->second, after[v]) << what << " mesh " << m << " primitive " << p << " vertex " << v;
        }
      }
    }
    if (in.meshes[m].raw_vertices > in.meshes[m].mesh.positions.size()) {
      EXPECT_GT(shared, 0u) << what;
    }
  }
}

TEST(CliClosed, DuckIdentityThroughProxyGlbAndTranslationByScript) {
  MESHWAVE_SHARED_DATA_OR_SKIP(duck, "Duck.glb");
  const fs::path dir = test::temp_dir("cli_closed_duck");
  auto r = test::run_tool({"prepare", duck.string(), "-o", (dir / "prep").string(), "--json", "--quiet",
                           "--sampling", "regular"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json prep = nlohmann::json::parse(r.out);
  EXPECT_EQ(prep["meshes"][0]["parts"][0]["shape"], "cut");
  EXPECT_GT(prep["meshes"][0]["parts"][0]["cut"]["seam_edges"].get<int>(), 0);
  // The proxy to edit is the welded, closed one.
  const io::Asset proxy = io::load_asset(dir / "prep" / "proxy.glb");
  const TopologyReport proxy_topology = topology(proxy.meshes[0].mesh);
  EXPECT_EQ(proxy_topology.boundary_loops, 0u) << describe(proxy_topology);
  EXPECT_EQ(proxy_topology.genus, std::optional<int>(0)) << describe(proxy_topology);

  const io::Asset input = io::load_asset(duck);
  const double diagonal = pipeline::bounding_box_diagonal(input.meshes[0].mesh.positions);
  // Identity: the unedited proxy.glb back.
  const fs::path same = dir / "same.glb";
  r = test::run_tool(with_fast({"edit", duck.string(), "--prep", (dir / "prep").string(), "--proxy",
                                (dir / "prep" / "proxy.glb").string(), "-o", same.string(), "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Asset same_asset = io::load_asset(same);
  EXPECT_LE(max_error(same_asset.meshes[0].mesh, input.meshes[0].mesh), 1e-5 * diagonal);
  expect_same_topology(input, same_asset, "identity");
  EXPECT_EQ(test::validate_gltf(same).errors, 0);
  // Translation of the whole proxy by a script.
  const auto shift = write_text(dir / "shift.json", R"([{"select": "all", "translate": [3, -2, 5]}])");
  const fs::path moved = dir / "moved.glb";
  r = test::run_tool(with_fast({"edit", duck.string(), "--prep", (dir / "prep").string(), "--edits", shift,
                                "-o", moved.string(), "--filter", "smooth-details=2"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Asset moved_asset = io::load_asset(moved);
  // smooth-details also smooths; compare with the filter alone, translated.
  const fs::path filtered = dir / "filtered.glb";
  r = test::run_tool(with_fast({"filter", duck.string(), "--prep", (dir / "prep").string(), "--filter",
                                "smooth-details=2", "-o", filtered.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Mesh expected = io::load_asset(filtered).meshes[0].mesh;
  for (auto& p : expected.positions) p += glm::dvec3(3, -2, 5);
  EXPECT_LE(max_error(moved_asset.meshes[0].mesh, expected), 1e-4 * diagonal);
  expect_same_topology(input, moved_asset, "translation");
  expect_copies_together(input, moved_asset, "translation");
  EXPECT_EQ(test::validate_gltf(moved).errors, 0);
}

TEST(CliClosed, FoxKeepsSkinAndAnimationAndEveryOutputValidates) {
  MESHWAVE_SHARED_DATA_OR_SKIP(fox, "Fox.glb");
  const fs::path dir = test::temp_dir("cli_closed_fox");
  for (const char* preset : {"smooth-details=2", "enhance-details=2"}) {
    const fs::path out = dir / (std::string(preset).substr(0, 6) + ".glb");
    const auto r =
        test::run_tool(with_fast({"filter", fox.string(), "--filter", preset, "-o", out.string(), "--json"}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["edit"]["max_displacement"].get<double>(), 0) << preset;
    EXPECT_EQ(j["edit"]["surface"]["folded"], 0) << preset;
    const io::Asset in = io::load_asset(fox), result = io::load_asset(out);
    expect_same_topology(in, result, preset);
    expect_copies_together(in, result, preset);
    EXPECT_EQ(result.json["skins"], in.json["skins"]);
    EXPECT_EQ(result.json["animations"], in.json["animations"]);
    for (const char* attribute : {"JOINTS_0", "WEIGHTS_0"})
      EXPECT_EQ(result.json["meshes"][0]["primitives"][0]["attributes"][attribute],
                in.json["meshes"][0]["primitives"][0]["attributes"][attribute]);
    const auto report = test::validate_gltf(out);
    EXPECT_EQ(report.errors, 0) << report.json;
  }
}

TEST(CliClosed, ManyMeshesAndPartsAreEachReported) {
  std::size_t found = 0;
  for (const char* name : {"TransmissionTest.glb", "NegativeScaleTest.glb"}) {
    const auto path = test::shared_data(name);
    if (path.empty()) continue;
    ++found;
    const fs::path dir = test::temp_dir("cli_closed_parts");
    const fs::path out = dir / "out.glb";
    const auto r = test::run_tool(
        with_fast({"filter", path.string(), "--filter", "smooth-details=2", "-o", out.string(), "--json"}));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const io::Asset in = io::load_asset(path);
    std::size_t with_triangles = 0, edited = 0, small = 0;
    for (const io::LoadedMesh& lm : in.meshes) with_triangles += !lm.mesh.triangles.empty();
    ASSERT_EQ(j["meshes"].size(), with_triangles) << name;
    for (const auto& m : j["meshes"]) {
      ASSERT_FALSE(m["parts"].empty());
      for (const auto& p : m["parts"]) {
        const std::string action = p["action"];
        if (action == "edited") ++edited;
        if (action == "follows_proxy") {
          ++small;
          EXPECT_NE(p["reason"].get<std::string>().find("too small"), std::string::npos);
        }
      }
    }
    EXPECT_GT(edited, 0u) << name;
    EXPECT_GT(small, 0u) << name;
    expect_same_topology(in, io::load_asset(out), name);
    EXPECT_EQ(test::validate_gltf(out).errors, 0) << name;
  }
  if (found == 0)
    GTEST_SKIP()
        << "needs ../shared/data (TransmissionTest.glb, NegativeScaleTest.glb; absent in a fresh clone)";
}

TEST(CliClosed, GeneratedClosedMeshesAndPartSelection) {
  const fs::path dir = test::temp_dir("cli_closed_generated");
  Mesh torus = generate::torus(64, 24, 1.0, 0.4, 0.1), sphere = generate::uv_sphere(24, 48, 4, 5);
  for (auto& p : sphere.positions) p += glm::dvec3(3, 0, 0);
  const fs::path input = dir / "two.glb";
  io::write_plain_mesh(input, generate::concatenate({torus, sphere}), {});
  const fs::path out = dir / "out.glb";
  auto r = test::run_tool(with_fast({"filter", input.string(), "--filter", "enhance-details=2", "--part", "1",
                                     "-o", out.string(), "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["edit"]["parts"].size(), 2u);
  EXPECT_EQ(j["edit"]["parts"][0]["action"], "not_selected");
  EXPECT_EQ(j["edit"]["parts"][0]["genus"], 1);
  EXPECT_EQ(j["edit"]["parts"][1]["action"], "edited");
  EXPECT_EQ(j["edit"]["parts"][1]["genus"], 0);
  const io::Asset in = io::load_asset(input), result = io::load_asset(out);
  const Mesh& before = in.meshes[0].mesh;
  const Mesh& after = result.meshes[0].mesh;
  double torus_moved = 0, sphere_moved = 0;
  for (std::size_t v = 0; v < before.positions.size(); ++v) {
    const double d = glm::length(after.positions[v] - before.positions[v]);
    (before.positions[v].x > 2 ? sphere_moved : torus_moved) =
        std::max(before.positions[v].x > 2 ? sphere_moved : torus_moved, d);
  }
  EXPECT_EQ(torus_moved, 0.0);
  EXPECT_GT(sphere_moved, 0.0);
  EXPECT_EQ(test::validate_gltf(out).errors, 0);
  // --part out of range: one clear line, exit 1, nothing written.
  const fs::path never = dir / "never.glb";
  r = test::run_tool(with_fast(
      {"filter", input.string(), "--filter", "smooth-details=2", "--part", "5", "-o", never.string()}));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--part 5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(never));
}

TEST(CliClosed, BunnyOffIsCutAndWrittenBack) {
  MESHWAVE_SHARED_DATA_OR_SKIP(bunny, "bunny00.off");
  const fs::path dir = test::temp_dir("cli_closed_bunny");
  const fs::path out = dir / "bunny.off";
  const auto r = test::run_tool(
      with_fast({"filter", bunny.string(), "--filter", "smooth-details=1", "-o", out.string(), "--json"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["edit"]["parts"][0]["shape"], "cut");
  const io::Asset in = io::load_asset(bunny), result = io::load_asset(out);
  expect_same_topology(in, result, "bunny");
}

// Blender's report line of tests/support/blender_proxy.py.
nlohmann::json run_blender(const std::string& mode, const fs::path& in, const fs::path& out = {}) {
  const fs::path script = fs::path(MESHWAVE_SOURCE_DIR) / "tests" / "support" / "blender_proxy.py";
  const auto r = test::run_shell("blender -b --factory-startup --python '" + script.string() + "' -- " +
                                 mode + " '" + in.string() + "' '" + out.string() + "' 2>&1");
  const auto at = r.out.find("MESHWAVE_JSON ");
  if (r.exit_code != 0 || at == std::string::npos) {
    ADD_FAILURE() << "blender (installed by tools/setup.sh) failed: " << r.out << r.err;
    return nullptr;
  }
  return nlohmann::json::parse(r.out.substr(at + 14, r.out.find('\n', at) - at - 14));
}

TEST(CliClosed, BlenderSeesAClosedProxyAndItsEditComesBack) {
  MESHWAVE_SHARED_DATA_OR_SKIP(duck, "Duck.glb");
  const fs::path dir = test::temp_dir("cli_closed_blender");
  auto r = test::run_tool(
      {"prepare", duck.string(), "-o", (dir / "prep").string(), "--quiet", "--sampling", "regular"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Blender imports the welded proxy as one closed manifold mesh: no tear.
  const nlohmann::json seen = run_blender("check", dir / "prep" / "proxy.glb");
  ASSERT_TRUE(seen.is_array() && seen.size() == 1) << seen.dump();
  EXPECT_EQ(seen[0]["boundary_edges"], 0) << seen.dump();
  EXPECT_EQ(seen[0]["non_manifold_edges"], 0) << seen.dump();
  const io::Asset proxy = io::load_asset(dir / "prep" / "proxy.glb");
  EXPECT_EQ(seen[0]["vertices"], proxy.meshes[0].mesh.positions.size());
  // Moved in Blender and exported by Blender's glTF exporter, it edits the Duck.
  ASSERT_FALSE(run_blender("lift", dir / "prep" / "proxy.glb", dir / "lifted.glb").is_null());
  const fs::path out = dir / "lifted_duck.glb";
  r = test::run_tool(with_fast({"edit", duck.string(), "--prep", (dir / "prep").string(), "--proxy",
                                (dir / "lifted.glb").string(), "-o", out.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Asset in = io::load_asset(duck), result = io::load_asset(out);
  expect_same_topology(in, result, "blender");
  expect_copies_together(in, result, "blender");
  EXPECT_EQ(test::validate_gltf(out).errors, 0);
  // The top rose (local +Y is the Duck's up), the bottom stayed.
  const Mesh& before = in.meshes[0].mesh;
  const Mesh& after = result.meshes[0].mesh;
  double top = -1e300, low = 1e300;
  for (const auto& p : before.positions) top = std::max(top, p.y), low = std::min(low, p.y);
  double top_rise = 0, bottom_move = 0;
  for (std::size_t v = 0; v < before.positions.size(); ++v) {
    const double t = (before.positions[v].y - low) / (top - low);
    if (t > 0.97) top_rise = std::max(top_rise, after.positions[v].y - before.positions[v].y);
    if (t < 0.2) bottom_move = std::max(bottom_move, glm::length(after.positions[v] - before.positions[v]));
  }
  EXPECT_GT(top_rise, 0.05 * (top - low));
  EXPECT_LT(bottom_move, 0.01 * (top - low));
}

TEST(CliClosed, OnePrepareServesEveryPartAndKeepsItsGrid) {
  const fs::path dir = test::temp_dir("cli_closed_prep_parts");
  Mesh torus = generate::torus(64, 24, 1.0, 0.4, 0.1), sphere = generate::uv_sphere(24, 48, 4, 5);
  for (auto& p : sphere.positions) p += glm::dvec3(3, 0, 0);
  const fs::path input = dir / "two.glb";
  io::write_plain_mesh(input, generate::concatenate({torus, sphere}), {});
  const fs::path prep = dir / "prep";
  // The grid relaxed at prepare is kept: an edit at that resolution and sampling does not relax.
  auto r = test::run_tool({"prepare", input.string(), "-o", prep.string(), "--proxy-vertices", "200",
                           "--resolution", "64", "--quiet", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json prepared = nlohmann::json::parse(r.out);
  ASSERT_EQ(prepared["meshes"][0]["parts"][1]["kept_grids"].size(), 1u);
  const auto shift = write_text(dir / "shift.json", R"([{"select": "all", "translate": [0, 0, 1]}])");
  auto edit = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"edit",
                                     input.string(),
                                     "--prep",
                                     prep.string(),
                                     "--edits",
                                     shift,
                                     "-o",
                                     (dir / "out.glb").string(),
                                     "--proxy-vertices",
                                     "200",
                                     "--quiet",
                                     "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto result = test::run_tool(args);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return result.exit_code == 0 ? nlohmann::json::parse(result.out)["edit"] : nlohmann::json();
  };
  nlohmann::json j = edit({"--resolution", "64"});
  EXPECT_EQ(j["sampling"]["relaxation_iterations"], 0);
  EXPECT_EQ(j["sampling"]["grids_reused"], 2);
  // Another resolution relaxes once, is added to the cache, and is then reused.
  j = edit({"--resolution", "128"});
  EXPECT_GT(j["sampling"]["relaxation_iterations"].get<int>(), 0);
  EXPECT_EQ(j["sampling"]["grids_added_to_cache"], true);
  j = edit({"--resolution", "128"});
  EXPECT_EQ(j["sampling"]["relaxation_iterations"], 0);
  // --fold-clip changes the grid's key: another clip relaxes once and is kept too.
  j = edit({"--resolution", "64", "--fold-clip", "0"});
  EXPECT_EQ(j["sampling"]["grids_added_to_cache"], true);
  j = edit({"--resolution", "64", "--fold-clip", "0"});
  EXPECT_EQ(j["sampling"]["relaxation_iterations"], 0);
  EXPECT_EQ(j["sampling"]["grids_reused"], 2);
  r = test::run_tool({"edit", input.string(), "--prep", prep.string(), "--edits", shift, "-o",
                      (dir / "bad.glb").string(), "--fold-clip", "0.5", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--fold-clip must be 0 (off) or > 1"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad.glb"));
  // --part 1 reads the same preparation: the same proxy as without --prep.
  const nlohmann::json cached = edit({"--resolution", "64", "--part", "1"});
  r = test::run_tool({"edit", input.string(), "--edits", shift, "-o", (dir / "fresh.glb").string(),
                      "--proxy-vertices", "200", "--part", "1", "--resolution", "64", "--quiet", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json fresh = nlohmann::json::parse(r.out)["edit"];
  EXPECT_EQ(cached["proxy_vertices"], fresh["proxy_vertices"]);
  EXPECT_EQ(cached["parts"][1]["disc_proxy"]["vertices"], fresh["parts"][1]["disc_proxy"]["vertices"]);
}

TEST(CliClosed, CornersNameTheMeshsVerticesInTheirPart) {
  const fs::path dir = test::temp_dir("cli_closed_corners");
  Mesh a = generate::square_grid(12), b = generate::square_grid(12);
  for (auto& p : b.positions) p += glm::dvec3(2, 0, 0);
  const fs::path input = dir / "two_discs.glb";
  io::write_plain_mesh(input, generate::concatenate({a, b}), {});
  // The corners of each grid, in the mesh's welded indices (found by position).
  const io::Asset loaded = io::load_asset(input);
  const Mesh& welded = loaded.meshes[0].mesh;
  auto index_of = [&](glm::dvec3 p) {
    for (std::size_t v = 0; v < welded.positions.size(); ++v)
      if (glm::length(welded.positions[v] - p) < 1e-9) return std::to_string(v);
    ADD_FAILURE() << "no vertex at " << p.x << "," << p.y;
    return std::string("0");
  };
  const std::string corners =
      index_of({2, 0, 0}) + "," + index_of({3, 0, 0}) + "," + index_of({3, 1, 0}) + "," + index_of({2, 1, 0});
  const std::string mixed =
      index_of({0, 0, 0}) + "," + index_of({1, 0, 0}) + "," + index_of({3, 1, 0}) + "," + index_of({2, 1, 0});
  auto r = test::run_tool({"prepare", input.string(), "-o", (dir / "prep").string(), "--corners", corners,
                           "--part", "1", "--sampling", "regular", "--quiet", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_tool({"prepare", input.string(), "-o", (dir / "bad").string(), "--corners", mixed,
                      "--sampling", "regular", "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("not all in one part"), std::string::npos) << r.err;
}

TEST(CliClosed, TheFoldWarningSaysWhatWasLeft) {
  // The quantized Duck at N = 128, regular: the fold guard leaves a few faces turned; the
  // warning names them as such, not as "folded 0 of ..." (none folds against the input).
  MESHWAVE_SHARED_DATA_OR_SKIP(duck, "Duck-Quantized-Embedded.gltf");
  const fs::path dir = test::temp_dir("cli_closed_fold_warning");
  const auto r =
      test::run_tool({"filter", duck.string(), "--filter", "smooth-details=2", "--sampling", "regular",
                      "--resolution", "128", "--quiet", "--json", "-o", (dir / "out.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out)["edit"];
  const int left = j["fold_repair"]["turned_after"].get<int>(), folded = j["surface"]["folded"].get<int>();
  if (left > 0 && folded == 0) {
    EXPECT_NE(r.err.find("the fold guard left " + std::to_string(left) + " faces"), std::string::npos)
        << r.err;
  }
  if (folded > 0) {
    EXPECT_NE(r.err.find("folded " + std::to_string(folded) + " of"), std::string::npos) << r.err;
  }
  if (left == 0 && folded == 0) {
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  }
  EXPECT_EQ(r.err.find("folded 0 of"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace meshwave
