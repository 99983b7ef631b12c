// Issue 22 at the size CI affords (a 1M-vertex case takes about 40 s of the 2-core CI machine
// for the same checks; docs/BENCHMARKS.md "Large assets"): a generated disc of about 250k
// vertices is prepared and filtered from the cache with 1 and 2 threads. The caches, proxies and
// outputs must be the same bytes, the proxy's tiled first phase must have run, and the peak
// memory must stay within 1000 bytes per vertex plus 150 MB (the 1 GB at 1M vertices;
// the filter peaked at 364 MB here, 810 MB at 1M).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "gltf_io/write.h"
#include "host/generate/generate.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(CliLarge, A250kDiscIsTheSameWithOneAndTwoThreads) {
  const fs::path dir = test::temp_dir("cli_large");
  const Mesh mesh = generate::bumpy_disc(566, 886, 12, 5);
  const double vertices = double(mesh.positions.size());
  ASSERT_GT(vertices, 250000);
  const fs::path input = dir / "large.glb";
  io::write_plain_mesh(input, mesh, {});
  const double budget = 1000.0 * vertices + 150e6;  // 150 MB: the 256^2 grid and the Vulkan driver
  std::string caches[2], proxies[2], outputs[2];
  for (int t = 0; t < 2; ++t) {
    const std::string threads = std::to_string(t + 1);
    const fs::path prep = dir / ("prep" + threads), output = dir / ("out" + threads + ".glb");
    const auto prepared = test::run_tool(
        {"prepare", input.string(), "-o", prep.string(), "--threads", threads, "--json", "--quiet"});
    ASSERT_EQ(prepared.exit_code, 0) << prepared.err;
    const auto p = nlohmann::json::parse(prepared.out);
    EXPECT_EQ(p["proxy"]["first_phase_tiles"].get<int>(), 4)
        << "the tiled first phase did not run (2 x 2 tiles at 250k)";
    EXPECT_EQ(p["proxy"]["flipped"].get<int>(), 0);
    EXPECT_EQ(p["parameterization"]["flipped"].get<int>(), 0);
    EXPECT_LE(p["peak_memory_bytes"].get<double>(), budget) << "prepare, " << threads << " thread(s)";
    const auto filtered =
        test::run_tool({"filter", input.string(), "--prep", prep.string(), "--filter", "smooth-details=2",
                        "--threads", threads, "-o", output.string(), "--json", "--quiet"});
    ASSERT_EQ(filtered.exit_code, 0) << filtered.err;
    const auto f = nlohmann::json::parse(filtered.out);
    EXPECT_EQ(f["edit"]["sampling"]["relaxation_iterations"].get<int>(), 0)
        << "the kept grid was relaxed again";
    EXPECT_LE(f["peak_memory_bytes"].get<double>(), budget) << "filter, " << threads << " thread(s)";
    caches[t] = bytes_of(prep / "prepare.cache");
    proxies[t] = bytes_of(prep / "proxy.glb");
    outputs[t] = bytes_of(output);
    ASSERT_FALSE(caches[t].empty() || proxies[t].empty() || outputs[t].empty());
  }
  EXPECT_TRUE(caches[0] == caches[1]) << "prepare.cache differs between 1 and 2 threads";
  EXPECT_TRUE(proxies[0] == proxies[1]) << "proxy.glb differs between 1 and 2 threads";
  EXPECT_TRUE(outputs[0] == outputs[1]) << "the filtered output differs between 1 and 2 threads";
}

}  // namespace
}  // namespace meshwave
