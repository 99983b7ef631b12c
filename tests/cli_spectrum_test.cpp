// `meshwave spectrum`: energies per level and subband of a real mesh's
// geometry signal, the picture, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(CliSpectrum, EnergiesAndPictureOfARealMesh) {
  MESHWAVE_SHARED_DATA_OR_SKIP(mesh, "nefertiti.off");
  const auto dir = test::temp_dir("cli_spectrum");
  std::map<std::string, nlohmann::json> by_backend;
  for (const char* backend : {"cpu", "gpu"}) {
    SCOPED_TRACE(backend);
    const auto r =
        test::run_tool({"spectrum", mesh.string(), "--resolution", "64", "--wavelet", "db3", "--sampling",
                        "regular", "--backend", backend, "-o", dir.string(), "--json", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["resolution"], 64);
    EXPECT_EQ(j["levels"], 3);
    EXPECT_EQ(j["boundary"], "coons");
    ASSERT_EQ(j["bands"].size(), 3u * (1 + 3 * 3));
    double fractions = 0;
    for (const auto& b : j["bands"]) {
      EXPECT_GE(b["energy"].get<double>(), 0.0);
      if (b["channel"] == "z") fractions += b["fraction"].get<double>();
    }
    EXPECT_NEAR(fractions, 1.0, 1e-9);
    // A smooth surface: the coarse LL band holds most of each channel's residual energy.
    EXPECT_EQ(j["bands"][0]["band"], "LL");
    EXPECT_GT(j["bands"][0]["fraction"].get<double>(), 0.5);
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "spectrum.png"));
    by_backend[backend] = j["bands"];
  }
  // The GPU backend (float) against the CPU reference (double), band by band:
  // the energies agree to 1e-4 relative (float sums of 4096 samples) or 1e-9
  // of the channel's total, whichever is larger.
  const auto& cpu = by_backend["cpu"];
  const auto& gpu = by_backend["gpu"];
  ASSERT_EQ(cpu.size(), gpu.size());
  std::map<std::string, double> total;
  for (const auto& b : cpu) total[b["channel"].get<std::string>()] += b["energy"].get<double>();
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    EXPECT_EQ(cpu[i]["band"], gpu[i]["band"]) << "band " << i;
    EXPECT_EQ(cpu[i]["level"], gpu[i]["level"]) << "band " << i;
    const double a = cpu[i]["energy"].get<double>(), b = gpu[i]["energy"].get<double>();
    const double bound = std::max(1e-4 * std::abs(a), 1e-9 * total[cpu[i]["channel"].get<std::string>()]);
    EXPECT_LE(std::abs(a - b), bound)
        << "first band " << i << " (" << cpu[i]["channel"] << " " << cpu[i]["band"] << " level "
        << cpu[i]["level"] << "): cpu " << a << ", gpu " << b;
    if (std::abs(a - b) > bound) break;
  }
}

TEST(CliSpectrum, BadInputNamesTheChoices) {
  MESHWAVE_SHARED_DATA_OR_SKIP(mesh, "nefertiti.off");
  auto r = test::run_tool({"spectrum", mesh.string(), "--resolution", "64", "--wavelet", "db9", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("haar, db2, db3, db4, cdf97"), std::string::npos) << r.err;
  r = test::run_tool({"spectrum", mesh.string(), "--resolution", "100", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("power of two"), std::string::npos) << r.err;
  r = test::run_tool({"spectrum", mesh.string(), "--resolution", "64", "--wavelet", "db3", "--mode",
                      "symmetric", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("periodization"), std::string::npos) << r.err;
  r = test::run_tool({"spectrum", mesh.string(), "--resolution", "64", "--levels", "9", "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("1..5"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace meshwave
