// Everything of planning that instantiates CGAL's templates lives in this one translation unit
// (they take long to compile): alpha wrapping, decimation, the mean-curvature-flow skeleton and
// the inside test.

// CGAL's containers allocate through the deterministic arena (deterministic_heap.hpp says why):
// CGAL_ALLOCATOR is CGAL's own hook for its default allocator, read by the first CGAL header.
#include "deterministic_heap.hpp"
#define CGAL_ALLOCATOR(T) ::lightpaint::detail::DeterministicAllocator<T>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/convex_hull_3.h>

#include <CGAL/Random.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_topology.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/planning/skeleton.hpp"

namespace lightpaint {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

SurfaceMesh to_surface_mesh(const Mesh& mesh) {
  const WeldedVertices w = weld_by_position(mesh.positions);
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(w.unique.size());
  for (const Vec3d& p : w.unique) v.push_back(sm.add_vertex(Point(p.x(), p.y(), p.z())));
  for (const Triangle& t : mesh.triangles) {
    const auto a = v[w.id[t[0]]], b = v[w.id[t[1]]], c = v[w.id[t[2]]];
    if (a == b || b == c || a == c) continue;
    sm.add_face(a, b, c);  // refused (null face) where it would break manifoldness
  }
  return sm;
}

Mesh from_surface_mesh(const SurfaceMesh& sm) {
  Mesh m;
  std::vector<std::uint32_t> id(sm.number_of_vertices() + sm.number_of_removed_vertices());
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    id[v.idx()] = static_cast<std::uint32_t>(m.positions.size());
    m.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    Triangle t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) t[k] = id[v.idx()];
      ++k;
    }
    if (k == 3) m.triangles.push_back(t);
  }
  return m;
}

std::string count(std::size_t n) {
  return std::to_string(n);
}

// Edge collapse (Lindstrom-Turk) down to about `target` faces.
void collapse_to(SurfaceMesh& sm, std::size_t target) {
  namespace SMS = CGAL::Surface_mesh_simplification;
  // The stop predicate counts edges: a closed mesh has 3/2 edges per face.
  SMS::edge_collapse(sm, SMS::Count_stop_predicate<SurfaceMesh>(target * 3 / 2));
  sm.collect_garbage();
}

}  // namespace

std::vector<Vec3d> convex_hull_vertices(const std::vector<Vec3d>& points) {
  if (points.size() < 4) return points;
  std::vector<Point> in;
  in.reserve(points.size());
  for (const Vec3d& p : points) in.emplace_back(p.x(), p.y(), p.z());
  SurfaceMesh hull;
  CGAL::convex_hull_3(in.begin(), in.end(), hull);
  std::vector<Vec3d> out;
  out.reserve(hull.number_of_vertices());
  for (const auto v : hull.vertices()) {
    const Point& p = hull.point(v);
    out.emplace_back(p.x(), p.y(), p.z());
  }
  // Degenerate input (all points on a plane or a line) gives no polyhedron: keep every point.
  return out.size() >= 3 ? out : points;
}

Mesh decimate(const Mesh& closed_mesh, std::size_t target) {
  SurfaceMesh sm = to_surface_mesh(closed_mesh);
  if (sm.number_of_faces() > target) collapse_to(sm, target);
  return from_surface_mesh(sm);
}

Proxy make_skeleton_proxy(const Mesh& model, const ProxyOptions& options) {
  // Alpha wrapping's triangulation orders its cells by address too (deterministic_heap.hpp).
  const detail::DeterministicHeapScope deterministic_heap;
  // CGAL's algorithms draw from one process-wide generator: seed it so the same model always
  // gives the same proxy and skeleton, in any process and on any call.
  CGAL::get_default_random() = CGAL::Random(0);
  if (model.triangles.size() < 4) {
    throw InputError("the model has " + count(model.triangles.size()) +
                     " triangles: a path needs a solid model (at least a closed surface of 4 "
                     "triangles)");
  }
  const MeshReport report = validate(model);
  const double diag = report.bbox.extent().norm();
  const Vec3d ext = report.bbox.max - report.bbox.min;
  const double thinnest = ext.minCoeff();
  if (!(diag > 0) || thinnest <= 1e-6 * diag) {
    throw InputError("the model is flat (its bounding box is " + std::to_string(ext.x()) + " x " +
                     std::to_string(ext.y()) + " x " + std::to_string(ext.z()) +
                     "): a light painting needs a solid; give it thickness");
  }
  Proxy proxy;
  const bool watertight = report.closed() && report.components == 1 &&
                          report.inconsistent_edges == 0 && report.duplicate_triangles == 0 &&
                          report.degenerate_triangles == 0;
  SurfaceMesh sm;
  bool closed = false;
  if (watertight) {
    sm = to_surface_mesh(model);
    closed = sm.number_of_faces() == report.triangles && CGAL::is_closed(sm);
    if (!closed) proxy.actions.push_back("the model's surface is not 2-manifold at a vertex");
  }
  // Small holes in an otherwise clean single surface are filled (the shape is kept exactly);
  // anything else is alpha-wrapped below.
  const bool only_holes = !watertight && report.boundary_edges > 0 &&
                          report.non_manifold_edges == 0 && report.components == 1 &&
                          report.inconsistent_edges == 0 && report.degenerate_triangles == 0 &&
                          report.duplicate_triangles == 0;
  if (only_holes) {
    SurfaceMesh filled = to_surface_mesh(model);
    std::vector<SurfaceMesh::Halfedge_index> cycles;
    CGAL::Polygon_mesh_processing::extract_boundary_cycles(filled, std::back_inserter(cycles));
    bool small = filled.number_of_faces() == report.triangles;
    for (auto h : cycles) {
      double perimeter = 0;
      for (auto e : CGAL::halfedges_around_face(h, filled)) {
        perimeter += std::sqrt(
            CGAL::squared_distance(filled.point(filled.source(e)), filled.point(filled.target(e))));
      }
      if (perimeter > options.max_hole_fraction * diag) small = false;
    }
    if (small) {
      for (auto h : cycles) {
        std::vector<SurfaceMesh::Face_index> patch;
        CGAL::Polygon_mesh_processing::triangulate_hole(filled, h, std::back_inserter(patch));
      }
      if (CGAL::is_closed(filled) && CGAL::is_valid_polygon_mesh(filled)) {
        sm = std::move(filled);
        closed = true;
        proxy.filled = true;
        proxy.actions.push_back("closed " + count(cycles.size()) + " small hole(s) (" +
                                count(report.boundary_edges) + " boundary edges) for the skeleton");
      }
    }
  }
  if (!closed) {
    std::string why;
    if (report.boundary_edges) why += count(report.boundary_edges) + " boundary edges, ";
    if (report.non_manifold_edges)
      why += count(report.non_manifold_edges) + " non-manifold edges, ";
    if (report.components > 1) why += count(report.components) + " parts, ";
    if (report.inconsistent_edges) why += count(report.inconsistent_edges) + " flipped edges, ";
    if (report.degenerate_triangles || report.duplicate_triangles) {
      why += count(report.degenerate_triangles + report.duplicate_triangles) +
             " degenerate or duplicate triangles, ";
    }
    if (why.empty()) why = "a non-manifold vertex, ";
    why.resize(why.size() - 2);
    const double alpha = options.alpha_fraction * diag;
    const double offset = options.offset_fraction * alpha;
    std::vector<Point> points;
    points.reserve(model.positions.size());
    for (const Vec3d& p : model.positions) points.emplace_back(p.x(), p.y(), p.z());
    std::vector<std::array<std::size_t, 3>> faces;
    faces.reserve(model.triangles.size());
    for (const Triangle& t : model.triangles) faces.push_back({t[0], t[1], t[2]});
    SurfaceMesh wrap;
    CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
    if (wrap.number_of_faces() == 0 || !CGAL::is_closed(wrap)) {
      throw InputError("could not make a watertight proxy of the model (" + why +
                       "): repair it in a mesh editor (close holes, join parts)");
    }
    sm = std::move(wrap);
    proxy.wrapped = true;
    proxy.actions.push_back("the model is not watertight (" + why +
                            "): the skeleton is computed on its alpha wrap (alpha " +
                            std::to_string(alpha) + ", " + count(sm.number_of_faces()) +
                            " triangles)");
  }
  if (sm.number_of_faces() > options.max_triangles) {
    const std::size_t before = sm.number_of_faces();
    collapse_to(sm, options.max_triangles);
    proxy.decimated = true;
    proxy.actions.push_back("decimated from " + count(before) + " to " +
                            count(sm.number_of_faces()) + " triangles for the skeleton");
  }
  if (!CGAL::Polygon_mesh_processing::is_outward_oriented(sm)) {
    CGAL::Polygon_mesh_processing::reverse_face_orientations(sm);
  }
  proxy.mesh = from_surface_mesh(sm);
  return proxy;
}

Skeleton mean_curvature_skeleton(const Proxy& proxy, const Mesh& original,
                                 const SkeletonOptions& options,
                                 const std::function<void(double)>& progress) {
  // The flow's meso-skeleton orders its edges by address (deterministic_heap.hpp).
  const detail::DeterministicHeapScope deterministic_heap;
  // The flow's Delaunay step shuffles its points with std::rand (CGAL's spatial sort): seed both
  // generators so the same proxy always gives the same skeleton.
  CGAL::get_default_random() = CGAL::Random(0);
  std::srand(0);
  SurfaceMesh sm = to_surface_mesh(proxy.mesh);
  if (sm.number_of_faces() != proxy.mesh.triangles.size() || !CGAL::is_closed(sm)) {
    throw Error("internal: the skeleton proxy is not a closed 2-manifold");
  }
  using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;
  Skeletonization mcs(sm);
  mcs.set_quality_speed_tradeoff(options.quality_speed_tradeoff);
  mcs.set_medially_centered_speed_tradeoff(options.medially_centered_speed_tradeoff);
  mcs.set_max_iterations(static_cast<std::size_t>(options.max_iterations));
  // contract_until_convergence(), step by step so that progress can be shown: it stops when the
  // area changes by less than area_variation_factor() of the original area in one step.
  const double area0 = CGAL::Polygon_mesh_processing::area(sm);
  double last_area = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    mcs.contract_geometry();
    mcs.remesh();
    mcs.detect_degeneracies();
    const double area = CGAL::Polygon_mesh_processing::area(mcs.meso_skeleton());
    if (progress && area0 > 0) progress(std::min(0.95, 1.0 - area / area0));
    if (std::abs(last_area - area) / area0 < mcs.area_variation_factor()) break;
    last_area = area;
  }
  Skeletonization::Skeleton graph;
  mcs.convert_to_skeleton(graph);
  // Inside test against the original when it is watertight, else against the proxy.
  const MeshReport report = validate(original);
  SurfaceMesh reference;
  if (report.closed() && report.components == 1) reference = to_surface_mesh(original);
  if (!CGAL::is_closed(reference) || reference.number_of_faces() == 0) reference = sm;
  CGAL::Side_of_triangle_mesh<SurfaceMesh, K> side(reference);
  auto inside = [&](const Point& p) { return side(p) != CGAL::ON_UNBOUNDED_SIDE; };
  Skeleton out;
  std::map<Skeletonization::Skeleton::vertex_descriptor, std::uint32_t> id;
  std::size_t n_inside = 0, moved = 0;
  for (auto v : CGAL::make_range(vertices(graph))) {
    Point p = graph[v].point;
    // The flow can leave points of thin parts (legs, horns) just outside the surface: such a
    // point moves to the centroid of the surface vertices that collapsed into it (the centre of
    // the ring around a leg), when that is inside.
    if (!inside(p) && !graph[v].vertices.empty()) {
      double x = 0, y = 0, z = 0;
      for (auto sv : graph[v].vertices) {
        const Point& q = sm.point(sv);
        x += q.x(), y += q.y(), z += q.z();
      }
      const double k = static_cast<double>(graph[v].vertices.size());
      const Point c(x / k, y / k, z / k);
      if (inside(c)) p = c, ++moved;
    }
    if (inside(p)) ++n_inside;
    id[v] = static_cast<std::uint32_t>(out.points.size());
    out.points.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto e : CGAL::make_range(edges(graph))) {
    out.edges.emplace_back(id[source(e, graph)], id[target(e, graph)]);
  }
  out.moved_inside = moved;
  out.inside_fraction =
      out.points.empty() ? 0.0
                         : static_cast<double>(n_inside) / static_cast<double>(out.points.size());
  if (progress) progress(1.0);
  return out;
}

}  // namespace lightpaint
