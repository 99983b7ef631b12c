// libFuzzer harness: the prepare-cache reader (host/pipeline/prepare_cache.h
// parse_prepare_cache_entries, then decode_prepared of every entry) with a
// fixed key and mesh, the ones tests/fuzz/make_seeds.cpp writes its seed
// with. The key and the checksums are 64-bit comparisons, which libFuzzer's
// comparison tracing learns to satisfy, so mutated payloads are decoded too.
#include <cstddef>
#include <cstdint>
#include <span>

#include "host/pipeline/prepare_cache.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const meshwave::Mesh mesh = meshwave::fuzz::prepare_cache_mesh();
  meshwave::PrepareCacheKey key;
  key.input_hash = meshwave::fuzz::kPrepareCacheInputHash;
  key.options = meshwave::fuzz::kPrepareCacheOptions;
  meshwave::fuzz::guarded([&] {
    const auto entries = meshwave::parse_prepare_cache_entries(std::span(data, size), "fuzz.cache", key);
    for (const meshwave::PreparedEntry& entry : entries)
      (void)meshwave::decode_prepared(entry, mesh, "fuzz.cache");
  });
  return 0;
}
