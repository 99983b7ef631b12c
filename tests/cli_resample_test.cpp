// `meshwave resample`: the JSON contract, the output files (samples.png,
// resampled.glb through the Khronos validator), and bad input exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(CliResample, WritesTheContractAndFiles) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  const auto dir = test::temp_dir("resample");
  const auto r = test::run_tool({"resample", input.string(), "--sampling", "adaptive", "--resolution", "64",
                                 "--json", "-o", dir.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& s = j.at("sampling");
  for (const char* key : {"mode", "resolution", "iterations", "max_step", "uniformity", "edge_cv",
                          "folded_cells", "fidelity_rms", "fidelity_max", "backend", "ms"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s.at("mode"), "adaptive");
  EXPECT_EQ(s.at("resolution"), 64);
  EXPECT_EQ(s.at("backend"), "gpu");
  EXPECT_EQ(s.at("folded_cells"), 0);
  EXPECT_LE(s.at("uniformity").get<double>(), 0.01);
  EXPECT_GT(s.at("iterations").get<int>(), 0);
  EXPECT_LT(s.at("fidelity_rms").get<double>(), 0.01);
  EXPECT_TRUE(std::filesystem::exists(dir / "samples.png"));
  ASSERT_TRUE(std::filesystem::exists(dir / "resampled.glb"));
  const auto report = test::validate_gltf(dir / "resampled.glb");
  EXPECT_EQ(report.errors, 0) << report.json;
}

TEST(CliResample, BadInputExitCodes) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  auto r = test::run_tool({"resample", input.string(), "--resolution", "100", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("power of two"), std::string::npos) << r.err;
  r = test::run_tool({"resample", input.string(), "--sampling", "uniform", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("adaptive-literal"), std::string::npos) << r.err;
  r = test::run_tool({"resample", "/nonexistent/mesh.off", "--resolution", "64", "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

TEST(CliResample, ClosedMeshIsNotADisc) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "Fox.glb");
  const auto r = test::run_tool({"resample", input.string(), "--resolution", "64", "--quiet"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("Fox.glb"), std::string::npos) << r.err;
}

TEST(CliResample, CapReachedWarnsWithFigures) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  const auto r = test::run_tool({"resample", input.string(), "--resolution", "64", "--method", "relaxation",
                                 "--iterations", "2", "--backend", "cpu", "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: level 16x16 did not converge within 2 iterations"), std::string::npos)
      << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.at("sampling").at("converged").get<bool>());
  EXPECT_EQ(j.at("sampling").at("backend"), "cpu");
}

TEST(CliResample, CoarseBudgetStopsWithoutWarning) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  // nefertiti's 16^2 level needs ~100 iterations to its criterion; a budget of 5 stops it early.
  const auto r = test::run_tool({"resample", input.string(), "--resolution", "64", "--method", "relaxation",
                                 "--coarse-iterations", "5", "--backend", "cpu", "--json", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& levels = j.at("sampling").at("levels");
  ASSERT_EQ(levels.size(), 3u);
  EXPECT_EQ(levels[0].at("iterations"), 5);
  EXPECT_TRUE(levels[0].at("coarse_budget").get<bool>());
  EXPECT_TRUE(levels[0].at("converged").get<bool>());
  EXPECT_FALSE(levels[2].at("coarse_budget").get<bool>());  // the finest level has no budget
  EXPECT_TRUE(j.at("sampling").at("converged").get<bool>());
}

TEST(CliResample, BadRelaxationParameters) {
  MESHWAVE_SHARED_DATA_OR_SKIP(input, "nefertiti.off");
  auto r = test::run_tool({"resample", input.string(), "--resolution", "64", "--beta", "2", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("beta"), std::string::npos) << r.err;
  r = test::run_tool({"resample", input.string(), "--resolution", "64", "--density-offset", "0", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("density offset"), std::string::npos) << r.err;
  r = test::run_tool({"resample", input.string(), "--resolution", "64", "--rho-max", "-1", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("rho"), std::string::npos) << r.err;
  r = test::run_tool(
      {"resample", input.string(), "--resolution", "64", "--coarse-iterations", "-3", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--coarse-iterations"), std::string::npos) << r.err;
  r = test::run_tool({"resample", input.string(), "--resolution", "64", "--step-shrink", "1", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("step shrink"), std::string::npos) << r.err;
}

// --feature-filter: the paper's claim in the JSON report. A tall bump near a corner of a flat
// sheet (written here as OBJ), smooth-details=3 at N = 128: regular sampling flattens it,
// adaptive sampling keeps most of it (host/pipeline/feature_loss.h; docs/SAMPLING.md).
TEST(CliResample, FeatureFilterReportsThePeakLostPerMode) {
  const auto dir = test::temp_dir("resample_feature");
  const auto obj = dir / "bump_sheet.obj";
  {
    std::ofstream out(obj);
    const int n = 97;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = double(i) / (n - 1), y = double(j) / (n - 1);
        out << "v " << x << " " << y << " "
            << 0.3 * std::exp(-((x - 0.75) * (x - 0.75) + (y - 0.75) * (y - 0.75)) / (2 * 0.05 * 0.05))
            << "\n";
      }
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i) {
        const int a = j * n + i + 1, b = a + 1, c = a + n + 1, d = a + n;
        out << "f " << a << " " << b << " " << c << "\nf " << a << " " << c << " " << d << "\n";
      }
  }
  double lost[2] = {0, 0};
  const char* modes[2] = {"regular", "adaptive"};
  for (int m = 0; m < 2; ++m) {
    const auto r =
        test::run_tool({"resample", obj.string(), "--sampling", modes[m], "--resolution", "128",
                        "--feature-filter", "smooth-details=3", "--backend", "cpu", "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("feature")) << r.out;
    EXPECT_EQ(j["feature"]["filter"], "smooth-details=3");
    EXPECT_GT(j["feature"]["height_before"].get<double>(), 0.25);
    lost[m] = j["feature"]["lost"].get<double>();
  }
  std::printf("peak lost: regular %.3f, adaptive %.3f\n", lost[0], lost[1]);
  EXPECT_GT(lost[0], 0.1);
  EXPECT_LT(lost[1], 0.5 * lost[0]);
}

// A --resolution whose buffers do not fit in the memory available is refused before any
// work, with both figures and exit code 1 (the figure is forced low through the variable).
TEST(CliResample, ResolutionBeyondMemoryIsRefusedWithTheFigures) {
  const auto dir = test::temp_dir("resample_memory");
  setenv("MESHWAVE_AVAILABLE_MEMORY", "100000000", 1);
  const auto r =
      test::run_tool({"resample", (dir / "absent.obj").string(), "--resolution", "1024", "--quiet"});
  const auto f = test::run_tool({"filter", (dir / "absent.obj").string(), "--filter", "smooth-details=2",
                                 "--resolution", "1024", "-o", (dir / "out.glb").string(), "--quiet"});
  unsetenv("MESHWAVE_AVAILABLE_MEMORY");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--resolution 1024 needs about 0.2 GB"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("0.1 GB available"), std::string::npos) << r.err;
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_NE(f.err.find("needs about 1.0 GB"), std::string::npos) << f.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.glb"));
}

}  // namespace
}  // namespace meshwave
