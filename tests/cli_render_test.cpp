// `meshwave render`: writes a PNG of the asked size, the same bytes on every
// run, a before/after picture with displacement colours and the distances in
// --json, and refuses bad input with a clear message and the right exit code.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/common/files.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

// Writes the cube [0,s]^3 as an OFF file (12 triangles, outward CCW).
std::filesystem::path write_cube_off(const std::filesystem::path& dir, const std::string& name, double s) {
  const auto path = dir / name;
  std::ofstream out(path);
  out << "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i)
    out << s * (i & 1) << " " << s * ((i >> 1) & 1) << " " << s * ((i >> 2) & 1) << "\n";
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n3 " << f[0] << " " << f[2] << " " << f[3] << "\n";
  return path;
}

// Width and height from a PNG's IHDR chunk; {0, 0} when it is not a PNG.
std::pair<int, int> png_size(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  static const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 24 || !std::equal(signature, signature + 8, bytes.begin())) return {0, 0};
  auto be32 = [&](std::size_t i) {
    return int(bytes[i]) << 24 | int(bytes[i + 1]) << 16 | int(bytes[i + 2]) << 8 | int(bytes[i + 3]);
  };
  return {be32(16), be32(20)};
}

TEST(CliRender, WritesPngOfTheAskedSizeIdenticallyTwice) {
  const auto dir = test::temp_dir("render");
  const auto cube = write_cube_off(dir, "cube.off", 1.0);
  const auto a = dir / "a.png", b = dir / "b.png";
  for (const auto& out : {a, b}) {
    const auto r = test::run_tool({"render", cube.string(), "-o", out.string(), "--size", "160x120", "--view",
                                   "-40,25", "--wireframe", "--quiet", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["width"], 160);
    EXPECT_EQ(j["panels"][0]["triangles"], 12);
  }
  EXPECT_EQ(png_size(a), std::make_pair(160, 120));
  EXPECT_EQ(read_file_bytes(a), read_file_bytes(b)) << "two runs wrote different pictures";
}

TEST(CliRender, CompareWithDisplacementReportsDistances) {
  const auto dir = test::temp_dir("render-compare");
  const auto small = write_cube_off(dir, "small.off", 1.0);
  const auto big = write_cube_off(dir, "big.off", 1.1);
  const auto out = dir / "compare.png";
  const auto r =
      test::run_tool({"render", small.string(), "--compare", big.string(), "--color", "displacement", "-o",
                      out.string(), "--size", "240x140", "--quiet", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The far corner (1.1,1.1,1.1) lies sqrt(3)*0.1 from the small cube.
  EXPECT_NEAR(j["displacement"]["max"].get<double>(), std::sqrt(3.0) * 0.1, 1e-6);  // OFF is read as float
  EXPECT_EQ(j["panels"].size(), 2u);
  EXPECT_EQ(png_size(out), std::make_pair(240, 140));
}

TEST(CliRender, ThreePanelsWithLabels) {
  const auto dir = test::temp_dir("render-panels");
  const auto a = write_cube_off(dir, "a.off", 1.0), b = write_cube_off(dir, "b.off", 2.0);
  const auto out = dir / "panels.png";
  const auto r =
      test::run_tool({"render", a.string(), "--compare", b.string(), "--compare", a.string(), "--label",
                      "one", "--label", "two", "-o", out.string(), "--size", "300x100", "--quiet", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["panels"].size(), 3u);
  EXPECT_EQ(png_size(out), std::make_pair(300, 100));
  const auto too_many =
      test::run_tool({"render", a.string(), "--label", "x", "--label", "y", "-o", out.string()});
  EXPECT_EQ(too_many.exit_code, 2) << too_many.err;
  const auto two_compares = test::run_tool({"render", a.string(), "--compare", b.string(), "--compare",
                                            b.string(), "--color", "displacement", "-o", out.string()});
  EXPECT_EQ(two_compares.exit_code, 2) << two_compares.err;
}

TEST(CliRender, BadInputGivesClearErrors) {
  const auto dir = test::temp_dir("render-bad");
  const auto cube = write_cube_off(dir, "cube.off", 1.0);
  const auto out = (dir / "out.png").string();
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"render", cube.string(), "-o", out, "--size", "0x100"}, 1, "out of range"},
      {{"render", cube.string(), "-o", out, "--size", "20000x100"}, 1, "out of range"},
      {{"render", cube.string(), "-o", out, "--size", "big"}, 2, "WIDTHxHEIGHT"},
      {{"render", cube.string(), "-o", out, "--view", "30"}, 2, "AZIMUTH,ELEVATION"},
      {{"render", cube.string(), "-o", out, "--color", "displacement"}, 2, "needs exactly one --compare"},
      {{"render", cube.string(), "-o", "/nonexistent-directory/out.png"}, 1, "/nonexistent-directory"},
      {{"render", cube.string()}, 2, "-o"},
      {{"render", (dir / "missing.off").string(), "-o", out}, 1, "missing.off"},
  };
  for (const Case& c : cases) {
    const auto r = test::run_tool(c.args);
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    EXPECT_EQ(r.exit_code, c.exit_code) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << joined << ": stderr was: " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out)) << "a failed render left an output";
  // An OFF file with vertices but no faces.
  const auto empty = dir / "empty.off";
  std::ofstream(empty) << "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n";
  const auto r = test::run_tool({"render", empty.string(), "-o", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("triangles"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace meshwave
