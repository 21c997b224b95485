// CGAL's Polygon_mesh_slicer as an independent oracle: same number of polylines and the same
// total length (1e-9 relative) on the sample models for many random planes.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include "lightpaint/core/mesh_topology.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/plane_sets.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;

// CGAL's Surface_mesh refuses faces that would make it non-manifold (the cow has two): both
// slicers get the mesh of the faces it accepted.
SurfaceMesh to_cgal(Mesh& mesh) {
  const WeldedVertices w = weld_by_position(mesh.positions);
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  for (const Vec3d& p : w.unique) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  std::vector<Triangle> kept;
  for (const Triangle& t : mesh.triangles) {
    if (sm.add_face(v[w.id[t[0]]], v[w.id[t[1]]], v[w.id[t[2]]]) != SurfaceMesh::null_face()) {
      kept.push_back(t);
    }
  }
  EXPECT_GE(kept.size() + 2, mesh.triangles.size());
  mesh.triangles = kept;
  return sm;
}

class CgalOracle : public ::testing::TestWithParam<const char*> {};

TEST_P(CgalOracle, same_polyline_count_and_length_as_cgal_polygon_mesh_slicer) {
  Mesh mesh = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/" + GetParam()).mesh;
  const SurfaceMesh sm = to_cgal(mesh);
  ASSERT_EQ(sm.number_of_faces(), mesh.triangles.size());
  CGAL::Polygon_mesh_slicer<SurfaceMesh, K> cgal_slicer(sm);
  Slicer slicer(mesh);
  Contour ours;
  int i = 0;
  for (const Plane& plane : random_planes(mesh, 200, 2024)) {
    const Vec3d& n = plane.normal;
    const double d = plane.offset;
    ++i;
    std::vector<std::vector<K::Point_3>> polylines;
    cgal_slicer(K::Plane_3(n.x(), n.y(), n.z(), -d), std::back_inserter(polylines));
    double cgal_length = 0;
    for (const auto& p : polylines) {
      for (std::size_t k = 0; k + 1 < p.size(); ++k) {
        cgal_length += std::sqrt(CGAL::squared_distance(p[k], p[k + 1]));
      }
    }
    slicer.slice(Plane{n, d}, ours);
    EXPECT_EQ(ours.size(), polylines.size()) << GetParam() << " plane " << i;
    EXPECT_NEAR(ours.length(), cgal_length, 1e-9 * cgal_length) << GetParam() << " plane " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(SampleModels, CgalOracle,
                         ::testing::Values("ChineseDragon-10kv.off", "triceratops.off", "cow.off",
                                           "dino.off", "elephant.off", "elephant-with-holes.off"));

}  // namespace
}  // namespace lightpaint
