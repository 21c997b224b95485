#pragma once
#include <cstddef>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/mesh.hpp"

namespace lightpaint {

/// What a model is made of and what is wrong with it. Topology is counted after welding
/// vertices with exactly equal positions, as the slicer sees the mesh.
struct MeshReport {
  std::size_t vertices = 0;         ///< as stored
  std::size_t unique_vertices = 0;  ///< after welding equal positions
  std::size_t triangles = 0;
  AABB bbox;
  std::size_t components = 0;          ///< connected by shared (welded) vertices
  std::size_t boundary_edges = 0;      ///< edges with one triangle: holes or open borders
  std::size_t non_manifold_edges = 0;  ///< edges with three or more triangles
  std::size_t inconsistent_edges =
      0;  ///< manifold edges whose two triangles disagree on orientation
  std::size_t degenerate_triangles = 0;  ///< a repeated vertex, or zero area
  std::size_t duplicate_triangles = 0;   ///< same three vertices as an earlier triangle
  double surface_area = 0;
  double volume = 0;  ///< signed, by the divergence theorem; meaningful only when closed
  bool has_uv = false;
  bool has_texture = false;  ///< some triangle takes its colour from a texture
  bool has_vertex_colors = false;
  bool has_colors = false;  ///< texture, vertex or material colours (Mesh::has_colors)

  /// Watertight: every edge has exactly two triangles.
  bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
};

/// Validates a mesh that satisfies check_mesh().
MeshReport validate(const Mesh& mesh);

}  // namespace lightpaint
