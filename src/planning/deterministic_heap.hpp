#pragma once
// CGAL 5.5's mean-curvature-flow skeletonization keeps its meso-skeleton in a Polyhedron_3, whose
// handles are pointers, and iterates ordered sets of them (edges to collapse, vertices in a disk);
// alpha wrapping's triangulation orders its cells by address too. Their results depend on where
// the allocator puts each vertex and edge: the same model gave different skeletons (and plans)
// from one run of the program to the next, with only the length of a command-line argument
// changed.
//
// cgal_skeleton.cpp makes CGAL's containers allocate through DeterministicAllocator (CGAL's own
// hook, CGAL_ALLOCATOR, defined before any CGAL header). Inside a DeterministicHeapScope it serves
// from an arena whose addresses follow the order of allocation (freed blocks reused by size class,
// also in order), so the same sequence of allocations gets addresses in the same relative order in
// every process and on every call, whatever the program's heap holds. Nothing else is touched:
// the program's operator new, malloc and every other container are the program's own (the library
// used to replace the global operator new for this; docs/planning.md says why it no longer does).
#include <cstddef>
#include <new>

namespace lightpaint::detail {

/// From the arena inside a scope on this thread, otherwise from ::operator new.
void* deterministic_allocate(std::size_t bytes);
/// Gives back what deterministic_allocate gave (either source).
void deterministic_free(void* p) noexcept;

/// The allocator CGAL's containers use in cgal_skeleton.cpp (16-byte alignment at most).
template <class T>
struct DeterministicAllocator {
  using value_type = T;
  DeterministicAllocator() noexcept = default;
  template <class U>
  DeterministicAllocator(const DeterministicAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) {
    static_assert(alignof(T) <= 16, "the deterministic arena aligns to 16 bytes");
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(deterministic_allocate(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) noexcept { deterministic_free(p); }
  template <class U>
  struct rebind {
    using other = DeterministicAllocator<U>;
  };
  friend bool operator==(const DeterministicAllocator&, const DeterministicAllocator&) noexcept {
    return true;
  }
  friend bool operator!=(const DeterministicAllocator&, const DeterministicAllocator&) noexcept {
    return false;
  }
};

/// While one lives on a thread, DeterministicAllocator serves that thread from the arena. The
/// outermost scope starts the arena afresh; what was allocated in it must be freed before it
/// ends (containers declared after the scope, in the same block), and its pages go back then.
class DeterministicHeapScope {
 public:
  DeterministicHeapScope();
  ~DeterministicHeapScope();
  DeterministicHeapScope(const DeterministicHeapScope&) = delete;
  DeterministicHeapScope& operator=(const DeterministicHeapScope&) = delete;
};

}  // namespace lightpaint::detail
