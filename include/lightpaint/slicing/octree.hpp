#pragma once
#include <cstdint>
#include <vector>

#include "lightpaint/slicing/slice_index.hpp"

namespace lightpaint {

/// The paper's AABB octree (§3.3.1, after Wong et al. 2017): the model's bounding cube split
/// evenly `level` times; each triangle belongs to the leaf cell holding its centroid, and each
/// node keeps the axis-aligned box of its triangles, so a plane descends only into boxes it cuts.
/// Level 0 is a single node: traversal behind one box test.
class Octree final : public SliceIndex {
 public:
  Octree(const SliceMesh& mesh, int level);
  void collect(const Plane& plane, Stitcher& stitcher) override;
  std::size_t memory_bytes() const override;
  int level() const { return level_; }

  /// Deepest level accepted; 8^8 = 16.7M cells is past any useful size.
  static constexpr int kMaxLevel = 8;

 private:
  struct Node {
    AABB box;
    std::uint32_t first;  // children in nodes_ (inner) or triangles in triangles_ (leaf)
    std::uint32_t count;
    bool leaf;
  };
  void build(std::uint32_t node, const AABB& cell, std::uint32_t begin, std::uint32_t end,
             int depth);

  const SliceMesh& mesh_;
  int level_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> triangles_;
  std::vector<Vec3d> centroids_;  // only while building
  std::vector<std::uint32_t> stack_;
};

/// The octree level for a triangle count: Table 2's rule re-measured on this code (README,
/// "Octree level study"), the level with the lowest mean slicing time.
int octree_level_for(std::size_t triangles);

}  // namespace lightpaint
