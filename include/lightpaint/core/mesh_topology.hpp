#pragma once
// Connectivity shared by validation, slicing and subdivision.
#include <cstdint>
#include <limits>
#include <vector>

#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// Vertices welded by exact position. `unique` is in Morton order (near in space, near in memory);
/// `id[i]` is the index in `unique` of input vertex i.
struct WeldedVertices {
  std::vector<Vec3d> unique;
  std::vector<std::uint32_t> id;
};

/// Welds vertices that have exactly the same coordinates (as STL files and per-corner exporters
/// duplicate them). Linear time plus small sorts of equal Morton codes.
WeldedVertices weld_by_position(const std::vector<Vec3d>& positions);

/// Neighbour of a triangle across one edge.
constexpr std::uint32_t kBoundaryEdge = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t kNonManifoldEdge = kBoundaryEdge - 1;

/// `result[t][e]` is the triangle on the other side of edge e = (t[e], t[(e+1)%3]) of triangle t:
/// the one other triangle that has both end points, kBoundaryEdge when there is none, or
/// kNonManifoldEdge when two or more others share it. Triangles must not repeat a vertex.
std::vector<std::array<std::uint32_t, 3>> triangle_neighbors(const std::vector<Triangle>& triangles,
                                                             std::size_t vertex_count);

/// True when triangle t contains the directed edge (a, b) in its corner order.
inline bool has_directed_edge(const Triangle& t, std::uint32_t a, std::uint32_t b) {
  return (t[0] == a && t[1] == b) || (t[1] == a && t[2] == b) || (t[2] == a && t[0] == b);
}

}  // namespace lightpaint
