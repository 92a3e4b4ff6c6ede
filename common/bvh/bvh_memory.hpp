// bvh_memory: the allocator of the BVH's big arrays (primitive references, nodes, triangles).
//
// Why: a BVH over a million triangles writes some 150 MB of fresh memory while it builds, and the
// kernel hands memory out in 4 KiB pages, each first touch a page fault. On a virtual machine the
// faults cost more than the build's arithmetic (measured here: the build of 1M triangles took half
// its CPU time in the kernel). Arrays of 2 MiB and more are therefore aligned to 2 MiB and offered
// to the kernel as transparent huge pages (madvise(MADV_HUGEPAGE), Linux; 512 times fewer faults),
// as Embree's allocator does (its os_malloc / os_advise). Elsewhere, or when the kernel declines,
// this is an ordinary aligned allocation.
//
// It also default-initialises on resize (no zeroing pass over arrays the build overwrites anyway):
// construct() without arguments uses `new (p) U`, not `new (p) U()`.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ris {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr size_t kHugePage = size_t(2) << 20;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    const size_t align = bytes >= kHugePage ? kHugePage : std::max<size_t>(64, alignof(T));
    const size_t size = std::max<size_t>(1, (bytes + align - 1) / align) * align;  // a multiple of align
    void* p = std::aligned_alloc(align, size);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (align == kHugePage) madvise(p, size, MADV_HUGEPAGE);  // a hint only
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t) noexcept { std::free(p); }

  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

// The vector type of the BVH's arrays.
template <typename T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

// A growing array in a region of a bigger one that is known to be large enough: the parallel
// build's tasks each fill their own region of one shared scratch array (one allocation, in huge
// pages, instead of one small allocation and its page faults per task). The operations are those
// of std::vector the builders use.
template <typename T>
struct Slab {
  T* data;
  size_t count = 0;
  size_t size() const { return count; }
  void push_back(const T& x) { data[count++] = x; }
  void emplace_back() { ++count; }  // uninitialised, as BigVector's emplace_back() of a trivial T
  T& operator[](size_t i) { return data[i]; }
  const T& operator[](size_t i) const { return data[i]; }
};

}  // namespace ris
