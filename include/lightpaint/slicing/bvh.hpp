#pragma once
#include <cstdint>
#include <vector>

#include "lightpaint/slicing/slice_index.hpp"

namespace lightpaint {

/// lightpaint's default slicing structure: a bounding volume hierarchy over the Morton-ordered
/// triangles of the SliceMesh. Each leaf is a run of consecutive triangles, so a plane reads the
/// crossed part of the mesh as a few contiguous stretches of memory. Nodes are 32 bytes (float
/// boxes, rounded outward so they stay conservative), stored depth-first with the left child next
/// to its parent. Built in linear time from the Morton order by halving runs. A leaf first
/// tests its triangles on corners quantised to 16 bits within the leaf's own box (18 bytes a
/// triangle, with a margin that covers the quantisation), and only those that may cross get the
/// exact test on their double corners (84 bytes, SliceMesh::corners): on large meshes the cost is
/// the memory a plane reads, and most triangles of a crossed leaf are not crossed.
class Bvh final : public SliceIndex {
 public:
  explicit Bvh(const SliceMesh& mesh, int leaf_size = 32);
  void collect(const Plane& plane, Stitcher& stitcher) override;
  std::size_t memory_bytes() const override {
    return nodes_.capacity() * sizeof(Node) + 9 * quantized_[0].capacity() * sizeof(std::uint16_t);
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
  // quantized_[3k + a][t]: corner k of triangle t on axis a, 0 at its leaf box's min and 65535
  // at its max. One array per coordinate, so a leaf's triangles are tested side by side (SIMD).
  std::vector<std::uint16_t> quantized_[9];
  std::vector<std::uint8_t> maybe_;  // per leaf triangle: may the plane cut it?
  std::vector<std::uint32_t> stack_;
  std::vector<std::uint32_t> leaves_;      // per plane: the leaves it cuts
  std::vector<std::uint32_t> candidates_;  // per plane: triangles that may cross
};

}  // namespace lightpaint
