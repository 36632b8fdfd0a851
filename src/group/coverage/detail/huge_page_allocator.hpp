// Allocator for the coverage kernel's large per-cell arrays (the row sweep's prefix records).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace ef::coverage::detail {

// 2 MiB-aligned and marked for transparent huge pages (Linux madvise), since the kernel reads the
// arrays at scattered places and 4 KiB pages would cost a TLB miss on most reads. Without huge pages
// it is a plain aligned allocation.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    void* mem = std::aligned_alloc(kHuge, bytes);
    if (mem == nullptr) throw std::bad_alloc();
    if (bytes >= kHuge) (void)madvise(mem, bytes, MADV_HUGEPAGE);  // a hint: failure is harmless
    return static_cast<T*>(mem);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

}  // namespace ef::coverage::detail
