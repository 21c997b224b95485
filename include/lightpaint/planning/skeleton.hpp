#pragma once
// From a model to its curve skeleton (the paper's §3.2.1): a watertight proxy for CGAL's
// mean-curvature-flow skeletonization (Tagliasacchi et al. 2012), the skeleton as a graph, and
// its branches between joints and extremities.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "lightpaint/core/mesh.hpp"

namespace lightpaint {

struct ProxyOptions {
  /// Models with more triangles are decimated (CGAL edge collapse) to this many before the
  /// skeleton: the flow's cost grows faster than linearly, and its result hardly changes.
  std::size_t max_triangles = 6000;
  /// Alpha wrapping (for models that are not closed 2-manifold single components): alpha as a
  /// fraction of the bounding box diagonal. Smaller follows the shape more closely (and costs
  /// more); 1/40 closes holes a little larger than 2.5% of the model.
  double alpha_fraction = 1.0 / 40.0;
  /// Holes whose boundary is shorter than this fraction of the bounding box diagonal are filled
  /// (the model otherwise kept as it is) instead of wrapping the whole model.
  double max_hole_fraction = 0.1;
  /// The wrap's offset from the input surface, as a fraction of alpha.
  double offset_fraction = 1.0 / 30.0;
};

/// The mesh the skeleton is computed on, and what was done to make it.
struct Proxy {
  Mesh mesh;
  bool filled = false;               ///< small holes filled (CGAL's triangulate_hole)
  bool wrapped = false;              ///< alpha-wrapped, because the model was not watertight
  bool decimated = false;            ///< edge-collapsed to ProxyOptions::max_triangles
  std::vector<std::string> actions;  ///< for the user: what was done and why
};

/// A closed, 2-manifold, single-component triangle mesh standing for `model`: the model itself
/// when it already is one (small enough), else its alpha wrap (holes closed, parts joined,
/// non-manifold edges resolved), decimated when large. Throws InputError for a model that cannot
/// stand for a solid (flat: zero volume; too few triangles).
Proxy make_skeleton_proxy(const Mesh& model, const ProxyOptions& options = {});

struct SkeletonOptions {
  /// CGAL's quality_speed_tradeoff and medially_centered_speed_tradeoff, as multiples of the
  /// bounding box diagonal's default scale (CGAL's defaults are 0.1 and 0.2 times an internal
  /// scale); 1 keeps CGAL's defaults.
  double quality_speed_tradeoff = 0.1;
  double medially_centered_speed_tradeoff = 0.2;
  int max_iterations = 500;
};

/// A curve skeleton: points and the edges between them (an undirected graph).
struct Skeleton {
  std::vector<Vec3d> points;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  /// Fraction of skeleton points inside the original model (1 when all are; measured only for a
  /// closed original, else inside the proxy). A skeleton point outside means the proxy strayed.
  double inside_fraction = 1.0;
  /// Points the flow left outside that were moved to the centroid of their surface vertices.
  std::size_t moved_inside = 0;
};

/// CGAL's mean-curvature-flow skeleton of a proxy. `progress` (may be empty) is called with a
/// fraction in [0, 1] now and then.
Skeleton mean_curvature_skeleton(const Proxy& proxy, const Mesh& original,
                                 const SkeletonOptions& options = {},
                                 const std::function<void(double)>& progress = {});

/// The points of `points` that are vertices of their convex hull (CGAL's convex_hull_3): the
/// extremes of any linear function over the points lie among them (the planner's test of
/// whether a plane cuts the model).
std::vector<Vec3d> convex_hull_vertices(const std::vector<Vec3d>& points);

/// A mesh with `target` triangles at most, by CGAL's edge collapse (Lindstrom-Turk), for a
/// closed 2-manifold input. Used by the proxy and by benchmarks.
Mesh decimate(const Mesh& closed_mesh, std::size_t target);

}  // namespace lightpaint
