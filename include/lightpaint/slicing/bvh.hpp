#pragma once
#include <cstdint>
#include <vector>

#include "lightpaint/slicing/slice_index.hpp"

namespace lightpaint {

/// lightpaint's default slicing structure: a bounding volume hierarchy over the Morton-ordered
/// triangles of the SliceMesh. Each leaf is a run of consecutive triangles, so a plane reads the
/// crossed part of the mesh as a few contiguous stretches of memory. Nodes are 32 bytes (float
/// boxes, rounded outward so they stay conservative), stored depth-first with the left child next
/// to its parent. Built in linear time from the Morton order by halving runs. Leaves read their
/// triangles' corners inline (SliceMesh::corners), with no indirection through vertex indices.
class Bvh final : public SliceIndex {
 public:
  explicit Bvh(const SliceMesh& mesh, int leaf_size = 16);
  void collect(const Plane& plane, Stitcher& stitcher) override;
  std::size_t memory_bytes() const override {
    return nodes_.capacity() * sizeof(Node);
  }
  std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    float lo[3];
    float hi[3];
    std::uint32_t index;  // inner: the right child (the left is next); leaf: first triangle
    std::uint32_t count;  // 0 for an inner node
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end);

  const SliceMesh& mesh_;
  int leaf_size_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> stack_;
};

}  // namespace lightpaint
