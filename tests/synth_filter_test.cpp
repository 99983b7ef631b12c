// Filters of the synthesizer: presets, the JSON form, gain resolution, and
// malformed input (every error names the key and the expected form).
#include <gtest/gtest.h>

#include <string>

#include "host/common/errors.h"
#include "host/synth/filter.h"
#include "tests/support/test_support.h"
#include "tests/synth_test_gains.h"

namespace meshwave {
namespace {

using synth::BandGains;
using synth::Subband;

using test::deformation_gain;
using test::original_gain;

// Every gain entry a decomposition of `levels` levels uses (LL only at the coarsest).
std::vector<std::size_t> used_entries(uint32_t levels) {
  std::vector<std::size_t> entries;
  for (uint32_t l = 1; l <= levels; ++l)
    for (uint32_t b = 0; b < synth::kSubbandCount; ++b)
      for (uint32_t c = 0; c < 3; ++c)
        if (Subband(b) != Subband::LL || l == levels) entries.push_back(BandGains::index(l, Subband(b), c));
  return entries;
}

// Expects parse_filter_json to throw InputError whose message contains every
// string in `needles`.
void expect_error(const std::string& json, std::initializer_list<std::string> needles) {
  try {
    synth::parse_filter_json(json, "f.json");
    ADD_FAILURE() << "no error for " << json;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& needle : needles)
      EXPECT_NE(message.find(needle), std::string::npos)
          << "message '" << message << "' lacks '" << needle << "'";
  }
}

TEST(SynthFilter, IdentityIsAllOnes) {
  const auto g = synth::resolve_global_gains(synth::preset_filter("identity"), 5);
  ASSERT_EQ(g.original.size(), BandGains::size(5));
  for (float x : g.original) EXPECT_EQ(x, 1.0f);
  for (float x : g.deformation) EXPECT_EQ(x, 1.0f);
}

TEST(SynthFilter, SmoothDeformationZeroesFinestDeformationDetails) {
  const auto g = synth::resolve_global_gains(synth::preset_filter("smooth-deformation"), 6);
  for (uint32_t level = 1; level <= 6; ++level)
    for (Subband band : {Subband::HL, Subband::LH, Subband::HH})
      for (uint32_t c = 0; c < 3; ++c) {
        EXPECT_EQ(deformation_gain(g, level, band, c), level <= 3 ? 0.0f : 1.0f) << level;
        EXPECT_EQ(original_gain(g, level, band, c), 1.0f);
      }
  EXPECT_EQ(deformation_gain(g, 6, Subband::LL), 1.0f);  // translations pass through
  const auto g2 = synth::resolve_global_gains(synth::preset_filter("smooth-deformation=1"), 6);
  EXPECT_EQ(deformation_gain(g2, 1, Subband::HH), 0.0f);
  EXPECT_EQ(deformation_gain(g2, 2, Subband::HH), 1.0f);
}

TEST(SynthFilter, EnhanceAndSmoothDetails) {
  const auto enhance = synth::resolve_global_gains(synth::preset_filter("enhance-details=2.5"), 6);
  EXPECT_EQ(original_gain(enhance, 1, Subband::HL), 2.5f);
  EXPECT_EQ(original_gain(enhance, 3, Subband::HH), 2.5f);
  EXPECT_EQ(original_gain(enhance, 4, Subband::HH), 1.0f);
  EXPECT_EQ(original_gain(enhance, 6, Subband::LL), 1.0f);
  EXPECT_EQ(deformation_gain(enhance, 1, Subband::HH), 0.0f);
  const auto smooth = synth::resolve_global_gains(synth::preset_filter("smooth-details=4"), 6);
  EXPECT_EQ(original_gain(smooth, 4, Subband::LH), 0.0f);
  EXPECT_EQ(original_gain(smooth, 5, Subband::LH), 1.0f);
  EXPECT_EQ(original_gain(smooth, 6, Subband::LL), 1.0f);
  // Default arguments.
  EXPECT_EQ(
      original_gain(synth::resolve_global_gains(synth::preset_filter("enhance-details"), 6), 1, Subband::HH),
      2.0f);
  const auto smooth_default = synth::resolve_global_gains(synth::preset_filter("smooth-details"), 6);
  EXPECT_EQ(original_gain(smooth_default, 2, Subband::HH), 0.0f);
  EXPECT_EQ(original_gain(smooth_default, 3, Subband::HH), 1.0f);
}

TEST(SynthFilter, BadPresetsNameTheChoices) {
  for (const char* spec : {"sharpen", "enhance-details=0", "enhance-details=x", "smooth-details=1.5",
                           "smooth-deformation=-2", "identity=3"}) {
    try {
      synth::preset_filter(spec);
      ADD_FAILURE() << "no error for " << spec;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(spec), std::string::npos) << e.what();
    }
  }
}

TEST(SynthFilter, RulesApplyInOrderWithLevelsBandsChannels) {
  const auto filter = synth::parse_filter_json(R"({
      "original": [
        {"gain": 3, "levels": [1, 2], "bands": ["hh"], "channels": "z"},
        {"scale": 2, "levels": -1, "bands": "all"},
        {"gain": 0.5, "levels": 2, "bands": "details", "channels": "xy"}
      ],
      "deformation": 0.25
    })",
                                               "f.json");
  const auto g = synth::resolve_global_gains(filter, 4);
  EXPECT_EQ(original_gain(g, 1, Subband::HH, 2), 3.0f);
  EXPECT_EQ(original_gain(g, 1, Subband::HH, 0), 1.0f);
  EXPECT_EQ(original_gain(g, 1, Subband::HL, 2), 1.0f);
  EXPECT_EQ(original_gain(g, 2, Subband::HH, 2), 3.0f);  // z untouched by the third rule
  EXPECT_EQ(original_gain(g, 2, Subband::HH, 1), 0.5f);
  EXPECT_EQ(original_gain(g, 4, Subband::LL, 1), 2.0f);  // -1 = coarsest, scaled
  EXPECT_EQ(original_gain(g, 4, Subband::HL, 1), 2.0f);
  EXPECT_EQ(original_gain(g, 3, Subband::HL, 1), 1.0f);
  for (std::size_t e : used_entries(4)) EXPECT_EQ(g.deformation[e], 0.25f) << e;
  // Levels the decomposition lacks are skipped: the same filter at 1 level.
  const auto shallow = synth::resolve_global_gains(filter, 1);
  EXPECT_EQ(original_gain(shallow, 1, Subband::HH, 2), 6.0f);  // level 1 is also the coarsest
}

TEST(SynthFilter, PresetKeyAndRegions) {
  const auto filter = synth::parse_filter_json(R"({
      "preset": "smooth-deformation=2",
      "wavelet": "db3",
      "regions": [
        {"disc": {"center": [0.3, 0.6], "radius": 0.1}, "soft_edge": 0.05,
         "original": [{"gain": 2, "levels": [1], "bands": "details"}]},
        {"polygon": [[0, 0], [0.5, 0], [0.5, 0.5]], "wavelet": "haar", "deformation": 0},
        {"proxy_vertices": [3, 7]}
      ]})",
                                               "f.json");
  EXPECT_EQ(filter.wavelet, "db3");
  ASSERT_EQ(filter.regions.size(), 3u);
  EXPECT_EQ(filter.regions[0].shape, synth::RegionShape::disc);
  EXPECT_DOUBLE_EQ(filter.regions[0].center.y, 0.6);
  EXPECT_DOUBLE_EQ(filter.regions[0].soft_edge, 0.05);
  EXPECT_EQ(filter.regions[1].shape, synth::RegionShape::polygon);
  EXPECT_EQ(filter.regions[1].wavelet, "haar");
  EXPECT_EQ(filter.regions[2].proxy_vertices, (std::vector<uint32_t>{3, 7}));
  EXPECT_EQ(filter.regions[2].label, "regions[2]");
  // Region gains: the global ones (smooth-deformation=2) with the region's rules on top.
  const auto g0 = synth::resolve_region_gains(filter, filter.regions[0], 5);
  EXPECT_EQ(original_gain(g0, 1, Subband::LH), 2.0f);
  EXPECT_EQ(original_gain(g0, 2, Subband::LH), 1.0f);
  EXPECT_EQ(deformation_gain(g0, 2, Subband::LH), 0.0f);
  EXPECT_EQ(deformation_gain(g0, 3, Subband::LH), 1.0f);
  const auto g1 = synth::resolve_region_gains(filter, filter.regions[1], 5);
  for (std::size_t e : used_entries(5)) EXPECT_EQ(g1.deformation[e], 0.0f) << e;
}

TEST(SynthFilter, MalformedJsonNamesTheKey) {
  expect_error("{", {"f.json", "not valid JSON"});
  // A number too large for a double: out_of_range in nlohmann::json (found by tests/fuzz).
  expect_error(R"({"original": -18446741e308})", {"f.json: not valid JSON (number overflow parsing"});
  expect_error("[1]", {"top level", "an object"});
  expect_error(R"({"orginal": 1})", {"\"orginal\"", "unknown key"});
  expect_error(R"({"original": "high"})", {"\"original\"", "a gain (number) or a list of rules"});
  expect_error(R"({"original": [{"levels": [1]}]})", {"original[0].gain", "exactly one of"});
  expect_error(R"({"original": [{"gain": 1, "scale": 2}]})", {"original[0].gain"});
  expect_error(R"({"original": [{"gain": "2"}]})", {"original[0].gain", "a number"});
  expect_error(R"({"original": [{"gain": 1, "levels": [0]}]})", {"original[0].levels", "1 = finest"});
  expect_error(R"({"original": [{"gain": 1, "levels": "some"}]})", {"original[0].levels"});
  expect_error(R"({"deformation": [{"gain": 1, "bands": ["xx"]}]})",
               {"deformation[0].bands", "ll, lh, hl, hh"});
  expect_error(R"({"deformation": [{"gain": 1, "channels": "xw"}]})", {"deformation[0].channels", "x, y, z"});
  expect_error(R"({"deformation": [{"gain": 1, "level": 1}]})", {"deformation[0].level", "unknown key"});
  expect_error(R"({"preset": "sharpen"})", {"\"preset\"", "sharpen"});
  expect_error(R"({"wavelet": 3})", {"\"wavelet\"", "wavelet family"});
  expect_error(R"({"regions": {}})", {"\"regions\"", "a list of region objects"});
  expect_error(R"({"regions": [{}]})", {"regions[0]", "exactly one shape key"});
  expect_error(R"({"regions": [{"disc": {"center": [0.5, 0.5], "radius": 0.1}, "polygon": []}]})",
               {"regions[0]", "found 2"});
  expect_error(R"({"regions": [{"disc": {"center": [0.5], "radius": 0.1}}]})",
               {"regions[0].disc.center", "[u, v]"});
  expect_error(R"({"regions": [{"disc": {"center": [0.5, 0.5]}}]})", {"regions[0].disc.radius", "missing"});
  expect_error(R"({"regions": [{"disc": {"center": [0.5, 0.5], "radius": -1}}]})",
               {"regions[0].disc.radius", "> 0"});
  expect_error(R"({"regions": [{"polygon": [[0, 0], [1, 1]]}]})", {"regions[0].polygon", "at least 3"});
  expect_error(R"({"regions": [{"polygon": [[0, 0], [0.5, 0.5], [1, 1]]}]})",
               {"regions[0].polygon", "non-zero area"});
  expect_error(R"({"regions": [{"proxy_vertices": [1, -2]}]})", {"regions[0].proxy_vertices", "indices"});
  expect_error(R"({"regions": [{"proxy_vertices": [1], "soft_edge": 2}]})", {"regions[0].soft_edge"});
  expect_error(R"({"regions": [{"proxy_vertices": [1], "original": [{"gain": 1, "bands": 3}]}]})",
               {"regions[0].original[0].bands"});
}

TEST(SynthFilter, NamedByTheSourceFileName) {
  const auto filter = synth::parse_filter_json(R"({"preset": "smooth-details=1"})", "some/dir/soft.json");
  EXPECT_EQ(filter.name, "soft.json");
  EXPECT_EQ(synth::preset_filter("enhance-details=3").name, "enhance-details=3");
}

}  // namespace
}  // namespace meshwave
