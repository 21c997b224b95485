#include "lightpaint/core/mesh_topology.hpp"

#include <algorithm>
#include <numeric>

#include "core/huge_pages.hpp"
#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/morton.hpp"

namespace lightpaint {

WeldedVertices weld_by_position(const std::vector<Vec3d>& positions) {
  const std::size_t n = positions.size();
  AABB box;
  for (const Vec3d& p : positions) box.add(p);
  const MortonEncoder encode(box);
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> order;
  reserve_huge(keys, n);
  reserve_huge(order, n);
  for (std::size_t i = 0; i < n; ++i) {
    keys.push_back(encode(positions[i]));
    order.push_back(static_cast<std::uint32_t>(i));
  }
  radix_sort_pairs(keys, order);

  // Equal positions have equal codes, so they are neighbours after the sort; within a run of
  // equal codes, order lexicographically to bring exact duplicates together.
  auto lex_less = [&](std::uint32_t a, std::uint32_t b) {
    const Vec3d& p = positions[a];
    const Vec3d& q = positions[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    return p.z() < q.z();
  };
  WeldedVertices out;
  reserve_huge(out.id, n);
  out.id.resize(n);
  reserve_huge(out.unique, n);
  for (std::size_t run = 0; run < n;) {
    std::size_t end = run + 1;
    while (end < n && keys[end] == keys[run]) ++end;
    if (end - run > 1) std::sort(order.begin() + run, order.begin() + end, lex_less);
    for (std::size_t i = run; i < end; ++i) {
      const Vec3d& p = positions[order[i]];
      if (i == run || p != positions[order[i - 1]]) out.unique.push_back(p);
      out.id[order[i]] = static_cast<std::uint32_t>(out.unique.size() - 1);
    }
    run = end;
  }
  return out;
}

std::vector<std::array<std::uint32_t, 3>> triangle_neighbors(const std::vector<Triangle>& triangles,
                                                             std::size_t vertex_count) {
  // Vertex -> incident triangles, as compressed rows (counting sort: linear time).
  std::vector<std::uint32_t> start(vertex_count + 1, 0);
  for (const Triangle& t : triangles) {
    for (std::uint32_t v : t) ++start[v + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> incident(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t v : triangles[t]) incident[fill[v]++] = static_cast<std::uint32_t>(t);
  }

  std::vector<std::array<std::uint32_t, 3>> nbr(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = tri[e];
      const std::uint32_t b = tri[(e + 1) % 3];
      std::uint32_t found = kBoundaryEdge;
      for (std::uint32_t k = start[a]; k < start[a + 1]; ++k) {
        const std::uint32_t u = incident[k];
        if (u == t) continue;
        const Triangle& o = triangles[u];
        if (o[0] != b && o[1] != b && o[2] != b) continue;
        found = (found == kBoundaryEdge) ? u : kNonManifoldEdge;
        if (found == kNonManifoldEdge) break;
      }
      nbr[t][e] = found;
    }
  }
  return nbr;
}

}  // namespace lightpaint
