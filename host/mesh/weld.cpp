#include "host/mesh/weld.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/ext/vector_int3_sized.hpp>
#include <string>
#include <unordered_map>

#include "host/common/errors.h"

namespace meshwave {
namespace {

// Marks a cluster root not numbered yet.
constexpr std::uint32_t kNoCluster = 0xffffffffu;

struct CellHash {
  std::size_t operator()(const glm::i64vec3& c) const noexcept {
    // Unsigned arithmetic: wraps instead of overflowing.
    return static_cast<std::size_t>(static_cast<std::uint64_t>(c.x) * 73856093u ^
                                    static_cast<std::uint64_t>(c.y) * 19349663u ^
                                    static_cast<std::uint64_t>(c.z) * 83492791u);
  }
};

}  // namespace

std::vector<std::uint32_t> weld_positions(const std::vector<glm::dvec3>& positions, double tolerance,
                                          std::vector<glm::dvec3>& welded_positions) {
  welded_positions.clear();
  std::vector<std::uint32_t> map(positions.size());
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw InputError("weld tolerance must be a finite number >= 0 (got " + std::to_string(tolerance) + ")");
  if (tolerance == 0.0) {
    // Open addressing (linear probing) on the exact bits: one array of welded indices, no node
    // per vertex (a std::unordered_map took 0.5 s for 1M vertices; docs/BENCHMARKS.md).
    // Each slot holds a welded index and 32 bits of its key's hash, so a probe reads the key
    // only when those bits match (about once per duplicate): one cache miss per vertex.
    std::size_t capacity = 16;
    while (capacity < 2 * positions.size()) capacity *= 2;
    const std::size_t mask = capacity - 1;
    constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
    std::vector<std::uint64_t> slot(capacity, kEmpty);
    welded_positions.reserve(positions.size());
    auto hash_of = [](const glm::dvec3& p) {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (int k = 0; k < 3; ++k) {
        const double c = p[k] == 0.0 ? 0.0 : p[k];  // -0.0 and +0.0 are one value
        std::uint64_t bits;
        std::memcpy(&bits, &c, sizeof bits);
        h = (h ^ bits) * 0xbf58476d1ce4e5b9ull;
        h ^= h >> 31;
      }
      return h;
    };
    // The slot of the vertex kAhead places on is fetched while this one probes: the table's
    // misses overlap instead of coming one after another.
    constexpr std::size_t kAhead = 16;
    std::uint64_t ahead[kAhead];
    for (std::size_t i = 0; i < std::min(kAhead, positions.size()); ++i) {
      ahead[i] = hash_of(positions[i]);
      __builtin_prefetch(&slot[ahead[i] & mask]);
    }
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const std::uint64_t h = ahead[i % kAhead];
      if (i + kAhead < positions.size()) {
        const std::uint64_t next = hash_of(positions[i + kAhead]);
        ahead[i % kAhead] = next;
        __builtin_prefetch(&slot[next & mask]);
      }
      const std::uint64_t tag = h >> 32;
      for (std::size_t at = h & mask;; at = (at + 1) & mask) {
        const std::uint64_t s = slot[at];
        if (s == kEmpty) {
          const auto w = static_cast<std::uint32_t>(welded_positions.size());
          slot[at] = tag << 32 | w;
          map[i] = w;
          welded_positions.push_back(positions[i]);
          break;
        }
        const auto w = static_cast<std::uint32_t>(s);
        // == treats -0.0 and +0.0 as equal, as the hash does; NaN never equals itself, so each
        // NaN vertex stays its own.
        if ((s >> 32) == tag && welded_positions[w] == positions[i]) {
          map[i] = w;
          break;
        }
      }
    }
    return map;
  }
  // Grid of cell size `tolerance`: every pair within `tolerance` lies in
  // neighbouring cells; union-find joins them (transitively), so the clusters
  // do not depend on the order of the vertices.
  std::unordered_map<glm::i64vec3, std::vector<std::uint32_t>, CellHash> grid;
  std::vector<std::uint32_t> parent(positions.size());
  auto find = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  const double tolerance2 = tolerance * tolerance;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const glm::dvec3 p = positions[i];
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(p[k] / tolerance) < 1e15))
        throw InputError("weld tolerance " + std::to_string(tolerance) + " is too small for coordinate " +
                         std::to_string(p[k]) + " of vertex " + std::to_string(i) + " (or it is not finite)");
    parent[i] = static_cast<std::uint32_t>(i);
    const glm::i64vec3 cell(static_cast<long long>(std::floor(p.x / tolerance)),
                            static_cast<long long>(std::floor(p.y / tolerance)),
                            static_cast<long long>(std::floor(p.z / tolerance)));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cell + glm::i64vec3(dx, dy, dz));
          if (it == grid.end()) continue;
          for (std::uint32_t w : it->second) {
            const glm::dvec3 d = positions[w] - p;
            if (d.x * d.x + d.y * d.y + d.z * d.z > tolerance2) continue;
            const std::uint32_t a = find(w), b = find(static_cast<std::uint32_t>(i));
            if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the cluster's first vertex
          }
        }
    grid[cell].push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<std::uint32_t> cluster_of_root(positions.size(), kNoCluster);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::uint32_t root = find(static_cast<std::uint32_t>(i));
    if (cluster_of_root[root] == kNoCluster) {
      cluster_of_root[root] = static_cast<std::uint32_t>(welded_positions.size());
      welded_positions.push_back(positions[root]);
    }
    map[i] = cluster_of_root[root];
  }
  return map;
}

}  // namespace meshwave
