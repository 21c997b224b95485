#pragma once
#include <cstdint>
#include <vector>

#include "lightpaint/slicing/slice_index.hpp"

namespace lightpaint {

/// lightpaint's default slicing structure: a bounding volume hierarchy over the Morton-ordered
/// triangles of the SliceMesh. Each leaf is a run of consecutive triangles, so a plane reads the
/// crossed part of the mesh as a few contiguous stretches of memory. Nodes are 32 bytes (float
/// boxes, rounded outward so they stay conservative), stored depth-first with the left child next
/// to its parent. Built from the Morton order by splitting each run where its highest differing
/// Morton bit changes (Karras' LBVH), which makes octree-aligned, compact nodes. A leaf first
/// tests its triangles on corners quantised to 8 bits within the leaf's own box (9 bytes a
/// triangle, with a margin that covers the quantisation), and only those that may cross get the
/// exact test on their double-precision vertices: on large meshes the cost is the memory a plane
/// reads, and most triangles of a crossed leaf are not crossed. On a sweep (each plane close to
/// the last) one descent collects a slab of leaves around the plane, wide enough for the next
/// few planes, and each plane then tests only the slab's leaf boxes while it stays inside it.
/// Stateful (the last plane, the slab): one per thread, like the Slicer that owns it.
class Bvh final : public SliceIndex {
 public:
  explicit Bvh(const SliceMesh& mesh, int leaf_size = 64);
  void collect(const Plane& plane, Stitcher& stitcher) override;
  std::size_t memory_bytes() const override {
    return nodes_.capacity() * sizeof(Node) + quantized_.capacity();
  }

 private:
  struct Node {
    float lo[3];
    float hi[3];
    std::uint32_t index;  // inner: the right child (the left is next); leaf: first triangle
    std::uint32_t count;  // 0 for an inner node
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end);
  /// The leaves whose boxes come within `tol` of the plane, in depth-first order.
  void descend(const Plane& plane, double tol, std::vector<std::uint32_t>& leaves);
  /// How far any point of the model's box is from plane b, at most, given its distance from a.
  double shift(const Plane& a, const Plane& b) const;
  void build_slab(const Plane& plane, double reach);
  void filter_slab(const Plane& plane, double tol);

  // A sweep: planes that moved at most this fraction of the model's diagonal from the last one
  // get a slab of leaves, reaching kSlabPlanes such moves (at least kSlabMin of the diagonal).
  static constexpr double kSweepStep = 0.01;
  static constexpr double kSlabPlanes = 6.0;
  static constexpr double kSlabMin = 0.001;
  static constexpr double kInfinity = 1e300;

  const SliceMesh& mesh_;
  int leaf_size_;
  std::vector<Node> nodes_;
  // Per leaf of triangles [f, f + c): a block at 9 f holding, for corner k and axis a, the c
  // values at 9 f + (3k + a) c: 0 at the leaf box's min, 255 at its max.
  std::vector<std::uint8_t> quantized_;
  // The quantised test of one leaf, for the widest vectors this processor has (bvh.cpp).
  std::uint64_t (*leaf_test_)(const std::uint8_t*, std::uint32_t, float, float, float, float,
                              float) = nullptr;
  std::vector<std::uint32_t> stack_;
  std::vector<std::uint32_t> leaves_;      // per plane: the leaves it cuts
  std::vector<std::uint32_t> candidates_;  // per plane: triangles that may cross
  Plane last_plane_{};
  bool has_last_ = false;
  // The slab: the leaves within slab_reach_ of slab_plane_, and their boxes as float centres
  // (x, y, z) and half extents (x, y, z), one array each.
  Plane slab_plane_{};
  double slab_reach_ = 0;
  bool has_slab_ = false;
  std::vector<std::uint32_t> slab_leaves_;
  std::vector<float> slab_box_[6];
};

}  // namespace lightpaint
