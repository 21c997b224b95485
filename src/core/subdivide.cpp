#include "lightpaint/core/subdivide.hpp"

#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_topology.hpp"

namespace lightpaint {

Mesh loop_subdivide(const Mesh& mesh) {
  const WeldedVertices welded = weld_by_position(mesh.positions);
  std::vector<Triangle> tris;
  std::vector<std::size_t> source;  // input triangle of each kept triangle, for its colours
  tris.reserve(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& in = mesh.triangles[t];
    const Triangle w{welded.id[in[0]], welded.id[in[1]], welded.id[in[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    tris.push_back(w);
    source.push_back(t);
  }
  const std::size_t nv = welded.unique.size();
  const auto nbr = triangle_neighbors(tris, nv);

  Mesh out;
  out.materials = mesh.materials;
  out.textures = mesh.textures;
  out.positions.resize(nv);
  std::vector<std::array<std::uint32_t, 3>> edge_vertex(tris.size());
  std::vector<Vec3d> ring_sum(nv, Vec3d::Zero()), rim_sum(nv, Vec3d::Zero());
  std::vector<int> valence(nv, 0), rim_count(nv, 0);

  for (std::size_t t = 0; t < tris.size(); ++t) {
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = nbr[t][e];
      if (u == kNonManifoldEdge) {
        throw InputError("loop_subdivide: the mesh has non-manifold edges; repair it first");
      }
      const std::uint32_t a = tris[t][e];
      const std::uint32_t b = tris[t][(e + 1) % 3];
      if (u != kBoundaryEdge && u < t) {
        // The neighbour made this edge's vertex already: find its edge (b, a) or (a, b).
        for (int f = 0; f < 3; ++f) {
          const std::uint32_t p = tris[u][f];
          const std::uint32_t q = tris[u][(f + 1) % 3];
          if ((p == b && q == a) || (p == a && q == b)) edge_vertex[t][e] = edge_vertex[u][f];
        }
        continue;
      }
      const Vec3d& pa = welded.unique[a];
      const Vec3d& pb = welded.unique[b];
      Vec3d p;
      if (u == kBoundaryEdge) {
        p = 0.5 * (pa + pb);
        rim_sum[a] += pb;
        rim_sum[b] += pa;
        ++rim_count[a];
        ++rim_count[b];
      } else {
        const Vec3d& c = welded.unique[tris[t][(e + 2) % 3]];
        Vec3d d = c;
        for (std::uint32_t v : tris[u]) {
          if (v != a && v != b) d = welded.unique[v];
        }
        p = 0.375 * (pa + pb) + 0.125 * (c + d);
      }
      ring_sum[a] += pb;
      ring_sum[b] += pa;
      ++valence[a];
      ++valence[b];
      edge_vertex[t][e] = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(p);
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3d& p = welded.unique[v];
    if (rim_count[v] == 2) {
      out.positions[v] = 0.75 * p + 0.125 * rim_sum[v];
    } else if (rim_count[v] == 0 && valence[v] >= 3) {
      const double n = valence[v];
      // Warren's weights: beta = 3/16 for valence 3, 3/(8n) otherwise.
      const double beta = valence[v] == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      out.positions[v] = (1.0 - n * beta) * p + beta * ring_sum[v];
    } else {
      out.positions[v] = p;  // corners of the boundary (pinched rims) stay put
    }
  }

  out.triangles.reserve(4 * tris.size());
  if (mesh.has_uv()) out.corner_uvs.reserve(12 * tris.size());
  if (mesh.has_vertex_colors()) out.corner_colors.reserve(12 * tris.size());
  if (!mesh.triangle_materials.empty()) out.triangle_materials.reserve(4 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const auto [a, b, c] = tris[t];
    const auto [ab, bc, ca] = edge_vertex[t];
    out.triangles.push_back({a, ab, ca});
    out.triangles.push_back({ab, b, bc});
    out.triangles.push_back({ca, bc, c});
    out.triangles.push_back({ab, bc, ca});
    if (mesh.has_uv()) {
      const Vec2f* uv = &mesh.corner_uvs[3 * source[t]];
      const Vec2f uab = 0.5f * (uv[0] + uv[1]), ubc = 0.5f * (uv[1] + uv[2]),
                  uca = 0.5f * (uv[2] + uv[0]);
      for (const Vec2f& q : {uv[0], uab, uca, uab, uv[1], ubc, uca, ubc, uv[2], uab, ubc, uca}) {
        out.corner_uvs.push_back(q);
      }
    }
    if (mesh.has_vertex_colors()) {
      const Rgba* k = &mesh.corner_colors[3 * source[t]];
      const auto mid = [](const Rgba& p, const Rgba& q) {
        return Rgba{0.5f * (p[0] + q[0]), 0.5f * (p[1] + q[1]), 0.5f * (p[2] + q[2]),
                    0.5f * (p[3] + q[3])};
      };
      const Rgba kab = mid(k[0], k[1]), kbc = mid(k[1], k[2]), kca = mid(k[2], k[0]);
      for (const Rgba& q : {k[0], kab, kca, kab, k[1], kbc, kca, kbc, k[2], kab, kbc, kca})
        out.corner_colors.push_back(q);
    }
    if (!mesh.triangle_materials.empty())
      out.triangle_materials.insert(out.triangle_materials.end(), 4,
                                    mesh.triangle_materials[source[t]]);
  }
  return out;
}

}  // namespace lightpaint
