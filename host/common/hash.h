// The 64-bit content hash of the prepare cache (host/pipeline/prepare_cache.h: its key over
// the input's bytes, its payload checksums) and of a loaded file (gltf_io/asset.h:
// Asset::file_hash).
#pragma once

#include <cstdint>
#include <span>

namespace meshwave {

// Continues from `seed`: FNV-1a's multiply over little-endian 64-bit words, each step folded
// (h ^= h >> 32), then FNV-1a over the tail bytes. A word that changes always changes the
// result (each step is a bijection of h). Eight times fewer multiplies than byte-wise FNV-1a,
// which the prepare cache used up to its version 6.
uint64_t hash64(std::span<const uint8_t> bytes, uint64_t seed = 0xcbf29ce484222325ull);

}  // namespace meshwave
