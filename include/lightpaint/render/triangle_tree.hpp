#pragma once
// A bounding-volume hierarchy over a mesh's triangles for the two questions the long-exposure
// simulator asks: which triangles reach into a slab of space (slab mode), and how far a point
// of painted light is from the surface (the fidelity figures).
#include <cstdint>
#include <vector>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/mesh.hpp"

namespace lightpaint {

class TriangleTree {
 public:
  /// Keeps a reference to `mesh`: it must outlive the tree.
  explicit TriangleTree(const Mesh& mesh);

  /// Calls f(triangle index) for every triangle with a point x where lo <= normal·x <= hi
  /// (conservatively: a few more may come, never fewer).
  template <class F>
  void for_each_in_slab(const Vec3d& normal, double lo, double hi, F&& f) const;

  struct Closest {
    Vec3d point = Vec3d::Zero();
    double distance = 0;
    std::uint32_t triangle = 0;
  };
  /// The point of the surface nearest to p.
  Closest closest(const Vec3d& p) const;

  const Mesh& mesh() const { return mesh_; }

 private:
  struct Node {
    AABB box;
    std::uint32_t index = 0;  // inner: the right child (the left is next); leaf: first triangle
    std::uint32_t count = 0;  // 0 for an inner node
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end, std::vector<Vec3d>& centroids);

  const Mesh& mesh_;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;  // triangle indices, leaves' runs
};

template <class F>
void TriangleTree::for_each_in_slab(const Vec3d& normal, double lo, double hi, F&& f) const {
  if (nodes_.empty()) return;
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    // The box's extent along the normal: centre ± the half-extents' projection.
    const Vec3d c = node.box.center();
    const Vec3d h = 0.5 * node.box.extent();
    const double mid = normal.dot(c);
    const double r = h.dot(normal.cwiseAbs());
    if (mid + r < lo || mid - r > hi) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.index; k < node.index + node.count; ++k) f(order_[k]);
    } else {
      const std::uint32_t self = static_cast<std::uint32_t>(&node - nodes_.data());
      stack[top++] = node.index;
      stack[top++] = self + 1;
    }
  }
}

}  // namespace lightpaint
