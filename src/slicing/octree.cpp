#include "lightpaint/slicing/octree.hpp"

#include <algorithm>
#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

Octree::Octree(const SliceMesh& mesh, int level) : mesh_(mesh), level_(level) {
  if (level < 0 || level > kMaxLevel) {
    throw InputError("octree level must be between 0 and " + std::to_string(kMaxLevel) + ", got " +
                     std::to_string(level));
  }
  const std::size_t n = mesh.triangles.size();
  triangles_.resize(n);
  centroids_.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    triangles_[t] = static_cast<std::uint32_t>(t);
    const Triangle& tri = mesh.triangles[t];
    centroids_[t] = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
  }
  AABB cube;
  const Vec3d c = mesh.bbox.center();
  const double half = 0.5 * mesh.bbox.extent().maxCoeff();
  cube.add(c - Vec3d::Constant(half));
  cube.add(c + Vec3d::Constant(half));
  nodes_.push_back(Node{});
  build(0, cube, 0, static_cast<std::uint32_t>(n), 0);
  centroids_ = {};
}

void Octree::build(std::uint32_t node, const AABB& cell, std::uint32_t begin, std::uint32_t end,
                   int depth) {
  AABB box;
  for (std::uint32_t i = begin; i < end; ++i) {
    for (std::uint32_t v : mesh_.triangles[triangles_[i]]) box.add(mesh_.vertices[v]);
  }
  nodes_[node].box = box;
  if (depth == level_ || end - begin <= 1) {
    nodes_[node].leaf = true;
    nodes_[node].first = begin;
    nodes_[node].count = end - begin;
    return;
  }
  // Partition [begin, end) into the 8 octants of the cell by centroid.
  const Vec3d mid = cell.center();
  auto octant = [&](std::uint32_t t) {
    const Vec3d& p = centroids_[t];
    return (p.x() >= mid.x() ? 1 : 0) | (p.y() >= mid.y() ? 2 : 0) | (p.z() >= mid.z() ? 4 : 0);
  };
  std::uint32_t bounds[9];
  bounds[0] = begin;
  auto it = triangles_.begin() + begin;
  for (int o = 0; o < 8; ++o) {
    it = std::stable_partition(it, triangles_.begin() + end,
                               [&](std::uint32_t t) { return octant(t) == o; });
    bounds[o + 1] = static_cast<std::uint32_t>(it - triangles_.begin());
  }
  std::uint32_t children = 0;
  for (int o = 0; o < 8; ++o) children += bounds[o + 1] > bounds[o] ? 1 : 0;
  const std::uint32_t first = static_cast<std::uint32_t>(nodes_.size());
  nodes_[node].leaf = false;
  nodes_[node].first = first;
  nodes_[node].count = children;
  nodes_.resize(nodes_.size() + children);
  std::uint32_t child = first;
  for (int o = 0; o < 8; ++o) {
    if (bounds[o + 1] == bounds[o]) continue;
    AABB sub;
    for (int axis = 0; axis < 3; ++axis) {
      const bool upper = (o >> axis) & 1;
      sub.min[axis] = upper ? mid[axis] : cell.min[axis];
      sub.max[axis] = upper ? cell.max[axis] : mid[axis];
    }
    build(child++, sub, bounds[o], bounds[o + 1], depth + 1);
  }
}

void Octree::collect(const Plane& plane, Stitcher& stitcher) {
  const double tol = cull_tolerance(mesh_, plane);
  const Vec3d abs_n = plane.normal.cwiseAbs();
  stack_.clear();
  stack_.push_back(0);
  while (!stack_.empty()) {
    const Node& node = nodes_[stack_.back()];
    stack_.pop_back();
    const double center = plane_distance(plane, node.box.center());
    const double radius = 0.5 * abs_n.dot(node.box.extent());
    if (center - radius > tol || center + radius < -tol) continue;  // wholly on one side
    if (!node.leaf) {
      for (std::uint32_t c = 0; c < node.count; ++c) stack_.push_back(node.first + c);
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      stitcher.add_triangle(plane, triangles_[i]);
    }
  }
}

std::size_t Octree::memory_bytes() const {
  return nodes_.capacity() * sizeof(Node) + triangles_.capacity() * sizeof(std::uint32_t);
}

}  // namespace lightpaint

namespace lightpaint {

int octree_level_for(std::size_t triangles) {
  // The level with the lowest mean time in the level study of this code (README, "Octree level
  // study", `make bench`): deeper than the paper's Table 2 (0, 2, 3, 3, 3, 4 for these sizes),
  // because each node keeps the tight box of its own triangles rather than its cell.
  if (triangles < 40000) return 4;
  if (triangles < 130000) return 5;
  if (triangles < 1500000) return 6;
  return 7;
}

}  // namespace lightpaint
