// GoogleTest main for every test executable. Besides GpuTest's per-test
// check, a listener is a backstop: any Vulkan validation message recorded
// during a test that is not a GpuTest is printed with the test's name and
// fails the run. Another prints the base seed of the test data with every
// failing test.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/support/test_support.h"

namespace {

class ValidationListener : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    meshwave::gpu::Context* context = meshwave::gpu::Context::shared_if_created();
    if (!context) return;
    const auto messages = context->take_validation_messages();
    for (const auto& m : messages)
      std::fprintf(stderr, "[%s.%s] Vulkan validation message: %s\n", info.test_suite_name(), info.name(),
                   m.c_str());
    if (!messages.empty()) failed_ = true;
  }
  static bool failed_;
};
bool ValidationListener::failed_ = false;

// Prints the base seed with every failing test, so the failure can be replayed
// (tests/support/test_support.h seed()).
class SeedListener : public ::testing::EmptyTestEventListener {
 public:
  void OnTestEnd(const ::testing::TestInfo& info) override {
    if (!info.result()->Failed()) return;
    std::fprintf(stderr,
                 "[%s.%s] failed with MESHWAVE_TEST_SEED=%u (set it to replay the test's random data)\n",
                 info.test_suite_name(), info.name(), meshwave::test::base_seed());
  }
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new ValidationListener);
  ::testing::UnitTest::GetInstance()->listeners().Append(new SeedListener);
  // The shared context's teardown is checked too: it is destroyed at exit,
  // after the tests' cached sessions (the pipeline caches drop their entries
  // first), and a validation message then ends the process with exit 1.
  meshwave::gpu::Context::exit_on_teardown_messages(1);
  const int result = RUN_ALL_TESTS();
  return result != 0 ? result : (ValidationListener::failed_ ? 1 : 0);
}
