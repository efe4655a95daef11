// An allocator whose blocks start and end on cache-line boundaries, for
// buffers that one worker writes all the time (tile buffers, block lists):
// two workers' buffers then never share a line, so neither stalls on the
// other's writes (false sharing). Large blocks (textures, render targets)
// start on a 2 MiB boundary and ask Linux for transparent huge pages:
// a 1080p target at 4 samples is about 100 MiB, and faulting it in 4 KiB
// pages cost more than filling it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tessera::detail {

inline constexpr size_t kCacheLine = 64;
inline constexpr size_t kHugePage = size_t(2) << 20;
inline constexpr size_t kHugeBlock = size_t(4) << 20;  // from this size on, huge pages

template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) {}
  T* allocate(size_t n) {
    const size_t bytes = (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine;
    if (bytes < kHugeBlock) return static_cast<T*>(::operator new(bytes, std::align_val_t(kCacheLine)));
    const size_t whole = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = ::operator new(whole, std::align_val_t(kHugePage));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, whole, MADV_HUGEPAGE);  // a hint: refused, the pages are small ones
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    const size_t bytes = (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine;
    ::operator delete(p, std::align_val_t(bytes < kHugeBlock ? kCacheLine : kHugePage));
  }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const { return true; }
};

template <class T>
using CacheAlignedVector = std::vector<T, CacheAlignedAllocator<T>>;

// Blocks that read as zero from the start, for texture planes: a large
// block comes straight from the kernel (mmap), whose pages are zero and
// cost nothing until first written, so a render target a pass never
// stores (a transient attachment, or one whose tiles go to an output)
// never touches its memory, and an upload writes each page once instead
// of after a fill. Elements are default-initialised, so resize() of a new
// vector leaves the zeros as they are; shrinking and growing one again
// would not give zeros, and texture planes never do.
template <class T>
struct ZeroedAllocator {
  using value_type = T;
  ZeroedAllocator() = default;
  template <class U>
  ZeroedAllocator(const ZeroedAllocator<U>&) {}
  static size_t rounded(size_t n) { return (n * sizeof(T) + kCacheLine - 1) / kCacheLine * kCacheLine; }
  T* allocate(size_t n) {
    const size_t bytes = rounded(n);
#if defined(__linux__)
    if (bytes >= kHugeBlock) {
      const size_t whole = (bytes + kHugePage - 1) / kHugePage * kHugePage;
      // Mapped a huge page larger, then trimmed to a 2 MiB boundary.
      void* m = mmap(nullptr, whole + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (m == MAP_FAILED) throw std::bad_alloc();
      const uintptr_t start = (reinterpret_cast<uintptr_t>(m) + kHugePage - 1) / kHugePage * kHugePage;
      const size_t head = start - reinterpret_cast<uintptr_t>(m);
      if (head > 0) munmap(m, head);
      if (kHugePage - head > 0) munmap(reinterpret_cast<void*>(start + whole), kHugePage - head);
#if defined(MADV_HUGEPAGE)
      madvise(reinterpret_cast<void*>(start), whole, MADV_HUGEPAGE);  // a hint
#endif
      return reinterpret_cast<T*>(start);
    }
#endif
    void* p = ::operator new(bytes, std::align_val_t(kCacheLine));
    std::memset(p, 0, bytes);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    const size_t bytes = rounded(n);
#if defined(__linux__)
    if (bytes >= kHugeBlock) {
      munmap(p, (bytes + kHugePage - 1) / kHugePage * kHugePage);
      return;
    }
#endif
    ::operator delete(p, std::align_val_t(kCacheLine));
  }
  // Default-initialisation: the block's zeros stay unwritten.
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
  template <class U>
  bool operator==(const ZeroedAllocator<U>&) const { return true; }
};

template <class T>
using ZeroedVector = std::vector<T, ZeroedAllocator<T>>;

// Sizes a plain vector of trivial T (an Image's pixels, a decoder's
// output) to n elements, its 2 MiB-aligned interior first marked for
// transparent huge pages when the block is large: the first touch of a
// decoded 2048 x 2048 texture then faults in 8 pages instead of 4096.
template <class T>
void resize_huge(std::vector<T>& v, size_t n) {
  const size_t old_capacity = v.capacity();
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const size_t bytes = n * sizeof(T);
  if (v.capacity() != old_capacity && bytes >= kHugeBlock) {
    const uintptr_t b = reinterpret_cast<uintptr_t>(v.data());
    const uintptr_t lo = (b + kHugePage - 1) / kHugePage * kHugePage, hi = (b + bytes) / kHugePage * kHugePage;
    if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);  // a hint
  }
#endif
  v.resize(n);
}

}  // namespace tessera::detail
