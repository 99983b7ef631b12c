// Large allocations backed by transparent huge pages (2 MiB), for the parameterization's
// sparse solve. On the CI machine (a VM) a first touch of a 4 KiB page costs a page fault
// that took 20-30 % of the whole parameterization at 100k vertices (perf: UMFPACK's numeric
// factorization writing its freshly allocated factors); with huge pages there are 512x
// fewer faults. Used through SuiteSparse's allocator hooks (UMFPACK, AMD, CHOLMOD) and by
// our own large arrays. Small blocks go to malloc. Where the kernel has no transparent huge
// pages the memory is ordinary anonymous memory: correct, just not faster.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace meshwave::param::memory {

// malloc/calloc/realloc/free with the same contracts as the C functions (nullptr on failure;
// memory from here must be given back through here). Blocks of at least kHugeBlockBytes are
// mapped separately, 2 MiB aligned, and advised MADV_HUGEPAGE.
inline constexpr size_t kHugeBlockBytes = size_t(1) << 20;
void* allocate(size_t bytes);
void* allocate_zeroed(size_t count, size_t size);
void* reallocate(void* block, size_t bytes);
void release(void* block);

// Routes SuiteSparse's allocations (SuiteSparse_config's malloc/calloc/realloc/free) here.
// Idempotent and thread-safe; call before the first SuiteSparse call of the process (blocks
// SuiteSparse allocated before the switch would be released to the wrong allocator, so
// nothing else in meshwave may call SuiteSparse).
void route_suitesparse_allocations();

// std::allocator replacement for large std::vectors of the solve.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    void* p = memory::allocate(n * sizeof(T));
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) noexcept { memory::release(p); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace meshwave::param::memory
