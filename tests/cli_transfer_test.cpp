// `meshwave transfer` end to end: the JSON report, a valid glTF out, bad
// input (exit 1 / 2, one line, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "gltf_io/asset.h"
#include "gltf_io/write.h"
#include "host/generate/generate.h"
#include "tests/support/test_support.h"
#include "tests/transfer_test_meshes.h"

namespace meshwave {
namespace {

constexpr double kWave = test::kTransferWave;

TEST(CliTransfer, WritesAValidGltfAndReports) {
  const auto dir = test::temp_dir("transfer_cli");
  io::write_plain_mesh(dir / "base.glb", generate::square_grid(65));
  io::write_plain_mesh(dir / "detail.glb", test::wavy_saddle());
  const auto out = dir / "out.glb";
  const test::ToolResult r =
      test::run_tool({"transfer", (dir / "base.glb").string(), (dir / "detail.glb").string(), "-o",
                      out.string(), "--resolution", "128", "--sampling", "regular", "--detail-levels", "3",
                      "--backend", "cpu", "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["transfer"]["vertices"], 65 * 65);
  EXPECT_EQ(report["transfer"]["detail_levels"], 3);
  EXPECT_GT(report["transfer"]["max_displacement"].get<double>(), 0.5 * kWave);
  const test::ValidatorReport validated = test::validate_gltf(out);
  EXPECT_EQ(validated.errors, 0) << validated.json;
  EXPECT_EQ(io::load_mesh(out).mesh.positions.size(), 65u * 65u);

  // Bad input: exit 1 (or 2 for usage), one line, nothing written.
  const auto missing = dir / "never.glb";
  const test::ToolResult bad =
      test::run_tool({"transfer", (dir / "base.glb").string(), (dir / "detail.glb").string(), "-o",
                      missing.string(), "--detail-levels", "0", "--quiet"});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_NE(bad.err.find("detail_levels"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(missing));
  const test::ToolResult corners =
      test::run_tool({"transfer", (dir / "base.glb").string(), (dir / "detail.glb").string(), "-o",
                      missing.string(), "--base-corners", "1,2,3", "--quiet"});
  EXPECT_EQ(corners.exit_code, 2) << corners.err;
  EXPECT_FALSE(std::filesystem::exists(missing));
}

}  // namespace
}  // namespace meshwave
