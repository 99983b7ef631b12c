#include "host/common/hash.h"

#include <cstring>

namespace meshwave {

uint64_t hash64(std::span<const uint8_t> bytes, uint64_t seed) {
  uint64_t h = seed;
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    uint64_t word;
    std::memcpy(&word, bytes.data() + i, sizeof word);
    h = (h ^ word) * 0x100000001b3ull;
    h ^= h >> 32;
  }
  for (; i < bytes.size(); ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace meshwave
