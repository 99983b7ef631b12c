// `meshwave prepare` end to end: the JSON contract of issue 3, the files it writes (the
// proxy glTF passes the Khronos validator), and bad input with exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/common/files.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(CliPrepare, WritesProxyPictureAndCacheWithTheJsonContract) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "mushroom.off");
  const auto dir = test::temp_dir("cli_prepare");
  const test::ToolResult r = test::run_tool({"prepare", input.string(), "-o", dir.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"method", "vertices", "faces", "flipped", "stretch_l2", "ms"})
    EXPECT_TRUE(j["parameterization"].contains(key)) << key;
  for (const char* key : {"vertices", "faces", "flipped", "ms"}) EXPECT_TRUE(j["proxy"].contains(key)) << key;
  EXPECT_EQ(j["parameterization"]["method"], "meanvalue");
  EXPECT_EQ(j["parameterization"]["vertices"], 2337);
  EXPECT_EQ(j["parameterization"]["faces"], 4608);
  EXPECT_EQ(j["parameterization"]["flipped"], 0);
  EXPECT_EQ(j["proxy"]["flipped"], 0);
  EXPECT_EQ(j["proxy"]["vertices"], 64);  // 1% of 2337 is below the minimum of 64
  for (const char* f : {"proxy.glb", "param.png", "prepare.cache", "proxy_vertices.json"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / f)) << f;
  const test::ValidatorReport v = test::validate_gltf(dir / "proxy.glb");
  EXPECT_EQ(v.errors, 0) << v.json;
  const nlohmann::json order = nlohmann::json::parse(read_file_bytes(dir / "proxy_vertices.json"));
  EXPECT_EQ(order["original_vertex"].size(), 64u);
}

// Without --quiet the stages report on stderr; with it, stderr stays empty and the result is the same.
TEST(CliPrepare, QuietSilencesProgressOnly) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  const auto loud_dir = test::temp_dir("cli_prepare_loud"), quiet_dir = test::temp_dir("cli_prepare_quiet");
  const test::ToolResult loud =
      test::run_tool({"prepare", input.string(), "-o", loud_dir.string(), "--json"});
  const test::ToolResult quiet =
      test::run_tool({"prepare", input.string(), "-o", quiet_dir.string(), "--json", "--quiet"});
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_NE(loud.err.find("parameterizing"), std::string::npos) << loud.err;
  EXPECT_EQ(quiet.err, "");
  const nlohmann::json a = nlohmann::json::parse(loud.out), b = nlohmann::json::parse(quiet.out);
  EXPECT_EQ(a["proxy"]["vertices"], b["proxy"]["vertices"]);
  EXPECT_EQ(a["parameterization"]["stretch_l2"], b["parameterization"]["stretch_l2"]);
}

// The cache holds results only (no wall times): two runs on the same input write the same bytes,
// while --json still reports the times.
TEST(CliPrepare, TwoRunsWriteTheSameCache) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "mushroom.off");
  const auto dir = test::temp_dir("cli_prepare_twice");
  std::vector<uint8_t> caches[2];
  for (int run = 0; run < 2; ++run) {
    const auto out = dir / ("run" + std::to_string(run));
    const test::ToolResult r = test::run_tool({"prepare", input.string(), "-o", out.string(), "--resolution",
                                               "64", "--backend", "cpu", "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["parameterization"]["ms"].get<double>(), 0.0);
    EXPECT_GT(j["meshes"][0]["ms"]["parameterize"].get<double>(), 0.0);
    caches[run] = read_file_bytes(out / "prepare.cache");
  }
  ASSERT_FALSE(caches[0].empty());
  EXPECT_TRUE(caches[0] == caches[1]) << "the two runs' prepare.cache differ";
}

TEST(CliPrepare, OptionsReachTheResult) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  const auto dir = test::temp_dir("cli_prepare_options");
  const test::ToolResult r = test::run_tool({"prepare", input.string(), "-o", dir.string(), "--param",
                                             "stretch", "--proxy-vertices", "100", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameterization"]["method"], "stretch");
  EXPECT_LE(j["parameterization"]["stretch_l2"].get<double>(),
            j["parameterization"]["stretch_l2_initial"].get<double>());
  EXPECT_EQ(j["proxy"]["vertices"], 100);
  // Given corners other than the automatic ones: the automatic four shifted by
  // one place, so the vertex the automatic choice put at (1, 0) goes to
  // (0, 0). The mean-value map's boundary condition is then the automatic
  // one turned by a quarter about the square's centre, and the map is linear
  // in it: the same map turned, so its stretch is the automatic one's
  // (to the solver's tolerance), while the result names the given corners.
  const auto automatic = test::run_tool({"prepare", input.string(), "-o", (dir / "auto").string(), "--json"});
  ASSERT_EQ(automatic.exit_code, 0) << automatic.err;
  const auto a = nlohmann::json::parse(automatic.out)["parameterization"];
  const auto& corners = a["corners"];
  const nlohmann::json shifted = {corners[1], corners[2], corners[3], corners[0]};
  const std::string list =
      std::to_string(shifted[0].get<int>()) + "," + std::to_string(shifted[1].get<int>()) + "," +
      std::to_string(shifted[2].get<int>()) + "," + std::to_string(shifted[3].get<int>());
  const test::ToolResult g = test::run_tool(
      {"prepare", input.string(), "-o", (dir / "given").string(), "--corners", list, "--json"});
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto given = nlohmann::json::parse(g.out)["parameterization"];
  EXPECT_EQ(given["corners"], shifted);
  EXPECT_NE(given["corners"], corners);
  EXPECT_EQ(given["flipped"], 0);
  EXPECT_NEAR(given["stretch_l2"].get<double>(), a["stretch_l2"].get<double>(),
              1e-6 * a["stretch_l2"].get<double>());
  // Corners in another order than the boundary's (a crossed square) are refused.
  const std::string crossed =
      std::to_string(corners[0].get<int>()) + "," + std::to_string(corners[2].get<int>()) + "," +
      std::to_string(corners[1].get<int>()) + "," + std::to_string(corners[3].get<int>());
  const test::ToolResult bad =
      test::run_tool({"prepare", input.string(), "-o", (dir / "crossed").string(), "--corners", crossed});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
}

TEST(CliPrepare, BadInputIsOneClearLineAndExit1) {
  MESHWAVE_SHARED_DATA_OR_SKIP(nefertiti, "nefertiti.off");
  const auto dir = test::temp_dir("cli_prepare_bad");
  // Three triangles on edge (0, 1): non-manifold.
  const auto fin = dir / "fin.off";
  {
    std::ofstream f(fin);
    f << "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  }
  // One triangle flipped against its neighbour: inconsistent orientation.
  const auto flipped = dir / "flipped.off";
  {
    std::ofstream f(flipped);
    f << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 3 2\n";
  }
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"prepare", fin.string(), "-o", (dir / "fin").string()}, 1, "non-manifold edge (0, 1)"},
      {{"prepare", flipped.string(), "-o", (dir / "flipped").string()}, 1, "orientation"},
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--proxy-vertices", "2"}, 1, "out of range"},
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--proxy-vertices", "100000"}, 1, "out of range"},
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--corners", "0,1,2,3"}, 1, "not on the boundary"},
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--corners", "1,2"}, 2, "exactly 4"},
      // A wrong name is a usage error (2) for every option alike.
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--param", "lscm"}, 2, "lscm"},
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--solver", "mumps"}, 2, "mumps"},
      {{"prepare", nefertiti.string(), "-o", dir.string(), "--sampling", "uniform"}, 2, "uniform"},
      {{"prepare", nefertiti.string()}, 2, "-o DIR"},
  };
  for (const Case& c : cases) {
    const test::ToolResult r = test::run_tool(c.args);
    EXPECT_EQ(r.exit_code, c.code) << c.args.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args.back() << ": " << r.err;
  }
  // Nothing was written for the non-manifold input.
  EXPECT_FALSE(std::filesystem::exists(dir / "fin"));
  EXPECT_FALSE(std::filesystem::exists(dir / "flipped"));
}

}  // namespace
}  // namespace meshwave
