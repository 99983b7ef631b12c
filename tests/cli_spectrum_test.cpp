// `meshwave spectrum`: energies per level and subband of a real mesh's
// geometry signal, the picture, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace meshwave {
namespace {

TEST(CliSpectrum, EnergiesAndPictureOfARealMesh) {
  MESHWAVE_SHARED_DATA_OR_SKIP(mesh, "nefertiti.off");
  const auto dir = test::temp_dir("cli_spectrum");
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
