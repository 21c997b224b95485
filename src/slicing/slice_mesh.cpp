#include "lightpaint/slicing/slice_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/huge_pages.hpp"
#include "lightpaint/core/mesh_topology.hpp"  // weld_by_position
#include "lightpaint/core/morton.hpp"

namespace lightpaint {
namespace {

// SliceMesh::neighbours: every triangle edge keyed by its two welded vertices and sorted, so the
// edges of one mesh edge meet in a run.
std::vector<std::uint32_t> neighbours_of(const SliceMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  if (n >= SliceMesh::kMaxTriangles) {
    throw InputError("the mesh has " + std::to_string(n) + " triangles; slicing takes at most " +
                     std::to_string(SliceMesh::kMaxTriangles - 1) + ": decimate it");
  }
  const std::uint64_t nv = mesh.vertices.size();
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> half;  // 4 t + k: edge k of triangle t
  reserve_huge(keys, 3 * n);
  reserve_huge(half, 3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& tri = mesh.triangles[t];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint64_t a = tri[k], b = tri[k == 2 ? 0 : k + 1];
      keys.push_back(std::min(a, b) * nv + std::max(a, b));
      half.push_back(static_cast<std::uint32_t>(4 * t + k));
    }
  }
  radix_sort_pairs(keys, half);
  std::vector<std::uint32_t> neighbours;
  reserve_huge(neighbours, 3 * n);
  neighbours.resize(3 * n);
  auto slot = [&](std::uint32_t h) -> std::uint32_t& { return neighbours[3 * (h >> 2) + (h & 3)]; };
  for (std::size_t run = 0; run < keys.size();) {
    std::size_t end = run + 1;
    while (end < keys.size() && keys[end] == keys[run]) ++end;
    if (end - run == 2) {
      slot(half[run]) = half[run + 1];
      slot(half[run + 1]) = half[run];
    } else {
      for (std::size_t i = run; i < end; ++i)
        slot(half[i]) = end - run == 1 ? SliceMesh::kBoundary : SliceMesh::kShared;
    }
    run = end;
  }
  return neighbours;
}

}  // namespace

SliceMesh::SliceMesh(const Mesh& mesh) {
  check_mesh(mesh, "slicing");
  WeldedVertices welded = weld_by_position(mesh.positions);
  vertices = std::move(welded.unique);
  for (const Vec3d& p : vertices) {
    bbox.add(p);
    max_abs_coordinate = std::max(max_abs_coordinate, p.cwiseAbs().maxCoeff());
  }

  // Drop triangles with a repeated vertex (they cut nothing) and exact duplicates (same vertex
  // set): a duplicate would make its edges look non-manifold and be drawn twice.
  const std::size_t n = mesh.triangles.size();
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> order;
  reserve_huge(keys, n);
  reserve_huge(order, n);
  const MortonEncoder encode(bbox);
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& in = mesh.triangles[t];
    const Triangle w{welded.id[in[0]], welded.id[in[1]], welded.id[in[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    keys.push_back(encode((vertices[w[0]] + vertices[w[1]] + vertices[w[2]]) / 3.0));
    order.push_back(static_cast<std::uint32_t>(t));
  }
  radix_sort_pairs(keys, order);

  reserve_huge(triangles, order.size());  // read at random by every plane
  reserve_huge(source, order.size());
  reserve_huge(morton, order.size());
  // Duplicates share a centroid, hence a Morton code, so they meet within a run of equal codes;
  // there, sort (vertex set, position) pairs and keep the first of each vertex set.
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::size_t>> run_keys;
  auto welded_triangle = [&](std::size_t i) {
    const Triangle& in = mesh.triangles[order[i]];
    return Triangle{welded.id[in[0]], welded.id[in[1]], welded.id[in[2]]};
  };
  for (std::size_t run = 0; run < order.size();) {
    std::size_t end = run + 1;
    while (end < order.size() && keys[end] == keys[run]) ++end;
    if (end - run == 1) {
      triangles.push_back(welded_triangle(run));
      source.push_back(order[run]);
      morton.push_back(keys[run]);
      run = end;
      continue;
    }
    run_keys.clear();
    for (std::size_t i = run; i < end; ++i) {
      std::array<std::uint32_t, 3> key = welded_triangle(i);
      std::sort(key.begin(), key.end());
      run_keys.emplace_back(key, i);
    }
    std::sort(run_keys.begin(), run_keys.end());
    std::vector<char> keep(end - run, 0);
    for (std::size_t k = 0; k < run_keys.size(); ++k) {
      if (k == 0 || run_keys[k].first != run_keys[k - 1].first) keep[run_keys[k].second - run] = 1;
    }
    for (std::size_t i = run; i < end; ++i) {
      if (!keep[i - run]) continue;
      triangles.push_back(welded_triangle(i));
      source.push_back(order[i]);
      morton.push_back(keys[i]);
    }
    run = end;
  }
  dropped_triangles = n - triangles.size();
  neighbours = neighbours_of(*this);
}

}  // namespace lightpaint
