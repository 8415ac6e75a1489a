// An allocator for the engine's large per-particle and per-entry arrays: blocks of 1 MiB and
// more are mapped in whole 2 MiB pages on a 2 MiB boundary and advised for transparent huge
// pages. A step streams every such array once; with 4 KiB pages the 160k drum's ~200 MB span
// ~50,000 pages, far beyond the TLB, and each miss is a page walk through the same shared cache
// the data comes from. Where the kernel gives no huge pages (THP off), the arrays are plain
// pages. Smaller blocks come from operator new, 64-byte aligned (whole cache lines).
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace drumseg {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Smaller blocks stay on the heap: rounding them up would waste more than they would gain.
inline constexpr std::size_t kHugePageFrom = kHugePage / 2;

// The bytes a request really holds (what memoryBytes() reports).
inline std::size_t hugePageReserved(std::size_t bytes) {
#if defined(__linux__)
  if (bytes >= kHugePageFrom) return (bytes + kHugePage - 1) & ~(kHugePage - 1);
#endif
  return bytes;
}

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kHugePageFrom) {
      // Map one huge page more than needed and trim to the aligned span.
      const std::size_t span = hugePageReserved(bytes);
      void* raw = mmap(nullptr, span + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (raw == MAP_FAILED) throw std::bad_alloc();
      const auto base = reinterpret_cast<std::uintptr_t>(raw);
      const std::uintptr_t aligned = (base + kHugePage - 1) & ~(kHugePage - 1);
      if (aligned > base) munmap(raw, aligned - base);
      if (const std::size_t tail = base + span + kHugePage - (aligned + span); tail > 0)
        munmap(reinterpret_cast<void*>(aligned + span), tail);
      madvise(reinterpret_cast<void*>(aligned), span, MADV_HUGEPAGE);  // a hint: failure is fine
      return reinterpret_cast<T*>(aligned);
    }
#endif
    return static_cast<T*>(::operator new(bytes, std::align_val_t{alignof(T) > 64 ? alignof(T) : 64}));
  }

  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
#if defined(__linux__)
    if (bytes >= kHugePageFrom) {
      munmap(p, hugePageReserved(bytes));
      return;
    }
#endif
    ::operator delete(p, std::align_val_t{alignof(T) > 64 ? alignof(T) : 64});
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

// A contiguous array of the engine's hot data.
template <class T>
using HugeArray = std::vector<T, HugePageAllocator<T>>;

}  // namespace drumseg
