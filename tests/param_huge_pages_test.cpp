// The large-block allocator behind the parameterization's sparse solve (host/param/huge_pages.h):
// malloc/calloc/realloc/free contracts across the small/mapped threshold, contents kept. ctest
// runs it twice: with malloc only (the default) and with MESHWAVE_HUGE_PAGES=1 (mapped blocks).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "host/param/huge_pages.h"
#include "tests/support/test_support.h"

namespace meshwave::param {
namespace {

// Fills `bytes` bytes with a seeded pattern; checks a prefix against the same pattern.
void fill(void* p, size_t bytes, uint32_t seed) {
  std::mt19937 rng(seed);
  auto* b = static_cast<uint8_t*>(p);
  for (size_t i = 0; i < bytes; ++i) b[i] = uint8_t(rng());
}
size_t first_mismatch(const void* p, size_t bytes, uint32_t seed) {
  std::mt19937 rng(seed);
  const auto* b = static_cast<const uint8_t*>(p);
  for (size_t i = 0; i < bytes; ++i)
    if (b[i] != uint8_t(rng())) return i;
  return SIZE_MAX;
}

// The run gets the allocator its environment asks for (MESHWAVE_EXPECT_HUGE_PAGES says which
// ctest meant).
TEST(HugePages, TheSwitchIsTheEnvironments) {
  const char* expect = std::getenv("MESHWAVE_EXPECT_HUGE_PAGES");
  EXPECT_EQ(memory::huge_pages_enabled(), expect && std::strcmp(expect, "1") == 0);
}

TEST(HugePages, AllocateIsAlignedAndWritable) {
  for (size_t bytes : {size_t(1), size_t(1000), memory::kHugeBlockBytes - 1, memory::kHugeBlockBytes,
                       size_t(5) << 20, (size_t(2) << 20) - 64}) {
    void* p = memory::allocate(bytes);
    ASSERT_NE(p, nullptr) << bytes;
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % 64, 0u) << bytes;
    fill(p, bytes, test::seed(7));
    EXPECT_EQ(first_mismatch(p, bytes, test::seed(7)), SIZE_MAX) << bytes;
    memory::release(p);
  }
  memory::release(nullptr);  // like free(nullptr)
}

TEST(HugePages, AllocateZeroedIsZero) {
  for (size_t count : {size_t(10), size_t(300000)}) {  // below and above the threshold
    auto* p = static_cast<const double*>(memory::allocate_zeroed(count, sizeof(double)));
    ASSERT_NE(p, nullptr);
    size_t nonzero = SIZE_MAX;
    for (size_t i = 0; i < count && nonzero == SIZE_MAX; ++i)
      if (p[i] != 0.0) nonzero = i;
    EXPECT_EQ(nonzero, SIZE_MAX) << count << " doubles: first nonzero index";
    memory::release(const_cast<double*>(p));
  }
  EXPECT_EQ(memory::allocate_zeroed(SIZE_MAX / 2, 4), nullptr);  // count * size overflows
}

TEST(HugePages, ReallocateKeepsContentsAcrossTheThreshold) {
  // small -> small -> mapped -> larger mapped -> shrunk mapped -> small: each step keeps the
  // common prefix, as realloc does.
  const size_t steps[] = {100, 5000, size_t(3) << 20, size_t(9) << 20, size_t(1) << 21, 2000};
  size_t bytes = 64;
  void* p = memory::allocate(bytes);
  fill(p, bytes, test::seed(1));
  for (size_t next : steps) {
    void* q = memory::reallocate(p, next);
    ASSERT_NE(q, nullptr) << next;
    const size_t kept = std::min(bytes, next);
    EXPECT_EQ(first_mismatch(q, kept, test::seed(1)), SIZE_MAX) << bytes << " -> " << next;
    fill(q, next, test::seed(1));
    p = q;
    bytes = next;
  }
  memory::release(p);
  void* fresh = memory::reallocate(nullptr, 100);  // like realloc(nullptr, n)
  ASSERT_NE(fresh, nullptr);
  memory::release(fresh);
}

TEST(HugePages, VectorWithTheAllocator) {
  memory::HugeVector<double> v(500000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = double(i);
  v.resize(2000000, -1.0);
  EXPECT_EQ(v[499999], 499999.0);
  EXPECT_EQ(v[1999999], -1.0);
  v.shrink_to_fit();
  EXPECT_EQ(v[12345], 12345.0);
}

}  // namespace
}  // namespace meshwave::param
