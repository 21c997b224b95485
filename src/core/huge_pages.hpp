#pragma once
// Large arrays that the slicer reads at scattered places (a few KB here and there of 100+ MB)
// pay a TLB miss per place with 4 KB pages; 2 MB pages remove most of them. Linux gives them to
// ranges marked MADV_HUGEPAGE before first touch (transparent huge pages in "madvise" mode).
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

namespace lightpaint {

/// Reserves room for `n` elements and asks the kernel to back it with huge pages; call before
/// filling the vector. Harmless where huge pages are unavailable.
template <typename T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t end = begin + n * sizeof(T);
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1);
  if (end > first + kHuge) {
    madvise(reinterpret_cast<void*>(first), (end - first) & ~(kHuge - 1), MADV_HUGEPAGE);
  }
}

/// An uninitialised array of `n` trivially copyable elements on huge pages where available, for
/// scratch space that is written before it is read (no zero-filling, few page faults).
template <typename T>
struct HugeArray {
  explicit HugeArray(std::size_t n) {
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    const std::size_t bytes = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    data = static_cast<T*>(std::aligned_alloc(kHuge, bytes > 0 ? bytes : kHuge));
    if (!data) throw std::bad_alloc();
    madvise(data, bytes, MADV_HUGEPAGE);
  }
  ~HugeArray() { std::free(data); }
  HugeArray(const HugeArray&) = delete;
  HugeArray& operator=(const HugeArray&) = delete;
  T* data;
};

}  // namespace lightpaint
