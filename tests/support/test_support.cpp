#include "tests/support/test_support.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

namespace meshwave::test {

std::filesystem::path shared_data(const std::string& name) {
  std::filesystem::path dir;
  if (const char* env = std::getenv("MESHWAVE_SHARED_DATA"); env && *env)
    dir = env;
  else
    dir = std::filesystem::path(MESHWAVE_SOURCE_DIR) / ".." / "shared" / "data";
  std::error_code ec;
  const auto path = dir / name;
  if (!std::filesystem::exists(path, ec)) return {};
  return path;
}

std::uint32_t base_seed() {
  static const std::uint32_t base = [] {
    const char* env = std::getenv("MESHWAVE_TEST_SEED");
    if (!env || !*env) return std::uint32_t(0);
    if (std::string(env) == "random") {
      const std::uint32_t fresh = std::random_device{}();
      std::fprintf(stderr, "MESHWAVE_TEST_SEED=random: this run's base seed is %u\n", fresh);
      return fresh;
    }
    char* end = nullptr;
    const unsigned long long value = std::strtoull(env, &end, 10);
    if (*end != '\0' || value > 0xffffffffull || env[0] == '-') {
      std::fprintf(stderr, "MESHWAVE_TEST_SEED='%s' is neither a number in [0, 2^32) nor \"random\"\n", env);
      std::abort();
    }
    return std::uint32_t(value);
  }();
  return base;
}

std::uint32_t seed(std::uint32_t stream) {
  return base_seed() + stream;
}

gpu::Context& gpu() {
  return gpu::Context::shared();
}

void GpuTest::SetUp() {
  // Discard messages from before this test so each test answers for its own.
  (void)gpu().take_validation_messages();
}

void GpuTest::TearDown() {
  const auto messages = gpu().take_validation_messages();
  for (const auto& m : messages) ADD_FAILURE() << "Vulkan validation message: " << m;
  EXPECT_TRUE(messages.empty()) << messages.size() << " validation message(s)";
}

std::filesystem::path temp_dir(const std::string& tag) {
  // Not test data: a random suffix keeps the folders of reruns apart.
  static std::mt19937_64 rng(std::random_device{}());
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = tag;
  if (info) name = std::string(info->test_suite_name()) + "." + info->name() + "." + tag;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  const auto dir = std::filesystem::path(MESHWAVE_BINARY_DIR) / "test-output" /
                   (name + "-" + std::to_string(rng() % 100000000));
  std::filesystem::create_directories(dir);
  return dir;
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

ToolResult run_shell(const std::string& command) {
  const auto dir = temp_dir("shell");
  const auto out = dir / "stdout", err = dir / "stderr";
  const std::string full =
      command + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
  const int status = std::system(full.c_str());
  ToolResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = slurp(out);
  result.err = slurp(err);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return result;
}

ToolResult run_tool(const std::vector<std::string>& args) {
  return run_tool(args, {});
}

ToolResult run_tool(const std::vector<std::string>& args, const std::vector<std::string>& environment) {
  std::string command = environment.empty() ? "" : "env ";
  for (const auto& e : environment) command += shell_quote(e) + " ";
  command += shell_quote(MESHWAVE_TOOL);
  for (const auto& a : args) command += " " + shell_quote(a);
  return run_shell(command);
}

ValidatorReport validate_gltf(const std::filesystem::path& file) {
  ValidatorReport report;
  const char* script = std::getenv("MESHWAVE_GLTF_VALIDATOR");
  const std::string validator =
      script && *script ? script : std::string(MESHWAVE_SOURCE_DIR) + "/tools/gltf_validate.js";
  const ToolResult r = run_shell("node " + shell_quote(validator) + " " + shell_quote(file.string()));
  if (r.exit_code == 2 || r.out.empty()) {
    ADD_FAILURE() << "glTF validator did not run on " << file << " (run tools/setup.sh: needs node and "
                  << "npm ci for gltf-validator): " << r.err;
    return report;
  }
  try {
    const auto j = nlohmann::json::parse(r.out);
    report.errors = j.at("errors").get<int>();
    report.warnings = j.at("warnings").get<int>();
    report.infos = j.at("infos").get<int>();
    report.json = r.out;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "cannot parse validator output for " << file << ": " << e.what() << "\n" << r.out;
  }
  return report;
}

bool gltf_transform(const std::vector<std::string>& args) {
  const std::string cli = std::string(MESHWAVE_SOURCE_DIR) + "/node_modules/@gltf-transform/cli/bin/cli.js";
  if (!std::filesystem::exists(cli)) {
    ADD_FAILURE() << "glTF-Transform is missing (" << cli << "): run tools/setup.sh (npm ci)";
    return false;
  }
  std::string command = "node " + shell_quote(cli);
  for (const std::string& a : args) command += " " + shell_quote(a);
  const ToolResult r = run_shell(command);
  if (r.exit_code != 0) {
    ADD_FAILURE() << command << " failed (exit " << r.exit_code << "): " << r.err << r.out;
    return false;
  }
  return true;
}

std::string python() {
  const char* env = std::getenv("MESHWAVE_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

}  // namespace meshwave::test
