// The filter the command line and the library name (host/pipeline/filter_source.h):
// a preset, else a filter JSON file read here; and the error that names both.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "host/common/errors.h"
#include "host/pipeline/filter_source.h"
#include "tests/support/test_support.h"
#include "tests/synth_test_gains.h"

namespace meshwave {
namespace {

using synth::BandGains;
using synth::Subband;

using test::deformation_gain;
using test::original_gain;

TEST(PipelineFilterSource, LoadsFilesAndPresets) {
  const auto dir = test::temp_dir("pipeline_filter_source");
  const auto path = dir / "soft.json";
  { std::ofstream(path) << R"({"preset": "smooth-details=1", "deformation": [{"gain": 0, "levels": 1}]})"; }
  const auto filter = pipeline::load_filter(path.string());
  EXPECT_EQ(filter.name, "soft.json");
  const auto g = synth::resolve_global_gains(filter, 3);
  EXPECT_EQ(original_gain(g, 1, Subband::HH), 0.0f);
  EXPECT_EQ(deformation_gain(g, 1, Subband::LL), 1.0f);  // level 1 has no LL band at 3 levels
  EXPECT_EQ(deformation_gain(g, 1, Subband::HL), 0.0f);
  EXPECT_EQ(pipeline::load_filter("enhance-details=3").name, "enhance-details=3");
  EXPECT_THROW(pipeline::load_filter((dir / "missing.json").string()), InputError);
}

TEST(PipelineFilterSource, NeitherPresetNorFileNamesThePresets) {
  try {
    pipeline::load_filter("no-such-preset");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("filter 'no-such-preset' is neither a preset"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("smooth-deformation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace meshwave
