#include "lightpaint/core/subdivide.hpp"

#include <gtest/gtest.h>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/core/shapes.hpp"

namespace lightpaint {
namespace {

TEST(LoopSubdivide, quadruples_triangles_and_stays_closed) {
  const Mesh torus = shapes::torus(2.0, 0.5, 24, 12);
  const Mesh sub = loop_subdivide(torus);
  EXPECT_EQ(sub.triangles.size(), 4 * torus.triangles.size());
  // V' = V + E, and E = 3F/2 on a closed mesh.
  EXPECT_EQ(sub.positions.size(), torus.positions.size() + 3 * torus.triangles.size() / 2);
  const MeshReport r = validate(sub);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
}

TEST(LoopSubdivide, converges_toward_the_sphere_it_approximates) {
  // Loop subdivision shrinks a coarse polyhedron; every new vertex stays inside its hull.
  const Mesh sphere = loop_subdivide(shapes::uv_sphere(1.0, 12, 24));
  for (const Vec3d& p : sphere.positions) EXPECT_LE(p.norm(), 1.0 + 1e-12);
  EXPECT_GT(validate(sphere).volume, 0.9 * 4.18879);
}

TEST(LoopSubdivide, keeps_open_rims_on_their_planes) {
  const Mesh tube = loop_subdivide(shapes::open_cylinder(1.0, 1.0, 16, 2));
  const MeshReport r = validate(tube);
  EXPECT_EQ(r.boundary_edges, 64u);  // each rim edge split in two
  for (const Vec3d& p : tube.positions) {
    EXPECT_GE(p.z(), -1e-12);
    EXPECT_LE(p.z(), 1 + 1e-12);
  }
}

TEST(LoopSubdivide, splits_corner_uvs_linearly) {
  const Mesh quad = loop_subdivide(shapes::textured_quad());
  ASSERT_EQ(quad.corner_uvs.size(), 3 * quad.triangles.size());
  // The first child of the first triangle (0,0)-(1,0)-(1,1) has corners at its corner and the
  // two adjacent edge midpoints.
  EXPECT_EQ(quad.corner_uvs[0], Vec2f(0, 0));
  EXPECT_EQ(quad.corner_uvs[1], Vec2f(0.5f, 0));
  EXPECT_EQ(quad.corner_uvs[2], Vec2f(0.5f, 0.5f));
}

TEST(LoopSubdivide, rejects_non_manifold_meshes) {
  Mesh m;
  m.positions = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, -1, 0), Vec3d(0, 0, 1)};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  EXPECT_THROW(loop_subdivide(m), InputError);
}

}  // namespace
}  // namespace lightpaint
