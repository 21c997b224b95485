#pragma once
// CGAL 5.5's mean-curvature-flow skeletonization keeps its meso-skeleton in a Polyhedron_3, whose
// handles are pointers, and iterates ordered sets of them (edges to collapse, vertices in a disk):
// its result depends on where the allocator happens to put each vertex and edge, so the same model
// gave different skeletons (and plans) from one run of the program to the next, with only the
// length of a command-line argument changed. Inside a DeterministicHeapScope, this thread's
// `operator new` serves from an arena whose addresses follow the order of allocation (freed blocks
// are reused by size class, also in order), so the same sequence of allocations gets the same
// relative addresses in every process and on every call: the skeleton no longer depends on the
// heap's history. What a scope returns must be allocated under a DeterministicHeapPause (from the
// ordinary heap), so that the scope's blocks are all freed when it closes and its memory goes
// back. Sanitizer builds keep their own allocator (the scope does nothing there).

namespace lightpaint::detail {

class DeterministicHeapScope {
 public:
  DeterministicHeapScope();
  ~DeterministicHeapScope();
  DeterministicHeapScope(const DeterministicHeapScope&) = delete;
  DeterministicHeapScope& operator=(const DeterministicHeapScope&) = delete;
  /// Whether this build replaces operator new (false under the sanitizers).
  static bool active_in_this_build();
};

/// Inside a scope: allocate from the ordinary heap until this ends (for results that outlive it).
class DeterministicHeapPause {
 public:
  DeterministicHeapPause();
  ~DeterministicHeapPause();
  DeterministicHeapPause(const DeterministicHeapPause&) = delete;
  DeterministicHeapPause& operator=(const DeterministicHeapPause&) = delete;

 private:
  int saved_ = 0;
};

}  // namespace lightpaint::detail
