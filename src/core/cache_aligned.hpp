// An allocator whose blocks start and end on cache-line boundaries, for
// buffers that one worker writes all the time (tile buffers, block lists):
// two workers' buffers then never share a line, so neither stalls on the
// other's writes (false sharing). Large blocks (textures, render targets)
// start on a 2 MiB boundary and ask Linux for transparent huge pages:
// a 1080p target at 4 samples is about 100 MiB, and faulting it in 4 KiB
// pages cost more than filling it.
#pragma once

#include <cstddef>
#include <new>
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

}  // namespace tessera::detail
