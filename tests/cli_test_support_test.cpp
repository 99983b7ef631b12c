// The test support itself (tests/support): seeds of random test data come
// from MESHWAVE_TEST_SEED and a failing test prints its base seed (each case
// runs this executable again in a child process with the environment it
// needs, so the parent's own seed and results are left alone), and a crashed
// process is an exit code no test expects; the one comparison of a result
// with its reference, and its NaN policy.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <glm/vec3.hpp>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

// This test executable, run with `environment` and a gtest filter.
test::ToolResult run_self(const std::string& environment, const std::string& filter) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  return test::run_shell(environment + " '" + self.string() + "' --gtest_filter=" + filter);
}

// Helpers of the cases below: they only do something in a child process.
TEST(TestSupportChild, PrintsSeeds) {
  if (!std::getenv("MESHWAVE_TEST_SUPPORT_CHILD")) GTEST_SKIP() << "run by TestSupport.* in a child process";
  std::printf("seed(0)=%u seed(3)=%u\n", test::seed(0), test::seed(3));
}
TEST(TestSupportChild, Fails) {
  if (!std::getenv("MESHWAVE_TEST_SUPPORT_CHILD")) GTEST_SKIP() << "run by TestSupport.* in a child process";
  ADD_FAILURE() << "failing on purpose";
}

TEST(TestSupport, SeedsComeFromMeshwaveTestSeed) {
  auto r = run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=", "TestSupportChild.PrintsSeeds");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed(0)=0 seed(3)=3"), std::string::npos) << "unset: base 0\n" << r.out;
  r = run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=1000", "TestSupportChild.PrintsSeeds");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed(0)=1000 seed(3)=1003"), std::string::npos) << r.out;
  r = run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=4294967295", "TestSupportChild.PrintsSeeds");
  EXPECT_NE(r.out.find("seed(0)=4294967295 seed(3)=2"), std::string::npos) << "mod 2^32\n" << r.out;
  // "random": a fresh base, printed, and used.
  r = run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=random", "TestSupportChild.PrintsSeeds");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  unsigned base = 0, s0 = 1, s3 = 0;
  const std::size_t at = r.err.find("base seed is ");
  ASSERT_NE(at, std::string::npos) << r.err;
  ASSERT_EQ(std::sscanf(r.err.c_str() + at, "base seed is %u", &base), 1) << r.err;
  ASSERT_EQ(std::sscanf(r.out.c_str() + r.out.find("seed(0)="), "seed(0)=%u seed(3)=%u", &s0, &s3), 2)
      << r.out;
  EXPECT_EQ(s0, base);
  EXPECT_EQ(s3, base + 3u);
  // Anything else is refused loudly rather than read as 0.
  r = run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=12x", "TestSupportChild.PrintsSeeds");
  EXPECT_EQ(r.exit_code, 128 + 6) << "abort\n" << r.out << r.err;
  EXPECT_NE(r.err.find("MESHWAVE_TEST_SEED='12x'"), std::string::npos) << r.err;
}

TEST(TestSupport, AFailingTestPrintsItsSeed) {
  const auto r = run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=77", "TestSupportChild.Fails");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("[TestSupportChild.Fails] failed with MESHWAVE_TEST_SEED=77"), std::string::npos)
      << r.err;
  const auto ok =
      run_self("MESHWAVE_TEST_SUPPORT_CHILD=1 MESHWAVE_TEST_SEED=77", "TestSupportChild.PrintsSeeds");
  EXPECT_EQ(ok.err.find("failed with"), std::string::npos) << "only failures print it\n" << ok.err;
}

// The tool's exit code as a test sees it: a process killed by a signal is
// 128 + the signal, which no test expects, so a crash always fails its test.
TEST(TestSupport, ACrashIsAnExitCodeNoTestExpects) {
  EXPECT_EQ(test::run_shell("kill -SEGV $$").exit_code, 128 + SIGSEGV);
  EXPECT_EQ(test::run_shell("kill -ABRT $$").exit_code, 128 + SIGABRT);
  EXPECT_EQ(test::run_shell("exit 3").exit_code, 3);
  EXPECT_EQ(test::run_shell("true").exit_code, 0);
}

// The one comparison of a result with its reference (tests/support/compare.h).
TEST(TestSupport, CompareNamesTheFirstFailure) {
  const std::vector<double> expected = {1, 2, 3, 4}, same = expected;
  test::Comparison c = test::compare(expected, same, 0.0);
  EXPECT_TRUE(c.ok()) << c.describe();
  EXPECT_EQ(c.max_error, 0.0);
  EXPECT_EQ(c.first_failure, -1);
  const std::vector<float> actual = {1.0f, 2.05f, 3.5f, 4.25f};
  c = test::compare(expected, actual, 0.1);
  EXPECT_FALSE(c.ok());
  EXPECT_EQ(c.failures, 2u);
  EXPECT_EQ(c.first_failure, 2);
  EXPECT_EQ(c.argmax, 2u);
  EXPECT_NEAR(c.max_error, 0.5, 1e-9);
  EXPECT_NEAR(c.mean_error, (0.05 + 0.5 + 0.25) / 4, 1e-7);
  EXPECT_NE(c.describe().find("2 of 4 over 0.1, first at 2 (expected 3, got 3.5)"), std::string::npos)
      << c.describe();
  // Vectors: the largest component, or the Euclidean distance.
  const std::vector<glm::dvec3> a = {{0, 0, 0}}, b = {{0.3, 0.4, 0}};
  EXPECT_NEAR(test::compare(a, b, 1.0).max_error, 0.4, 1e-12);
  EXPECT_NEAR(test::compare(a, b, 1.0, test::EuclideanDistance{}).max_error, 0.5, 1e-12);
  // Different sizes are a failure of the calling test.
  const std::vector<double> shorter = {1, 2, 3};
  EXPECT_NONFATAL_FAILURE(c = test::compare(expected, shorter, 1.0), "different sizes");
  EXPECT_FALSE(c.ok());
}

TEST(TestSupport, CompareFailsOnNaNAnywhere) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> expected = {1, 2, 3}, with_nan = {1, nan, 3}, with_inf = {1, inf, 3};
  for (const auto& [a, b] : {std::pair{expected, with_nan}, std::pair{with_nan, expected},
                             std::pair{with_nan, with_nan}, std::pair{with_inf, with_inf}}) {
    const test::Comparison c = test::compare(a, b, 1e30);
    EXPECT_FALSE(c.ok()) << c.describe();
    EXPECT_EQ(c.first_failure, 1) << c.describe();
    EXPECT_EQ(c.argmax, 1u) << c.describe();
    EXPECT_EQ(c.nan_count, 1u) << c.describe();
    EXPECT_EQ(c.max_error, inf) << "every threshold on the max fails";
    EXPECT_EQ(c.mean_error, inf) << "every threshold on the mean fails";
  }
  // A NaN component of a vector (std::max would drop it).
  const std::vector<glm::vec3> u = {{0, 0, 0}}, v = {{0, float(nan), 0}};
  EXPECT_FALSE(test::compare(u, v, 1.0).ok());
  EXPECT_FALSE(test::compare(u, v, 1.0, test::EuclideanDistance{}).ok());
}

}  // namespace
}  // namespace meshwave
