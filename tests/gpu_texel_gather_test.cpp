// The texel-buffer binding path of host/gpu against its CPU reference: fresh
// seeded values and random indices, views at offset 0 and inside a buffer.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "host/common/errors.h"
#include "host/gpu/texel_gather.h"
#include "tests/support/compare.h"
#include "tests/support/test_support.h"

namespace meshwave {
namespace {

class TexelGatherTest : public test::GpuTest {};

TEST_F(TexelGatherTest, MatchesCpuReferenceAtOffsets) {
  std::mt19937 rng(test::seed(20261214));
  for (const std::size_t count : {1u, 63u, 64u, 1000u, 70001u}) {
    for (const std::size_t offset_texels : {0u, 1u, 17u}) {
      std::vector<float> values(4 * count);
      std::uniform_real_distribution<float> value(-100.0f, 100.0f);
      for (float& v : values) v = value(rng);
      std::vector<uint32_t> indices(count * 2 + 3);
      std::uniform_int_distribution<uint32_t> index(0, static_cast<uint32_t>(count - 1));
      for (uint32_t& i : indices) i = index(rng);
      std::vector<float> expected(4 * indices.size()), actual(4 * indices.size(), -1.0f);
      gpu::texel_gather_cpu(expected, values, indices);
      gpu::texel_gather_gpu(test::gpu(), actual, values, indices, offset_texels);
      // A gather copies bits: exact.
      const test::Comparison d = test::compare(expected, actual, 0.0);
      ASSERT_TRUE(d.ok()) << "count " << count << ", view offset " << offset_texels
                          << " texels: " << d.describe();
    }
  }
}

TEST_F(TexelGatherTest, RejectsIndexOutOfRange) {
  const std::vector<float> values(8, 1.0f);
  const std::vector<uint32_t> indices = {0, 2};
  std::vector<float> out(8);
  EXPECT_THROW(gpu::texel_gather_cpu(out, values, indices), InputError);
  EXPECT_THROW(gpu::texel_gather_gpu(test::gpu(), out, values, indices), InputError);
}

}  // namespace
}  // namespace meshwave
