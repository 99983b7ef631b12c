// Proxy edit scripts: selections, transforms, order, warnings and malformed
// input (errors name the key and the expected form).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <random>
#include <vector>

#include "host/common/errors.h"
#include "host/pipeline/edits.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

using pipeline::apply_edit_script;
using pipeline::parse_edit_script;

// A 5 x 5 x 1 lattice: vertex i = (i % 5, i / 5, 0).
std::vector<glm::dvec3> lattice() {
  std::vector<glm::dvec3> p;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) p.push_back({double(x), double(y), 0.0});
  return p;
}

void expect_near(const glm::dvec3& a, const glm::dvec3& b, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, 1e-12) << what;
  EXPECT_NEAR(a.y, b.y, 1e-12) << what;
  EXPECT_NEAR(a.z, b.z, 1e-12) << what;
}

void expect_error(const std::string& json, std::initializer_list<std::string> needles) {
  try {
    parse_edit_script(json, "e.json");
    ADD_FAILURE() << "no error for " << json;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& needle : needles)
      EXPECT_NE(message.find(needle), std::string::npos)
          << "message '" << message << "' lacks '" << needle << "'";
  }
}

TEST(PipelineEdits, TranslateSelectedIndicesOnly) {
  const auto input = lattice();
  const auto script = parse_edit_script(R"({"operations": [
      {"select": {"indices": [0, 7, 7]}, "translate": [0, 0, 2]}]})",
                                        "e.json");
  pipeline::EditReport report;
  const auto out = apply_edit_script(script, input, {}, &report);
  ASSERT_EQ(report.selected, (std::vector<std::size_t>{2}));  // duplicates count once
  EXPECT_TRUE(report.warnings.empty());
  for (std::size_t i = 0; i < input.size(); ++i)
    expect_near(out[i], input[i] + glm::dvec3(0, 0, (i == 0 || i == 7) ? 2.0 : 0.0),
                "vertex " + std::to_string(i));
}

TEST(PipelineEdits, SphereAndBoxSelections) {
  const auto input = lattice();
  // Sphere of radius 1 around (2, 2, 0): the centre and its 4 axis neighbours
  // (on the sphere counts as inside); box x in [3, 4], y in [0, 1]: 4 vertices.
  const auto script = parse_edit_script(R"([
      {"select": {"sphere": {"center": [2, 2, 0], "radius": 1}}, "translate": [0, 0, 1]},
      {"select": {"box": {"min": [3, 0, -1], "max": [4, 1, 1]}}, "translate": [0, 0, -1]}])",
                                        "e.json");
  pipeline::EditReport report;
  const auto out = apply_edit_script(script, input, {}, &report);
  EXPECT_EQ(report.selected, (std::vector<std::size_t>{5, 4}));
  for (std::size_t i = 0; i < input.size(); ++i) {
    const double dx = input[i].x - 2, dy = input[i].y - 2;
    double z = dx * dx + dy * dy <= 1 ? 1.0 : 0.0;
    if (input[i].x >= 3 && input[i].y <= 1) z -= 1.0;
    expect_near(out[i], {input[i].x, input[i].y, z}, "vertex " + std::to_string(i));
  }
}

TEST(PipelineEdits, RotateAndScaleAboutPivots) {
  const auto input = lattice();
  const auto script = parse_edit_script(R"({"operations": [
      {"select": {"indices": [4]}, "rotate": {"axis": [0, 0, 2], "degrees": 90, "pivot": [0, 0, 0]}},
      {"select": {"indices": [24]}, "scale": {"factor": [2, 1, 3], "pivot": [1, 1, 1]}},
      {"select": {"indices": [20, 22]}, "scale": {"factor": 0}},
      {"select": {"indices": [10, 12]}, "rotate": {"axis": [0, 1, 0], "degrees": 180}}]})",
                                        "e.json");
  const auto out = apply_edit_script(script, input);
  expect_near(out[4], {0, 4, 0}, "rotated (4, 0, 0) by 90 degrees about z");
  expect_near(out[24], {1 + 2 * 3, 4, 1 - 3}, "scaled (4, 4, 0) about (1, 1, 1)");
  expect_near(out[20], {1, 4, 0}, "scaled to the centroid of 20 and 22");
  expect_near(out[22], {1, 4, 0}, "scaled to the centroid of 20 and 22");
  expect_near(out[10], {2, 2, 0}, "half turn about y through the centroid (1, 2, 0)");
  expect_near(out[12], {0, 2, 0}, "half turn about y through the centroid (1, 2, 0)");
  expect_near(out[11], input[11], "unselected");
}

TEST(PipelineEdits, RigidMotionsKeepDistances) {
  std::mt19937 rng(test::seed(17));
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<glm::dvec3> input(50);
  for (auto& p : input) p = {unit(rng), unit(rng), unit(rng)};
  const auto script = parse_edit_script(R"([
      {"select": "all", "rotate": {"axis": [1, 2, 3], "degrees": 37, "pivot": [0.1, 0.2, 0.3]}},
      {"select": "all", "translate": [5, -2, 1]},
      {"select": "all", "rotate": {"axis": [-1, 0, 1], "degrees": -123}}])",
                                        "e.json");
  const auto out = apply_edit_script(script, input);
  for (std::size_t i = 1; i < input.size(); ++i)
    EXPECT_NEAR(glm::length(out[i] - out[0]), glm::length(input[i] - input[0]), 1e-12) << i;
}

TEST(PipelineEdits, OperationsRunInOrderAndSelectOnTheInput) {
  const auto input = lattice();
  // Move vertex 0 to (2, 2, 5); then select a small sphere around (2, 2, 5).
  const auto script = parse_edit_script(R"([
      {"select": {"indices": [0]}, "translate": [2, 2, 5]},
      {"select": {"sphere": {"center": [2, 2, 5], "radius": 0.1}}, "translate": [0, 0, 1]},
      {"select": {"indices": [0]}, "scale": {"factor": 2, "pivot": [0, 0, 0]}}])",
                                        "e.json");
  pipeline::EditReport report;
  const auto from_input = apply_edit_script(script, input, {}, &report);
  expect_near(from_input[0], {4, 4, 10}, "translate then scale, sphere empty on the input positions");
  EXPECT_EQ(report.selected, (std::vector<std::size_t>{1, 0, 1}));
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("operations[1]"), std::string::npos) << report.warnings[0];
  EXPECT_NE(report.warnings[0].find("matches no proxy vertex"), std::string::npos) << report.warnings[0];
  pipeline::EditOptions current;
  current.select_from = pipeline::SelectFrom::current;
  pipeline::EditReport report_current;
  const auto from_current = apply_edit_script(script, input, current, &report_current);
  expect_near(from_current[0], {4, 4, 12}, "the sphere finds the moved vertex");
  EXPECT_TRUE(report_current.warnings.empty());
}

TEST(PipelineEdits, OutOfRangeIndexIsAnError) {
  const auto script =
      parse_edit_script(R"([{"select": {"indices": [3, 25]}, "translate": [1, 0, 0]}])", "e.json");
  try {
    apply_edit_script(script, lattice());
    ADD_FAILURE();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("operations[0].select.indices"), std::string::npos) << m;
    EXPECT_NE(m.find("index 25"), std::string::npos) << m;
    EXPECT_NE(m.find("25 vertices"), std::string::npos) << m;
  }
}

TEST(PipelineEdits, MalformedScriptsNameTheKey) {
  expect_error("{\"operations\": [", {"e.json", "not valid JSON"});
  // nlohmann::json throws out_of_range, not parse_error, for a number too large for a double
  // (found by tests/fuzz: it escaped as an internal error, exit 3).
  expect_error(R"([{"select": "all", "translate": [1e999, 0, 0]}])",
               {"e.json: not valid JSON (number overflow parsing '1e999')"});
  expect_error("{}", {"\"operations\"", "missing"});
  expect_error(R"({"operations": {}})", {"\"operations\"", "a list of operations"});
  expect_error(R"({"ops": []})", {"(top level).ops", "unknown key"});
  expect_error(R"([3])", {"operations[0]", "an operation"});
  expect_error(R"([{"translate": [0, 0, 1]}])", {"operations[0].select", "missing"});
  expect_error(R"([{"select": "some", "translate": [0, 0, 1]}])", {"operations[0].select", "\"all\""});
  expect_error(R"([{"select": "all"}])", {"operations[0]", "exactly one transform key", "found 0"});
  expect_error(R"([{"select": "all", "translate": [0, 0, 1], "scale": {"factor": 2}}])", {"found 2"});
  expect_error(R"([{"select": "all", "move": [0, 0, 1]}])", {"operations[0].move", "unknown key"});
  expect_error(R"([{"select": "all", "translate": [0, 1]}])", {"operations[0].translate", "[x, y, z]"});
  expect_error(R"([{"select": "all", "translate": [0, "a", 1]}])", {"operations[0].translate"});
  expect_error(R"([{"select": {"indices": []}, "translate": [0, 0, 1]}])", {"operations[0].select.indices"});
  expect_error(R"([{"select": {"indices": [1.5]}, "translate": [0, 0, 1]}])",
               {"operations[0].select.indices"});
  expect_error(R"([{"select": {"sphere": {"center": [0, 0, 0]}}, "translate": [0, 0, 1]}])",
               {"operations[0].select.sphere.radius", "missing"});
  expect_error(R"([{"select": {"sphere": {"center": [0, 0, 0], "radius": -1}}, "translate": [0, 0, 1]}])",
               {"operations[0].select.sphere.radius", ">= 0"});
  expect_error(R"([{"select": {"box": {"min": [0, 0, 0], "max": [1, -1, 1]}}, "translate": [0, 0, 1]}])",
               {"operations[0].select.box", "min <= max"});
  expect_error(R"([{"select": {"indices": [1], "box": {}}, "translate": [0, 0, 1]}])",
               {"operations[0].select", "exactly one of"});
  expect_error(R"([{"select": {"ball": {}}, "translate": [0, 0, 1]}])",
               {"operations[0].select.ball", "unknown key"});
  expect_error(R"([{"select": "all", "rotate": {"axis": [0, 0, 0], "degrees": 10}}])",
               {"operations[0].rotate.axis", "non-zero"});
  expect_error(R"([{"select": "all", "rotate": {"axis": [0, 0, 1]}}])",
               {"operations[0].rotate.degrees", "missing"});
  expect_error(R"([{"select": "all", "rotate": {"axis": [0, 0, 1], "degrees": 10, "pivot": 3}}])",
               {"operations[0].rotate.pivot"});
  expect_error(R"([{"select": "all", "scale": 2}])", {"operations[0].scale", "factor"});
  expect_error(R"([{"select": "all", "scale": {"factor": [1, 2]}}])", {"operations[0].scale.factor"});
}

TEST(PipelineEdits, LoadsAFile) {
  const auto path = test::temp_dir("pipeline_edits") / "lift.json";
  { std::ofstream(path) << R"({"operations": [{"select": "all", "translate": [0, 0, 0.5]}]})"; }
  const auto script = pipeline::load_edit_script(path);
  ASSERT_EQ(script.operations.size(), 1u);
  EXPECT_EQ(script.source, path.string());
  EXPECT_THROW(pipeline::load_edit_script(path.parent_path() / "missing.json"), Error);
}

}  // namespace
}  // namespace meshwave
