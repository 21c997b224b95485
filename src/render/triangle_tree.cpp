#include "lightpaint/render/triangle_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace lightpaint {

namespace {
constexpr std::uint32_t kLeafSize = 4;

// The point of triangle abc nearest to p (Ericson, Real-Time Collision Detection, §5.1.5).
Vec3d closest_on_triangle(const Vec3d& p, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
  const Vec3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) return a;  // degenerate triangle: a corner will do
  return a + ab * (vb / denom) + ac * (vc / denom);
}

double box_distance2(const AABB& box, const Vec3d& p) {
  const Vec3d d = (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0);
  return d.squaredNorm();
}
}  // namespace

TriangleTree::TriangleTree(const Mesh& mesh) : mesh_(mesh) {
  const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), 0u);
  std::vector<Vec3d> centroids(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const Triangle& tri = mesh.triangles[t];
    centroids[t] = (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  if (n > 0) build(0, n, centroids);
}

std::uint32_t TriangleTree::build(std::uint32_t begin, std::uint32_t end,
                                  std::vector<Vec3d>& centroids) {
  const auto self = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  AABB box, cbox;
  for (std::uint32_t k = begin; k < end; ++k) {
    const Triangle& tri = mesh_.triangles[order_[k]];
    for (int c = 0; c < 3; ++c) box.add(mesh_.positions[tri[static_cast<std::size_t>(c)]]);
    cbox.add(centroids[order_[k]]);
  }
  nodes_[self].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[self].index = begin;
    nodes_[self].count = end - begin;
    return self;
  }
  // Median split on the centroids' longest axis: balanced, so the stack of 64 always suffices.
  int axis = 0;
  cbox.extent().maxCoeff(&axis);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(
      order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
      [&](std::uint32_t x, std::uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
  build(begin, mid, centroids);
  nodes_[self].index = build(mid, end, centroids);
  return self;
}

TriangleTree::Closest TriangleTree::closest(const Vec3d& p) const {
  Closest best;
  best.distance = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  double best2 = best.distance;
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t id = stack[--top];
    const Node& node = nodes_[id];
    if (box_distance2(node.box, p) >= best2) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.index; k < node.index + node.count; ++k) {
        const Triangle& tri = mesh_.triangles[order_[k]];
        const Vec3d q = closest_on_triangle(p, mesh_.positions[tri[0]], mesh_.positions[tri[1]],
                                            mesh_.positions[tri[2]]);
        const double d2 = (q - p).squaredNorm();
        if (d2 < best2) {
          best2 = d2;
          best.point = q;
          best.triangle = order_[k];
        }
      }
      continue;
    }
    // Nearer child last, so it is taken first.
    const std::uint32_t left = id + 1, right = node.index;
    const bool left_first =
        box_distance2(nodes_[left].box, p) <= box_distance2(nodes_[right].box, p);
    stack[top++] = left_first ? right : left;
    stack[top++] = left_first ? left : right;
  }
  best.distance = std::sqrt(best2);
  return best;
}

}  // namespace lightpaint
