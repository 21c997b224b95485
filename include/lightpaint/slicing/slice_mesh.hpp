#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/plane.hpp"

namespace lightpaint {

/// A mesh prepared once for slicing, shared by every slicing method:
/// - vertices welded by exact position (so duplicated vertices of STL-like files stitch), in
///   Morton order;
/// - triangles without repeated vertices and without duplicates, in Morton order of their
///   centroids, each keeping its corner order and the index of the input triangle it came from.
/// Morton order keeps what is near in space near in memory: per plane we touch only the few
/// thousand crossed triangles of a multi-million mesh, and memory latency is their cost.
struct SliceMesh {
  std::vector<Vec3d> vertices;
  std::vector<Triangle> triangles;    ///< welded vertex indices, in the input's corner order
  std::vector<std::uint32_t> source;  ///< input triangle index of each triangle
  /// Per triangle t and edge k (corners k and k + 1), at 3 t + k: the edge's other triangle as
  /// 4 n + k' (its edge k') when exactly two triangles share the mesh edge; kBoundary when one
  /// does, kShared when three or more do (a non-manifold edge). The stitcher pairs segment ends
  /// through it.
  std::vector<std::uint32_t> neighbours;
  static constexpr std::uint32_t kBoundary = 0xffffffffu;
  static constexpr std::uint32_t kShared = 0xfffffffeu;
  /// 4 n + k must stay below kShared.
  static constexpr std::size_t kMaxTriangles = std::size_t{1} << 30;
  /// Morton code of each triangle's centroid (ascending), for building an index; the Slicer
  /// frees it once its index is built.
  std::vector<std::uint64_t> morton;
  AABB bbox;
  double max_abs_coordinate = 0;
  std::size_t dropped_triangles = 0;  ///< degenerate (repeated vertex) or duplicate input triangles

  explicit SliceMesh(const Mesh& mesh);
};

/// The signed distance every method uses, written out so that it rounds the same everywhere: the
/// methods must agree bit for bit on which side of the plane a vertex lies.
inline double plane_distance(const Plane& plane, const Vec3d& p) {
  return plane.normal.x() * p.x() + plane.normal.y() * p.y() + plane.normal.z() * p.z() -
         plane.offset;
}

/// Tolerance for culling a box against a plane: far above the rounding of plane_distance() on
/// this mesh's coordinates (~1e-16 relative), far below any geometric feature.
inline double cull_tolerance(const SliceMesh& mesh, const Plane& plane) {
  return 1e-12 * (std::abs(plane.offset) + 2.0 * mesh.max_abs_coordinate);
}

}  // namespace lightpaint
