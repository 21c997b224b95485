#pragma once
// Large arrays that the slicer reads at scattered places (a few KB here and there of 100+ MB)
// pay a TLB miss per place with 4 KB pages; 2 MB pages remove most of them. Linux gives them to
// ranges marked MADV_HUGEPAGE before first touch (transparent huge pages in "madvise" mode).
#include <sys/mman.h>

#include <cstdint>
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

}  // namespace lightpaint
