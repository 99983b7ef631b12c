// Large allocations of the parameterization's sparse solve, optionally backed by transparent
// huge pages (2 MiB): with MESHWAVE_HUGE_PAGES=1 in the environment, blocks of at least
// kHugeBlockBytes are mapped separately, 2 MiB aligned, and advised MADV_HUGEPAGE; otherwise
// (the default) every block comes from malloc. Used through SuiteSparse's allocator hooks
// (UMFPACK, AMD, CHOLMOD) and by our own large arrays.
//
// Why not by default: on the development VM (Debian 12 guest, kernel 7.3, free page reporting
// on) a fresh mapping's first touch costs far more than reusing the freed memory malloc keeps:
// measured on 2026-12-25 at 1M vertices, huge pages against malloc, the AMG setup took
// 800 / 340 ms, the mean-value weights 590 / 150 ms, the solve's Krylov vectors 460 / 76 ms
// (docs/BENCHMARKS.md, "Large assets"). An earlier VM of 2026-12 showed the opposite for
// UMFPACK's factors (4 KiB faults 20-30 % of the parameterization at 100k vertices), hence
// the switch.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace meshwave::param::memory {

// malloc/calloc/realloc/free with the same contracts as the C functions (nullptr on failure;
// memory from here must be given back through here). With huge_pages_enabled(), blocks of at
// least kHugeBlockBytes are mapped separately, 2 MiB aligned, and advised MADV_HUGEPAGE.
inline constexpr size_t kHugeBlockBytes = size_t(1) << 20;
// MESHWAVE_HUGE_PAGES=1 in the environment (read once).
bool huge_pages_enabled();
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
