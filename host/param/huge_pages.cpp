#include "host/param/huge_pages.h"

#include <SuiteSparse_config.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace meshwave::param::memory {
namespace {

constexpr size_t kHugePage = size_t(2) << 20;
// Every block starts with this header; the caller's memory follows it (64-byte aligned).
struct alignas(64) Header {
  size_t bytes;   // the caller's size
  size_t mapped;  // bytes mapped (including the header); 0: a malloc block
};
static_assert(sizeof(Header) == 64);

Header* header_of(void* block) {
  return static_cast<Header*>(block) - 1;
}

size_t round_up(size_t v, size_t to) {
  return (v + to - 1) / to * to;
}

// An anonymous mapping of `bytes` (a multiple of 2 MiB), 2 MiB aligned, advised for huge pages.
void* map_huge(size_t bytes) {
  const size_t slack = kHugePage;
  void* raw = mmap(nullptr, bytes + slack, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t aligned = round_up(start, kHugePage);
  if (aligned > start) munmap(raw, aligned - start);
  const uintptr_t end = start + bytes + slack, aligned_end = aligned + bytes;
  if (end > aligned_end) munmap(reinterpret_cast<void*>(aligned_end), end - aligned_end);
  void* p = reinterpret_cast<void*>(aligned);
  madvise(p, bytes, MADV_HUGEPAGE);  // advice only: failure leaves ordinary pages
  return p;
}

void* allocate_mapped(size_t bytes) {
  if (bytes > SIZE_MAX - sizeof(Header) - kHugePage) return nullptr;
  const size_t mapped = round_up(bytes + sizeof(Header), kHugePage);
  void* p = map_huge(mapped);
  if (!p) return nullptr;
  Header* h = static_cast<Header*>(p);
  h->bytes = bytes;
  h->mapped = mapped;
  return h + 1;
}

void* allocate_small(size_t bytes) {
  if (bytes > SIZE_MAX - sizeof(Header)) return nullptr;
  void* p = std::aligned_alloc(alignof(Header), round_up(bytes + sizeof(Header), alignof(Header)));
  if (!p) return nullptr;
  Header* h = static_cast<Header*>(p);
  h->bytes = bytes;
  h->mapped = 0;
  return h + 1;
}

}  // namespace

bool huge_pages_enabled() {
  static const bool enabled = [] {
    const char* text = std::getenv("MESHWAVE_HUGE_PAGES");
    return text && std::strcmp(text, "1") == 0;
  }();
  return enabled;
}

void* allocate(size_t bytes) {
  return bytes >= kHugeBlockBytes && huge_pages_enabled() ? allocate_mapped(bytes) : allocate_small(bytes);
}

void* allocate_zeroed(size_t count, size_t size) {
  if (size != 0 && count > SIZE_MAX / size) return nullptr;
  const size_t bytes = count * size;
  void* p = allocate(bytes);
  // Fresh anonymous mappings are already zero.
  if (p && header_of(p)->mapped == 0) std::memset(p, 0, bytes);
  return p;
}

void release(void* block) {
  if (!block) return;
  Header* h = header_of(block);
  if (h->mapped)
    munmap(h, h->mapped);
  else
    std::free(h);
}

void* reallocate(void* block, size_t bytes) {
  if (!block) return allocate(bytes);
  Header* h = header_of(block);
  if (h->mapped && bytes + sizeof(Header) <= h->mapped) {
    // Fits: shrink the mapping when at least half of it would be unused, else keep it.
    const size_t needed = round_up(bytes + sizeof(Header), kHugePage);
    if (needed <= h->mapped / 2) {
      munmap(reinterpret_cast<char*>(h) + needed, h->mapped - needed);
      h->mapped = needed;
    }
    h->bytes = bytes;
    return block;
  }
  if (!h->mapped && (bytes < kHugeBlockBytes || !huge_pages_enabled())) {
    void* p = std::aligned_alloc(alignof(Header), round_up(bytes + sizeof(Header), alignof(Header)));
    if (!p) return nullptr;
    std::memcpy(p, h, sizeof(Header) + std::min(h->bytes, bytes));
    std::free(h);
    Header* n = static_cast<Header*>(p);
    n->bytes = bytes;
    return n + 1;
  }
  void* p = allocate(bytes);
  if (!p) return nullptr;  // the old block stays valid, as realloc's contract says
  std::memcpy(p, block, std::min(h->bytes, bytes));
  release(block);
  return p;
}

void route_suitesparse_allocations() {
  static std::once_flag once;
  std::call_once(once, [] {
    SuiteSparse_config.malloc_func = allocate;
    SuiteSparse_config.calloc_func = allocate_zeroed;
    SuiteSparse_config.realloc_func = reallocate;
    SuiteSparse_config.free_func = release;
  });
}

}  // namespace meshwave::param::memory
