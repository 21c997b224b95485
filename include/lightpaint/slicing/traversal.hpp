#pragma once
#include <vector>

#include "lightpaint/slicing/slice_index.hpp"

namespace lightpaint {

/// The paper's baseline (§3.3, Table 2 "traversal"): test every triangle. The signed distance of
/// each vertex is computed once, then each triangle's three signs are compared.
class TraversalIndex final : public SliceIndex {
 public:
  explicit TraversalIndex(const SliceMesh& mesh);
  void collect(const Plane& plane, Stitcher& stitcher) override;
  std::size_t memory_bytes() const override { return distance_.capacity() * sizeof(double); }

 private:
  const SliceMesh& mesh_;
  std::vector<double> distance_;
};

}  // namespace lightpaint
