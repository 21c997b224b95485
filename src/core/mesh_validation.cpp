#include "lightpaint/core/mesh_validation.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

#include "lightpaint/core/mesh_topology.hpp"
#include "lightpaint/core/union_find.hpp"

namespace lightpaint {

MeshReport validate(const Mesh& mesh) {
  MeshReport r;
  r.vertices = mesh.positions.size();
  r.triangles = mesh.triangles.size();
  r.has_uv = mesh.has_uv();
  r.has_texture = mesh.has_texture();
  r.has_vertex_colors = mesh.has_vertex_colors();
  r.has_colors = mesh.has_colors();
  for (const Vec3d& p : mesh.positions) r.bbox.add(p);

  const WeldedVertices welded = weld_by_position(mesh.positions);
  r.unique_vertices = welded.unique.size();
  const double diag = r.bbox.empty() ? 0.0 : r.bbox.extent().norm();
  // A triangle whose area is below this is degenerate: ~1e-14 of the model's size squared is
  // far below any modelling precision and well above double rounding of the cross product.
  const double area_floor = 1e-14 * diag * diag;

  std::vector<Triangle> proper;  // welded, without repeated vertices
  proper.reserve(mesh.triangles.size());
  std::vector<std::array<std::uint32_t, 3>> sorted_keys;
  sorted_keys.reserve(mesh.triangles.size());
  UnionFind uf(welded.unique.size());
  for (const Triangle& t : mesh.triangles) {
    const Triangle w{welded.id[t[0]], welded.id[t[1]], welded.id[t[2]]};
    uf.unite(w[0], w[1]);
    uf.unite(w[1], w[2]);
    const Vec3d& a = welded.unique[w[0]];
    const Vec3d& b = welded.unique[w[1]];
    const Vec3d& c = welded.unique[w[2]];
    const Vec3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    r.surface_area += area;
    r.volume += a.dot(b.cross(c)) / 6.0;
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      ++r.degenerate_triangles;
      continue;
    }
    if (area <= area_floor) ++r.degenerate_triangles;
    proper.push_back(w);
    std::array<std::uint32_t, 3> key = w;
    std::sort(key.begin(), key.end());
    sorted_keys.push_back(key);
  }

  std::vector<char> used(welded.unique.size(), 0);
  for (const Triangle& t : mesh.triangles) {
    for (std::uint32_t v : t) used[welded.id[v]] = 1;
  }
  for (std::uint32_t v = 0; v < used.size(); ++v) {
    if (used[v] && uf.find(v) == v) ++r.components;
  }

  std::sort(sorted_keys.begin(), sorted_keys.end());
  for (std::size_t i = 1; i < sorted_keys.size(); ++i) {
    if (sorted_keys[i] == sorted_keys[i - 1]) ++r.duplicate_triangles;
  }

  const auto nbr = triangle_neighbors(proper, welded.unique.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> non_manifold;
  for (std::size_t t = 0; t < proper.size(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = proper[t][e];
      const std::uint32_t b = proper[t][(e + 1) % 3];
      const std::uint32_t u = nbr[t][e];
      if (u == kBoundaryEdge) {
        ++r.boundary_edges;
      } else if (u == kNonManifoldEdge) {
        non_manifold.emplace_back(std::min(a, b), std::max(a, b));
      } else if (u > t && has_directed_edge(proper[u], a, b)) {
        ++r.inconsistent_edges;  // both traverse a -> b: one of them is flipped
      }
    }
  }
  std::sort(non_manifold.begin(), non_manifold.end());
  r.non_manifold_edges = static_cast<std::size_t>(
      std::unique(non_manifold.begin(), non_manifold.end()) - non_manifold.begin());
  return r;
}

}  // namespace lightpaint
