#include "lightpaint/slicing/bvh.hpp"

#include <cmath>
#include <limits>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/huge_pages.hpp"

namespace lightpaint {
namespace {

float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

Bvh::Bvh(const SliceMesh& mesh, int leaf_size) : mesh_(mesh), leaf_size_(leaf_size) {
  if (leaf_size < 1 || leaf_size > 256) {
    throw InputError("bvh leaf size must be between 1 and 256, got " + std::to_string(leaf_size));
  }
  const std::size_t n = mesh.triangles.size();
  // Halving runs of at least leaf_size / 2 triangles makes at most 4 n / leaf_size nodes.
  reserve_huge(nodes_, 4 * (n / static_cast<std::size_t>(leaf_size) + 1));
  build(0, static_cast<std::uint32_t>(n));
  stack_.reserve(128);
}

std::uint32_t Bvh::build(std::uint32_t begin, std::uint32_t end) {
  const std::uint32_t id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{});
  if (end - begin <= static_cast<std::uint32_t>(leaf_size_)) {
    AABB box;
    for (std::uint32_t t = begin; t < end; ++t) {
      for (const Vec3d& p : mesh_.corners[t].p) box.add(p);
    }
    Node& node = nodes_[id];
    for (int a = 0; a < 3; ++a) {
      node.lo[a] = round_down(box.min[a]);
      node.hi[a] = round_up(box.max[a]);
    }
    node.index = begin;
    node.count = end - begin;
    return id;
  }
  // Halving the Morton-ordered run splits space along the curve: both halves stay compact.
  const std::uint32_t mid = begin + (end - begin) / 2;
  const std::uint32_t left = build(begin, mid);
  const std::uint32_t right = build(mid, end);
  Node& node = nodes_[id];
  for (int a = 0; a < 3; ++a) {
    node.lo[a] = std::min(nodes_[left].lo[a], nodes_[right].lo[a]);
    node.hi[a] = std::max(nodes_[left].hi[a], nodes_[right].hi[a]);
  }
  node.index = right;
  node.count = 0;
  return id;
}

void Bvh::collect(const Plane& plane, Stitcher& stitcher) {
  const double tol = cull_tolerance(mesh_, plane);
  const double nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z();
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  stack_.clear();
  std::uint32_t id = 0;
  for (;;) {
    const Node& node = nodes_[id];
    const double cx = 0.5 * (double(node.lo[0]) + double(node.hi[0]));
    const double cy = 0.5 * (double(node.lo[1]) + double(node.hi[1]));
    const double cz = 0.5 * (double(node.lo[2]) + double(node.hi[2]));
    const double radius = 0.5 * (ax * (double(node.hi[0]) - double(node.lo[0])) +
                                 ay * (double(node.hi[1]) - double(node.lo[1])) +
                                 az * (double(node.hi[2]) - double(node.lo[2])));
    const double center = nx * cx + ny * cy + nz * cz - plane.offset;
    const bool cut = center - radius <= tol && center + radius >= -tol;
    if (cut && node.count == 0) {
      stack_.push_back(node.index);
      ++id;
      continue;
    }
    if (cut) stitcher.add_range(plane, node.index, node.index + node.count);
    if (stack_.empty()) break;
    id = stack_.back();
    stack_.pop_back();
  }
}

}  // namespace lightpaint
