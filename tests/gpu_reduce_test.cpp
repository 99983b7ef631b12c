// The first kernel: GPU reduction against its CPU reference, on fresh seeded
// random inputs of several sizes (including ragged ones and 10M values).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "host/gpu/reduce.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

class ReduceTest : public test::GpuTest {};

std::vector<float> random_values(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

TEST_F(ReduceTest, MatchesCpuReferenceOnManySizes) {
  const std::size_t sizes[] = {0, 1, 255, 256, 4095, 4096, 4097, 100003, 1 << 20, 10'000'000};
  std::uint32_t seed = test::seed(12345);
  for (std::size_t n : sizes) {
    const auto values = random_values(n, seed++);
    double expected = 0, actual = 0, abs_sum = 0;
    gpu::reduce_sum_cpu(expected, values);
    gpu::reduce_sum_gpu(test::gpu(), actual, values);
    for (float v : values) abs_sum += std::abs(v);
    // Float tree summation: error bounded by ~log2(n) * eps * sum|x|.
    const double tolerance = 1e-6 * std::max(1.0, abs_sum) * std::log2(double(n) + 2.0);
    EXPECT_NEAR(actual, expected, tolerance) << "n = " << n;
  }
}

TEST_F(ReduceTest, ExactOnIntegers) {
  std::vector<float> values(3'000'001, 1.0f);
  double sum = 0;
  gpu::reduce_sum_gpu(test::gpu(), sum, values);
  EXPECT_EQ(sum, 3'000'001.0);
}

TEST_F(ReduceTest, RecordsIntoOneSubmissionAndKeepsInput) {
  auto& context = test::gpu();
  const auto values = random_values(50'000, test::seed(7));
  gpu::Buffer input(context, values.size() * 4);
  input.upload(values);
  gpu::Buffer scratch(context, gpu::reduce_scratch_floats(values.size()) * 4);
  gpu::Buffer sums(context, 16);
  gpu::CommandRecorder recorder(context);
  const int t0 = recorder.timestamp();
  gpu::record_reduce_sum(recorder, sums, input, values.size(), scratch);
  const int t1 = recorder.timestamp();
  recorder.submit();
  float sum = 0;
  sums.download(&sum, 4);
  double expected = 0;
  gpu::reduce_sum_cpu(expected, values);
  EXPECT_NEAR(sum, expected, 1e-3);
  EXPECT_GE(recorder.elapsed_ms(t0, t1), 0.0);
  const auto back = input.download_vector<float>(values.size());
  EXPECT_EQ(back, values);
}

// A context of its own, validation and synchronization validation on, not
// the shared one (so its messages are this test's to count).
gpu::ContextOptions private_validated_context() {
  gpu::ContextOptions options;
  options.validation = true;
  options.sync_validation = true;
  options.from_environment = false;
  return options;
}

// The pipeline caches are keyed by context: destroying a context must
// destroy its cached pipelines first (else the layer reports them alive at
// vkDestroyDevice), and a later context, often at the same address, must
// get pipelines of its own.
TEST(GpuContext, ContextsComeAndGoWithoutValidationMessages) {
  const uint64_t before = gpu::Context::validation_message_count();
  for (int round = 0; round < 3; ++round) {
    gpu::Context context(private_validated_context());
    const std::vector<float> values(5000, 1.0f);
    double sum = 0;
    gpu::reduce_sum_gpu(context, sum, values);
    EXPECT_EQ(sum, 5000.0) << "round " << round;
  }
  EXPECT_EQ(gpu::Context::validation_message_count(), before);
}

// Synchronization validation is on: a reduction whose result buffer is
// then filled, recorded into one command buffer without the barrier between
// them, is a write-after-write hazard the layer reports (with the barrier,
// nothing is reported).
TEST(GpuContext, SynchronizationValidationReportsAMissingBarrier) {
  for (const bool with_barrier : {true, false}) {
    gpu::Context context(private_validated_context());
    const auto values = random_values(20'000, test::seed(8));
    gpu::Buffer input(context, values.size() * 4);
    input.upload(values);
    gpu::Buffer scratch(context, gpu::reduce_scratch_floats(values.size()) * 4);
    gpu::Buffer sums(context, 16);
    {
      gpu::CommandRecorder recorder(context);
      gpu::record_reduce_sum(recorder, sums, input, values.size(), scratch);
      recorder.fill(scratch, 0u, 16);
      if (with_barrier) recorder.barrier();
      recorder.fill(scratch, 1u, 16);
      recorder.submit();
    }
    const auto messages = context.take_validation_messages();
    bool hazard = false;
    for (const auto& m : messages) hazard = hazard || m.find("SYNC-HAZARD") != std::string::npos;
    if (with_barrier)
      EXPECT_TRUE(messages.empty()) << messages.size() << " message(s), the first: " << messages.front();
    else
      EXPECT_TRUE(hazard) << messages.size() << " message(s) and no SYNC-HAZARD among them";
  }
}

}  // namespace
}  // namespace meshwave
