// `meshwave fourier` end to end: a local lift of a generated disc through both
// syntheses; the JSON report (the Fourier synthesis spreads farther), both
// glTFs valid, the picture written; bad input (exit 2, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gltf_io/write.h"
#include "host/generate/generate.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(CliFourier, WritesBothResultsAndReportsTheirSpread) {
  const auto dir = test::temp_dir("fourier_cli");
  io::write_plain_mesh(dir / "disc.glb", generate::bumpy_disc(24, 72, 6, 11));
  std::ofstream(dir / "lift.json")
      << R"({"operations": [{"select": {"sphere": {"center": [0, 0, 0], "radius": 0.3}}, "translate": [0, 0, 0.3]}]})";
  const auto out = dir / "compare";
  const test::ToolResult r =
      test::run_tool({"fourier", (dir / "disc.glb").string(), "--edits", (dir / "lift.json").string(), "-o",
                      out.string(), "--resolution", "128", "--sampling", "regular", "--proxy-vertices", "120",
                      "--backend", "cpu", "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["fourier"];
  EXPECT_GT(j["far_vertices"].get<int>(), 300);
  EXPECT_EQ(j["raw"]["far_max"].get<double>(), 0.0);
  EXPECT_GT(j["fourier_synthesis"]["far_rms"].get<double>(),
            10 * j["wavelet_synthesis"]["far_rms"].get<double>());
  EXPECT_EQ(test::validate_gltf(out / "wavelet.glb").errors, 0);
  EXPECT_EQ(test::validate_gltf(out / "fourier.glb").errors, 0);
  EXPECT_GT(std::filesystem::file_size(out / "compare.png"), 1000u);

  const auto never = dir / "never";
  const test::ToolResult both =
      test::run_tool({"fourier", (dir / "disc.glb").string(), "--edits", (dir / "lift.json").string(),
                      "--proxy", "x.glb", "-o", never.string(), "--quiet"});
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_NE(both.err.find("exactly one of"), std::string::npos) << both.err;
  const test::ToolResult far =
      test::run_tool({"fourier", (dir / "disc.glb").string(), "--edits", (dir / "lift.json").string(),
                      "--far-distance", "2", "-o", never.string(), "--quiet"});
  EXPECT_EQ(far.exit_code, 2) << far.err;
  EXPECT_FALSE(std::filesystem::exists(never));
}

// --probe (issue 15): a border and an interior lift of a generated disc; with
// the odd extension the border edit's far field is no worse than 10x the
// interior one's plus float rounding, and the DFT spreads farther than both;
// with the Coons residual the border edit spreads (the check can fail).
TEST(CliFourier, ProbeReportsABorderAndAnInteriorEdit) {
  const auto dir = test::temp_dir("fourier_probe");
  io::write_plain_mesh(dir / "disc.glb", generate::bumpy_disc(24, 72, 6, 11));
  auto probe = [&](const char* boundary, const char* far_in = "uv") {
    const auto out = dir / (std::string(boundary) + "_" + far_in);
    const test::ToolResult r =
        test::run_tool({"fourier", (dir / "disc.glb").string(), "--probe", "-o", out.string(), "--resolution",
                        "128", "--sampling", "regular", "--proxy-vertices", "120", "--boundary", boundary,
                        "--backend", "cpu", "--far-in", far_in, "--json", "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(test::validate_gltf(out / "border-wavelet.glb").errors, 0);
    EXPECT_GT(std::filesystem::file_size(out / "interior-compare.png"), 1000u);
    return nlohmann::json::parse(r.out)["fourier"];
  };
  const auto odd = probe("odd");
  EXPECT_EQ(odd["boundary"], "odd");
  const double border = odd["border"]["wavelet_synthesis"]["far_rms"].get<double>();
  const double interior = odd["interior"]["wavelet_synthesis"]["far_rms"].get<double>();
  EXPECT_NE(odd["border"]["proxy_vertex"], odd["interior"]["proxy_vertex"]);
  EXPECT_LE(border, 10 * interior + 1e-6);
  EXPECT_GT(odd["border"]["fourier_synthesis"]["far_rms"].get<double>(), 10 * border);
  // Under regular sampling the grid's index space is the uv: the same far
  // vertices (up to the float rounding of locating them), the same measures.
  const auto grid = probe("odd", "grid");
  EXPECT_EQ(grid["far_in"], "grid");
  for (const char* which : {"border", "interior"}) {
    const double uv_count = odd[which]["far_vertices"].get<double>();
    EXPECT_NEAR(grid[which]["far_vertices"].get<double>(), uv_count, 0.005 * uv_count) << which;
    EXPECT_NEAR(grid[which]["wavelet_synthesis"]["far_rms"].get<double>(),
                odd[which]["wavelet_synthesis"]["far_rms"].get<double>(),
                0.05 * odd[which]["wavelet_synthesis"]["far_rms"].get<double>() + 1e-12)
        << which;
  }
  const auto coons = probe("coons");
  EXPECT_GT(coons["border"]["wavelet_synthesis"]["far_rms"].get<double>(), 10 * border + 1e-6);
  const test::ToolResult both = test::run_tool({"fourier", (dir / "disc.glb").string(), "--probe", "--edits",
                                                "x.json", "-o", (dir / "never").string(), "--quiet"});
  EXPECT_EQ(both.exit_code, 2) << both.err;
}

// Under adaptive sampling the far field is measured in the grid's index space
// (`--far-in grid`, where the filter's reach is a number of samples): on a
// deep cap, whose stretched border is what made mushroom.off's uv measure
// unfair, the odd extension's border edit stays within 10x the interior
// one's, and the Coons residual's does not (the measure can fail). N = 256,
// the default: at 128 this cap's adaptive grid is coarse enough that both
// edits spread (measured 1.4e-4 and 1.3e-5 at 128; 7.5e-8 and 1.4e-8 at 256).
TEST(CliFourier, AdaptiveSamplingFarFieldInTheGridsSpace) {
  const auto dir = test::temp_dir("fourier_probe_adaptive");
  io::write_plain_mesh(dir / "cap.glb", generate::spherical_cap(24, 72, 0.8 * 3.14159265358979));
  auto probe = [&](const char* boundary) {
    const test::ToolResult r =
        test::run_tool({"fourier", (dir / "cap.glb").string(), "--probe", "-o", (dir / boundary).string(),
                        "--resolution", "256", "--proxy-vertices", "120", "--boundary", boundary, "--json",
                        "--quiet"});  // grid: the default
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out)["fourier"];
    EXPECT_EQ(j["far_in"], "grid");
    const double border = j["border"]["wavelet_synthesis"]["far_rms"].get<double>();
    const double interior = j["interior"]["wavelet_synthesis"]["far_rms"].get<double>();
    std::printf("cap, %s: far RMS in the grid border %.3g, interior %.3g\n", boundary, border, interior);
    return std::pair(border, interior);
  };
  const auto [border, interior] = probe("odd");
  EXPECT_LE(border, 10 * interior + 1e-6);
  const auto [coons_border, coons_interior] = probe("coons");
  EXPECT_GT(coons_border, 10 * coons_interior + 1e-6);
  const test::ToolResult bad = test::run_tool({"fourier", (dir / "cap.glb").string(), "--probe", "-o",
                                               (dir / "never").string(), "--far-in", "surface", "--quiet"});
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("uv, grid"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace meshwave
