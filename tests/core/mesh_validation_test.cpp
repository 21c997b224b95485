#include "lightpaint/core/mesh_validation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"

namespace lightpaint {
namespace {

Mesh unwelded(const Mesh& m) {  // every triangle with its own three vertices, as STL stores them
  Mesh out;
  for (const Triangle& t : m.triangles) {
    const std::uint32_t base = static_cast<std::uint32_t>(out.positions.size());
    for (std::uint32_t v : t) out.positions.push_back(m.positions[v]);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

TEST(MeshValidation, box_is_closed_single_component_with_exact_area_and_volume) {
  const MeshReport r = validate(shapes::box(Vec3d(0, 0, 0), Vec3d(1, 2, 3)));
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.triangles, 12u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
  EXPECT_EQ(r.degenerate_triangles, 0u);
  EXPECT_NEAR(r.surface_area, 2 * (2 + 3 + 6), 1e-12);
  EXPECT_NEAR(r.volume, 6.0, 1e-12);  // positive: outward orientation
  EXPECT_EQ(r.bbox.max, Vec3d(1, 2, 3));
}

TEST(MeshValidation, duplicated_vertices_are_welded_by_position) {
  const MeshReport r = validate(unwelded(shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1))));
  EXPECT_EQ(r.vertices, 36u);
  EXPECT_EQ(r.unique_vertices, 8u);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.components, 1u);
}

TEST(MeshValidation, open_cylinder_has_two_rims_of_boundary_edges) {
  const MeshReport r = validate(shapes::open_cylinder(1.0, 2.0, 24, 3));
  EXPECT_FALSE(r.closed());
  EXPECT_EQ(r.boundary_edges, 48u);
}

TEST(MeshValidation, counts_components) {
  Mesh a = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  const Mesh b = shapes::uv_sphere(1.0, 8, 12, Vec3d(5, 0, 0));
  const std::uint32_t base = static_cast<std::uint32_t>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (Triangle t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  EXPECT_EQ(validate(a).components, 2u);
}

TEST(MeshValidation, counts_duplicate_and_degenerate_triangles) {
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  m.triangles.push_back(m.triangles[0]);  // duplicate
  m.triangles.push_back({0, 0, 1});       // repeated vertex
  m.positions.push_back(Vec3d(0.5, 0, 0));
  m.triangles.push_back({0, 1, 8});  // zero area: three collinear points
  const MeshReport r = validate(m);
  EXPECT_EQ(r.duplicate_triangles, 1u);
  EXPECT_EQ(r.degenerate_triangles, 2u);
}

TEST(MeshValidation, counts_non_manifold_edges) {
  // Three triangles sharing the edge (0, 1).
  Mesh m;
  m.positions = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, -1, 0), Vec3d(0, 0, 1)};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshReport r = validate(m);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_FALSE(r.closed());
}

TEST(MeshValidation, counts_flipped_triangles) {
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  EXPECT_EQ(validate(m).inconsistent_edges, 3u);
}

TEST(CheckMesh, rejects_no_triangles) {
  Mesh m;
  m.positions = {Vec3d(0, 0, 0)};
  EXPECT_THROW(check_mesh(m, "m"), InputError);
}

TEST(CheckMesh, rejects_index_out_of_range) {
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  m.triangles.push_back({0, 1, 8});
  EXPECT_THROW(check_mesh(m, "m"), InputError);
}

TEST(CheckMesh, rejects_non_finite_coordinates) {
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  m.positions[3].y() = std::nan("");
  EXPECT_THROW(check_mesh(m, "m"), InputError);
  m.positions[3].y() = INFINITY;
  EXPECT_THROW(check_mesh(m, "m"), InputError);
}

TEST(CheckMesh, rejects_uvs_not_one_per_corner) {
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  m.corner_uvs.resize(5);
  EXPECT_THROW(check_mesh(m, "m"), InputError);
}

}  // namespace
}  // namespace lightpaint
