#pragma once
// Space-filling-curve order. Sorting vertices and triangles along a Morton curve keeps what is
// near in space near in memory, which halves the cost of touching the crossed part of a large
// mesh (../shared/reference/slicing.md: memory access, not arithmetic, is the cost there).
#include <cstdint>
#include <vector>

#include "lightpaint/core/aabb.hpp"

namespace lightpaint {

/// Quantises points of `box` to 21 bits per axis (one scale for all axes, so cells are cubes) and
/// interleaves the bits into a 63-bit Morton code.
class MortonEncoder {
 public:
  explicit MortonEncoder(const AABB& box);
  std::uint64_t operator()(const Vec3d& p) const;

 private:
  Vec3d origin_;
  double scale_;
};

/// Sorts `keys` ascending and applies the same permutation to `values` (LSD radix sort, stable,
/// up to 6 passes of 11 bits: linear time, which matters for millions of entries).
void radix_sort_pairs(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values);

}  // namespace lightpaint
