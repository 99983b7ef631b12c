// Shared helpers for the GoogleTest suite: the shared data folder, the GPU
// context with validation, running the tool, the Khronos glTF validator,
// PyWavelets, temporary folders.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "host/gpu/context.h"

namespace meshwave::test {

// Path of ../shared/data/<name>, or empty when the folder is absent (a user's
// fresh clone). Use MESHWAVE_SHARED_DATA_OR_SKIP in tests.
std::filesystem::path shared_data(const std::string& name);

// Skips the test with a message naming ../shared/data when it is missing.
#define MESHWAVE_SHARED_DATA_OR_SKIP(var, name)                          \
  const std::filesystem::path var = ::meshwave::test::shared_data(name); \
  if (var.empty())                                                       \
  GTEST_SKIP() << "needs ../shared/data/" << (name)                      \
               << " (the shared test data beside the checkout; absent in a fresh clone)"

// The process-wide GPU context (validation on under ctest). Fails the test
// when there is no device: CI always has lavapipe.
gpu::Context& gpu();

// Fixture for every test that touches the GPU: fails the test on any
// validation message recorded while it ran.
class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
};

// Every seed of random test data comes from here, so that a failure can be
// replayed. The run's base seed is MESHWAVE_TEST_SEED (a decimal number, or
// "random" for a fresh one per test process) and 0 when it is unset, so a
// plain run uses the same data every time; seed(stream) is base + stream
// (mod 2^32): a test names its streams (the numbers it used to seed with), and
// MESHWAVE_TEST_SEED=S moves every stream of every test at once. A failing
// test prints the base (tests/support/test_main.cpp): rerun it with
// MESHWAVE_TEST_SEED set to that value. (The procedural meshes of
// host/generate take a seed as part of the shape, like a size: bumpy_disc(14,
// 40, 5, 3) is one fixture mesh, and tests pass those literally.)
std::uint32_t base_seed();
std::uint32_t seed(std::uint32_t stream);

// A fresh empty directory under the build tree, removed at exit unless the
// test failed.
std::filesystem::path temp_dir(const std::string& tag);

struct ToolResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs the built `meshwave` with arguments (shell-quoted here), capturing both streams.
ToolResult run_tool(const std::vector<std::string>& args);
// The same with variables set in its environment ("NAME=value" each).
ToolResult run_tool(const std::vector<std::string>& args, const std::vector<std::string>& environment);

// Runs a shell command, capturing stdout and stderr.
ToolResult run_shell(const std::string& command);

struct ValidatorReport {
  int errors = -1;
  int warnings = -1;
  int infos = -1;
  std::string json;  // the validator's one-line JSON report
};
// Runs the Khronos glTF validator (node tools/gltf_validate.js) on a file.
// Fails the test (not skips) when node or the validator is missing.
ValidatorReport validate_gltf(const std::filesystem::path& file);

// Runs glTF-Transform's command line (npm @gltf-transform/cli, pinned in
// package.json and installed by tools/setup.sh) as `gltf-transform ARGS...`.
// Fails the test (not skips) when it is missing or exits non-zero.
bool gltf_transform(const std::vector<std::string>& args);

// The python3 that has PyWavelets (Debian's /usr/bin/python3 by default).
std::string python();

}  // namespace meshwave::test
