// `meshwave info`: the JSON contract of issue 2 on the shared data (the
// counts ../shared/data/README.md lists), and the bad-input corpus giving one
// line on stderr and exit 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/io_test_gltf.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(CliInfo, JsonContractOnGeneratedGrid) {
  const auto dir = test::temp_dir("info_grid");
  test::write_gltf(dir / "grid.gltf", test::grid_gltf());
  const test::ToolResult r = test::run_tool({"info", (dir / "grid.gltf").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["meshes"].size(), 1u);
  const auto& m = j["meshes"][0];
  EXPECT_EQ(m["index"], 0);
  EXPECT_EQ(m["name"], "grid");
  EXPECT_EQ(m["primitives"], 1);
  const auto& w = m["welded"];
  for (const char* key : {"vertices", "faces", "edges", "components", "boundary_loops", "euler", "genus",
                          "non_manifold_edges", "non_manifold_vertices", "degenerate_faces", "is_disc"})
    EXPECT_TRUE(w.contains(key)) << key;
  EXPECT_EQ(w["vertices"], 9);
  EXPECT_EQ(w["faces"], 8);
  EXPECT_EQ(w["edges"], 16);
  EXPECT_EQ(w["euler"], 1);
  EXPECT_EQ(w["is_disc"], true);
}

struct Expected {
  const char* file;
  int mesh;
  int vertices, faces, boundary_loops, genus;
  bool disc;
};

TEST(CliInfo, ReportsTheSharedDataCounts) {
  MESHWAVE_SHARED_DATA_OR_SKIP(data, "README.md");
  const Expected expected[] = {
      {"nefertiti.off", 0, 299, 562, 1, 0, true},
      {"mushroom.off", 0, 2337, 4608, 1, 0, true},
      {"mannequin-devil.off", 0, 12977, 25888, 1, 0, true},
      {"bunny00.off", 0, 37706, 75408, 0, 0, false},
      {"Duck.glb", 0, 2108, 4212, 0, 0, false},
      {"Duck-Quantized-Embedded.gltf", 0, 2108, 4212, 0, 0, false},
      {"SimpleSparseAccessor.gltf", 0, 14, 12, 1, 0, true},
      {"MorphPrimitivesTest.glb", 0, 25, 32, 1, 0, true},
      {"Fox.glb", 0, 290, 576, 0, 0, false},
      {"TransmissionTest.glb", 0, 22199, 43779, 1, 0, true},
      {"TransmissionTest.glb", 1, 3542, 7080, 0, 0, false},
      {"NegativeScaleTest.glb", 5, 642, 1280, 0, 0, false},
      {"SheenCloth/SheenCloth.gltf", 0, 58081, 115200, 1, 0, true},
  };
  for (const Expected& e : expected) {
    const test::ToolResult r = test::run_tool({"info", (data.parent_path() / e.file).string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << e.file << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& w = j["meshes"][e.mesh]["welded"];
    EXPECT_EQ(j["meshes"][e.mesh]["index"], e.mesh) << e.file;
    EXPECT_EQ(w["vertices"], e.vertices) << e.file << " mesh " << e.mesh;
    EXPECT_EQ(w["faces"], e.faces) << e.file << " mesh " << e.mesh;
    EXPECT_EQ(w["boundary_loops"], e.boundary_loops) << e.file << " mesh " << e.mesh;
    EXPECT_EQ(w["genus"], e.genus) << e.file << " mesh " << e.mesh;
    EXPECT_EQ(w["is_disc"], e.disc) << e.file << " mesh " << e.mesh;
    EXPECT_EQ(w["components"], 1) << e.file << " mesh " << e.mesh;
    EXPECT_EQ(w["non_manifold_edges"], 0) << e.file;
    EXPECT_EQ(w["non_manifold_vertices"], 0) << e.file;
  }
}

TEST(CliInfo, SceneTotalsMatchTheReadmeInWorldSpace) {
  MESHWAVE_SHARED_DATA_OR_SKIP(data, "README.md");
  struct Scene {
    const char* file;
    int vertices, faces, boundary_loops, components;
  };
  for (const Scene& s : {Scene{"NegativeScaleTest.glb", 3940, 7724, 22, 28},
                         Scene{"TransmissionTest.glb", 64775, 128775, 19, 31}}) {
    const test::ToolResult r = test::run_tool({"info", (data.parent_path() / s.file).string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto scene = nlohmann::json::parse(r.out)["scene"];
    EXPECT_EQ(scene["vertices"], s.vertices) << s.file;
    EXPECT_EQ(scene["faces"], s.faces) << s.file;
    EXPECT_EQ(scene["boundary_loops"], s.boundary_loops) << s.file;
    EXPECT_EQ(scene["components"], s.components) << s.file;
    EXPECT_EQ(scene["genus"], 0) << s.file;
  }
}

TEST(CliInfo, BadInputCorpusGivesOneLineAndExitOne) {
  const auto dir = test::temp_dir("info_corpus");
  const std::vector<test::BadInput> cases = test::write_bad_input_corpus(dir);
  for (const test::BadInput& c : cases) {
    const test::ToolResult r = test::run_tool({"info", (dir / c.name).string(), "--json"});
    EXPECT_EQ(r.exit_code, 1) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name << ": stdout not empty: " << r.out;
    ASSERT_FALSE(r.err.empty()) << c.name;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << c.name << ": not exactly one line: " << r.err;
    EXPECT_NE(test::without_file_name(r.err, dir / c.name).find(c.expect), std::string::npos)
        << c.name << ": expected '" << c.expect << "' beside the file's name in: " << r.err;
    std::cout << "  " << c.name << " -> " << r.err;
  }
}

TEST(CliInfo, UsageErrorsExitTwo) {
  EXPECT_EQ(test::run_tool({"info"}).exit_code, 2);
  EXPECT_EQ(test::run_tool({"info", "a.glb", "--no-such-option"}).exit_code, 2);
  EXPECT_EQ(test::run_tool({"info", "a.glb", "--weld-tolerance", "-1"}).exit_code, 2);
  const test::ToolResult help = test::run_tool({"info", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--weld-tolerance"), std::string::npos);
}

TEST(CliInfo, SaysWhatTheToolWillDoWithEachMesh) {
  MESHWAVE_SHARED_DATA_OR_SKIP(duck, "Duck.glb");
  MESHWAVE_SHARED_DATA_OR_SKIP(cloth, "SheenCloth/SheenCloth.gltf");
  MESHWAVE_SHARED_DATA_OR_SKIP(parts, "NegativeScaleTest.glb");
  auto r = test::run_tool({"info", duck.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["meshes"][0]["plan"]["summary"]["cut"], 1);
  EXPECT_EQ(j["meshes"][0]["plan"]["parts"][0]["genus"], 0);
  EXPECT_GT(j["meshes"][0]["plan"]["summary"]["seam_edges"].get<int>(), 0);
  r = test::run_tool({"info", duck.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("meshwave will: cut along"), std::string::npos) << r.out;
  r = test::run_tool({"info", cloth.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("meshwave will: edited as it is (a disc)"), std::string::npos) << r.out;
  r = test::run_tool({"info", parts.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["meshes"][0]["plan"]["summary"]["too_small"], j["meshes"][0]["plan"]["parts"].size());
}

// The tool's exit codes (tools/meshwave.cpp, host/common/errors.h exit_code_for): 0 ok, 1 bad
// input, 2 usage, 3 device or internal error; each exactly, so that a crash (128 + signal,
// tests/support run_shell) fails the test.
TEST(CliInfo, ExitCodesOfTheTool) {
  const auto dir = test::temp_dir("cli_exit_codes");
  test::write_gltf(dir / "grid.gltf", test::grid_gltf());
  const std::string grid = (dir / "grid.gltf").string();
  struct Case {
    std::vector<std::string> args;
    int code;
  };
  const Case cases[] = {
      {{"info", grid}, 0},
      {{"--version"}, 0},
      {{"--help"}, 0},
      {{"info", "--help"}, 0},
      {{}, 2},                                         // no command: the overview, usage
      {{"frobnicate"}, 2},                             // unknown command
      {{"info"}, 2},                                   // missing input
      {{"info", grid, grid}, 2},                       // one input too many
      {{"info", grid, "--weld-tolerance"}, 2},         // option without its value
      {{"info", (dir / "missing.gltf").string()}, 1},  // no such file
      {{"info", dir.string()}, 1},                     // a folder
  };
  for (const Case& c : cases) {
    std::string joined;
    for (const auto& a : c.args) joined += " " + a;
    const auto r = test::run_tool(c.args);
    EXPECT_EQ(r.exit_code, c.code) << "meshwave" << joined << "\n" << r.err;
  }
  // A device error: no Vulkan device has this name.
  const auto r =
      test::run_shell(std::string("MESHWAVE_DEVICE=no-such-device '") + MESHWAVE_TOOL + "' devices");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("MESHWAVE_DEVICE=no-such-device"), std::string::npos) << r.err;
}

TEST(CliInfo, AHugeViewlessAccessorIsOneLineAndExit1) {
  // 2^27 zero positions asked for by a 300-byte file (tests/io_bad_input_test.cpp has the loader's side).
  const auto dir = test::temp_dir("cli_info_viewless");
  const auto path = dir / "huge.gltf";
  test::write_viewless_gltf(path, 134217728);
  const auto r = test::run_tool({"info", path.string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("without a bufferView"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// With MESHWAVE_VALIDATION set, a validation message anywhere in a command
// makes it exit 3: at context creation and at teardown too (the context is
// destroyed before the count is read). MESHWAVE_VALIDATION_PROBE sends one
// warning through the debug messenger at either point (host/gpu/context.cpp).
TEST(CliInfo, AValidationMessageAtCreationOrTeardownExits3) {
  const std::string tool = std::string("'") + MESHWAVE_TOOL + "' devices";
  const auto clean = test::run_shell("MESHWAVE_VALIDATION=1 " + tool);
  EXPECT_EQ(clean.exit_code, 0) << clean.err;
  for (const char* when : {"create", "destroy"}) {
    const auto r =
        test::run_shell(std::string("MESHWAVE_VALIDATION=1 MESHWAVE_VALIDATION_PROBE=") + when + " " + tool);
    EXPECT_EQ(r.exit_code, 3) << when << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string("validation probe (MESHWAVE_VALIDATION_PROBE=") + when),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("1 Vulkan validation message(s)"), std::string::npos) << r.err;
    // Without validation there is no messenger and nothing to count.
    const auto off =
        test::run_shell(std::string("MESHWAVE_VALIDATION=0 MESHWAVE_VALIDATION_PROBE=") + when + " " + tool);
    EXPECT_EQ(off.exit_code, 0) << when << "\n" << off.err;
  }
}

}  // namespace
}  // namespace meshwave
