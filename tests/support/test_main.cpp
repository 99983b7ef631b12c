// GoogleTest main for every test executable. Besides GpuTest's per-test
// check, a listener is a backstop: any Vulkan validation message recorded
// during a test that is not a GpuTest is printed with the test's name and
// fails the run.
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

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(new ValidationListener);
  const int result = RUN_ALL_TESTS();
  return result != 0 ? result : (ValidationListener::failed_ ? 1 : 0);
}
