#include "lightpaint/slicing/slice_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/huge_pages.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_topology.hpp"  // weld_by_position
#include "lightpaint/core/morton.hpp"

namespace lightpaint {
namespace {

// SliceMesh::neighbours. Each triangle edge is filed under its lower vertex (a bucket per vertex,
// by counting), so the edges of one mesh edge meet in a bucket of a few entries: one pass over
// the triangles to count, one to file, one over the buckets, in Morton order throughout (a sort
// of all edges by key took twice as long at 3.3M triangles).
std::vector<std::uint32_t> neighbours_of(const SliceMesh& mesh) {
  const std::size_t n = mesh.triangles.size();
  if (n >= SliceMesh::kMaxTriangles) {
    throw InputError("the mesh has " + std::to_string(n) + " triangles; slicing takes at most " +
                     std::to_string(SliceMesh::kMaxTriangles - 1) + ": decimate it");
  }
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::uint32_t> start(nv + 1, 0);  // where each vertex's bucket starts
  for (const Triangle& tri : mesh.triangles) {
    ++start[std::min(tri[0], tri[1]) + 1];
    ++start[std::min(tri[1], tri[2]) + 1];
    ++start[std::min(tri[2], tri[0]) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  // 3 n entries index as 32 bits (n < 2^30).
  // Per entry: the edge's higher vertex in the high half, 4 t + k (edge k of triangle t) in the
  // low, so that sorting a bucket's few entries as integers brings each mesh edge's together.
  HugeArray<std::uint64_t> filed(3 * n);
  for (std::size_t t = 0; t < n; ++t) {
    const Triangle& tri = mesh.triangles[t];
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[k == 2 ? 0 : k + 1];
      filed.data[start[std::min(a, b)]++] = std::uint64_t{std::max(a, b)} << 32 | (4 * t + k);
    }
  }
  // Filing moved each start to the next bucket's: bucket v is now [start[v - 1], start[v]).
  std::vector<std::uint32_t> neighbours;
  reserve_huge(neighbours, 3 * n);
  neighbours.resize(3 * n);
  auto slot = [&](std::uint64_t e) -> std::uint32_t& {
    const std::uint32_t h = static_cast<std::uint32_t>(e);
    return neighbours[3 * std::size_t{h >> 2} + (h & 3)];
  };
  for (std::size_t v = 0; v < nv; ++v) {
    std::uint64_t* first = filed.data + (v == 0 ? 0 : start[v - 1]);
    std::uint64_t* last = filed.data + start[v];
    for (std::uint64_t* i = first + 1; i < last; ++i) {  // insertion sort: a handful of entries
      const std::uint64_t x = *i;
      std::uint64_t* j = i;
      for (; j > first && *(j - 1) > x; --j) *j = *(j - 1);
      *j = x;
    }
    for (std::uint64_t* run = first; run != last;) {
      std::uint64_t* end = run + 1;
      while (end != last && (*end >> 32) == (*run >> 32)) ++end;
      if (end - run == 2) {
        slot(run[0]) = static_cast<std::uint32_t>(run[1]);
        slot(run[1]) = static_cast<std::uint32_t>(run[0]);
      } else {
        const std::uint32_t mark = end - run == 1 ? SliceMesh::kBoundary : SliceMesh::kShared;
        for (std::uint64_t* f = run; f != end; ++f) slot(*f) = mark;
      }
      run = end;
    }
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
