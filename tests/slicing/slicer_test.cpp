#include "lightpaint/slicing/slicer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/random.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/slicing/octree.hpp"
#include "lightpaint/slicing/slice_mesh.hpp"

namespace lightpaint {
namespace {

using std::numbers::pi;

const SliceMethod kMethods[] = {SliceMethod::traversal, SliceMethod::octree, SliceMethod::bvh};

Contour cut(const Mesh& m, const Vec3d& n, double d, SliceMethod method = SliceMethod::bvh) {
  Slicer slicer(m, SlicerOptions{method});
  return slicer.slice(Plane::from_normal_offset(n, d));
}

double signed_area_xy(const Polyline& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const Vec3d& u = p.points[i];
    const Vec3d& v = p.points[(i + 1) % p.points.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

TEST(Slicer, sphere_gives_one_closed_loop_on_the_plane_inscribed_in_the_circle) {
  const double r = 2.0, z = 0.7;
  const Mesh sphere = shapes::uv_sphere(r, 40, 80);
  for (SliceMethod m : kMethods) {
    const Contour c = cut(sphere, Vec3d(0, 0, 1), z, m);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(c.polylines[0].closed);
    const double circle = 2 * pi * std::sqrt(r * r - z * z);
    // A polygon cut from an inscribed polyhedron: a little shorter than the circle.
    EXPECT_LT(c.length(), circle);
    EXPECT_GT(c.length(), 0.995 * circle);
    for (const Vec3d& p : c.points) {
      EXPECT_NEAR(p.z(), z, 1e-12);
      EXPECT_LE(p.norm(), r + 1e-12);
    }
  }
}

TEST(Slicer, loops_run_counter_clockwise_seen_from_the_positive_side) {
  const Contour up = cut(shapes::uv_sphere(1.0, 16, 32), Vec3d(0, 0, 1), 0.3);
  EXPECT_GT(signed_area_xy(up.polyline(0)), 0);
  const Contour down = cut(shapes::uv_sphere(1.0, 16, 32), Vec3d(0, 0, -1), -0.3);
  EXPECT_LT(signed_area_xy(down.polyline(0)), 0);  // seen from below: clockwise from above
}

TEST(Slicer, torus_gives_one_or_two_loops_depending_on_the_plane) {
  const double R = 3.0, rr = 1.0;
  const Mesh torus = shapes::torus(R, rr, 96, 48);
  // Horizontal plane through the tube: inner and outer circles.
  Contour c = cut(torus, Vec3d(0, 0, 1), 0.5);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.closed_count(), 2u);
  // Vertical plane through the axis: the tube's two cross-sections, circles of radius rr.
  c = cut(torus, Vec3d(1, 0, 0), 1e-3);
  ASSERT_EQ(c.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(c.polyline(i).length(), 2 * pi * rr, 0.02);
  // Spiric sections: two loops while the plane passes inside the hole, one beyond it.
  EXPECT_EQ(cut(torus, Vec3d(0, 1, 0), 0.5 * (R - rr)).size(), 2u);
  EXPECT_EQ(cut(torus, Vec3d(0, 1, 0), R).size(), 1u);
  // Past the torus: nothing.
  EXPECT_EQ(cut(torus, Vec3d(0, 0, 1), 1.5).size(), 0u);
}

TEST(Slicer, torus_plane_through_a_ring_of_vertices_still_gives_closed_loops) {
  // tube_segments even: the rings at v = 0 and v = pi lie exactly in z = 0.
  const Mesh torus = shapes::torus(3.0, 1.0, 64, 32);
  const Contour c = cut(torus, Vec3d(0, 0, 1), 0.0);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.closed_count(), 2u);
  // The loops are the rings themselves: polygons inscribed in circles of radius 2 and 4.
  const double n = 64;
  EXPECT_NEAR(c.length(), 2 * n * std::sin(pi / n) * (2.0 + 4.0), 1e-9);
}

TEST(Slicer, cube_mid_plane_is_a_square) {
  const Mesh cube = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  for (SliceMethod m : kMethods) {
    const Contour c = cut(cube, Vec3d(0, 0, 1), 0.5, m);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(c.polylines[0].closed);
    EXPECT_NEAR(c.length(), 4.0, 1e-12);
  }
}

TEST(Slicer, cube_plane_through_three_vertices_is_a_triangle) {
  const Contour c = cut(shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1)), Vec3d(1, 1, 1), 1.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c.polylines[0].closed);
  // The three corners and, between them, the points where the face diagonals cross the plane;
  // the zero-length pieces at the corners are dropped.
  EXPECT_EQ(c.polyline(0).points.size(), 6u);
  EXPECT_NEAR(c.length(), 3 * std::sqrt(2.0), 1e-12);
}

TEST(Slicer, cube_diagonal_plane_is_a_regular_hexagon) {
  const Contour c = cut(shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1)), Vec3d(1, 1, 1), 1.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c.polylines[0].closed);
  EXPECT_NEAR(c.length(), 3 * std::sqrt(2.0), 1e-12);
}

TEST(Slicer, plane_along_a_face_counts_the_face_on_its_positive_side) {
  // A vertex on the plane counts as on its positive side: the plane z = 1 cuts the cube just
  // below its top face (the face's outline), the plane z = 0 just below the bottom (nothing).
  const Mesh cube = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  const Contour top = cut(cube, Vec3d(0, 0, 1), 1.0);
  ASSERT_EQ(top.size(), 1u);
  EXPECT_TRUE(top.polylines[0].closed);
  EXPECT_NEAR(top.length(), 4.0, 1e-12);
  EXPECT_EQ(top.polyline(0).points.size(), 4u);
  EXPECT_EQ(cut(cube, Vec3d(0, 0, 1), 0.0).size(), 0u);
  // The same plane with the normal reversed sees the other side.
  EXPECT_EQ(cut(cube, Vec3d(0, 0, -1), -1.0).size(), 0u);
  EXPECT_EQ(cut(cube, Vec3d(0, 0, -1), 0.0).size(), 1u);
}

TEST(Slicer, open_cylinder_cut_lengthwise_gives_two_open_chains) {
  const Mesh tube = shapes::open_cylinder(1.0, 3.0, 33, 5);  // odd: no vertex on x = 0
  const Contour c = cut(tube, Vec3d(1, 0, 0), 0.0);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.closed_count(), 0u);
  for (std::size_t i = 0; i < 2; ++i) {
    const Polyline p = c.polyline(i);
    EXPECT_NEAR(p.length(), 3.0, 1e-12);
    EXPECT_NEAR(std::abs(p.points.front().z() - p.points.back().z()), 3.0, 1e-12);
  }
  const Contour ring = cut(tube, Vec3d(0, 0, 1), 1.3);
  ASSERT_EQ(ring.size(), 1u);
  EXPECT_TRUE(ring.polylines[0].closed);
}

TEST(Slicer, closed_manifold_meshes_always_give_closed_loops_on_the_plane) {
  const Mesh meshes[] = {shapes::uv_sphere(1.0, 12, 24), shapes::torus(2.0, 0.7, 40, 20),
                         shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1))};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (const Mesh& mesh : meshes) {
    Slicer slicer(mesh);
    Contour c;
    for (int i = 0; i < 300; ++i) {
      const Vec3d n = random_vec3(g, rng).normalized();
      // Offsets near vertices too: a quarter of the planes pass exactly through one.
      const Vec3d& v = mesh.positions[rng() % mesh.positions.size()];
      const double d = i % 4 == 0 ? n.dot(v) : n.dot(v) + 0.1 * g(rng);
      slicer.slice(Plane{n, d}, c);
      EXPECT_EQ(c.closed_count(), c.size()) << "plane " << i;
      for (const Vec3d& p : c.points) EXPECT_NEAR(n.dot(p), d, 1e-12);
    }
  }
}

TEST(Slicer, duplicated_vertices_are_welded) {
  const Mesh cube = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  Mesh soup;  // each triangle with its own vertices
  for (const Triangle& t : cube.triangles) {
    const std::uint32_t b = static_cast<std::uint32_t>(soup.positions.size());
    for (std::uint32_t v : t) soup.positions.push_back(cube.positions[v]);
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  const Contour c = cut(soup, Vec3d(0.2, 0.3, 1), 0.6);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c.polylines[0].closed);
  EXPECT_EQ(c.points, cut(cube, Vec3d(0.2, 0.3, 1), 0.6).points);
}

TEST(Slicer, duplicate_and_degenerate_triangles_change_nothing) {
  Mesh cube = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  const Contour clean = cut(cube, Vec3d(0, 0, 1), 0.5);
  cube.triangles.push_back(cube.triangles[2]);  // duplicate
  cube.triangles.push_back({2, 0, 3});          // duplicate, other corner order
  cube.triangles.push_back({0, 0, 4});          // repeated vertex
  Slicer slicer(cube);
  EXPECT_EQ(slicer.dropped_triangles(), 3u);
  const Contour c = slicer.slice(Plane{Vec3d(0, 0, 1), 0.5});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c.polylines[0].closed);
  EXPECT_NEAR(c.length(), clean.length(), 1e-15);
}

TEST(Slicer, edge_lying_in_the_plane_is_handled) {
  // The plane x + y = 1 holds two whole vertical edges of the cube, at (1,0,*) and (0,1,*).
  const Contour c = cut(shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1)), Vec3d(1, 1, 0), 1.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c.polylines[0].closed);
  EXPECT_NEAR(c.length(), 2 + 2 * std::sqrt(2.0), 1e-12);  // the diagonal rectangle
}

TEST(Slicer, non_manifold_edge_still_gives_closed_loops) {
  // Two cubes sharing one edge: four triangles on it.
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  const Mesh b = shapes::box(Vec3d(1, 1, 0), Vec3d(2, 2, 1));
  const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
  for (Triangle t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  for (SliceMethod method : kMethods) {
    const Contour c = cut(m, Vec3d(0, 0, 1), 0.5, method);
    EXPECT_EQ(c.closed_count(), c.size());
    EXPECT_NEAR(c.length(), 8.0, 1e-12);
  }
}

TEST(Slicer, a_face_turned_inside_out_still_gives_one_closed_loop) {
  // Both triangles of the cube's x = 1 face in reversed corner order: their edges run the same
  // way as their neighbours', so the ends on them meet start to start and end to end.
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  int flipped = 0;
  for (Triangle& t : m.triangles) {
    if (m.positions[t[0]].x() == 1 && m.positions[t[1]].x() == 1 && m.positions[t[2]].x() == 1) {
      std::swap(t[1], t[2]);
      ++flipped;
    }
  }
  ASSERT_EQ(flipped, 2);
  for (SliceMethod method : kMethods) {
    const Contour c = cut(m, Vec3d(0, 0, 1), 0.5, method);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(c.polylines[0].closed);
    EXPECT_NEAR(c.length(), 4.0, 1e-12);
  }
}

TEST(SliceMesh, neighbours_pair_each_edge_of_two_triangles_and_mark_the_others) {
  // A cube: every edge has two triangles, each pair naming the other edge back.
  const SliceMesh cube(shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1)));
  ASSERT_EQ(cube.neighbours.size(), 3 * cube.triangles.size());
  for (std::uint32_t t = 0; t < cube.triangles.size(); ++t) {
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t h = cube.neighbours[3 * t + k];
      ASSERT_LT(h, SliceMesh::kShared);
      EXPECT_NE(h >> 2, t);
      EXPECT_EQ(cube.neighbours[3 * (h >> 2) + (h & 3)], 4 * t + k);
      // The same two vertices.
      const Triangle& a = cube.triangles[t];
      const Triangle& b = cube.triangles[h >> 2];
      const std::uint32_t k2 = h & 3;
      EXPECT_EQ(std::minmax(a[k], a[(k + 1) % 3]), std::minmax(b[k2], b[(k2 + 1) % 3]));
    }
  }
  // One triangle: three boundary edges. Three triangles on one edge: it is shared.
  Mesh fan;
  fan.positions = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, -1, 0), Vec3d(0, 0, 1)};
  fan.triangles = {{0, 1, 2}};
  const SliceMesh one(fan);
  for (std::uint32_t h : one.neighbours) EXPECT_EQ(h, SliceMesh::kBoundary);
  fan.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const SliceMesh three(fan);
  int shared = 0;
  for (std::uint32_t h : three.neighbours) shared += h == SliceMesh::kShared;
  EXPECT_EQ(shared, 3);
  for (std::uint32_t h : three.neighbours)
    EXPECT_TRUE(h == SliceMesh::kShared || h == SliceMesh::kBoundary);
}

TEST(Slicer, reusing_a_contour_gives_the_same_result_as_a_fresh_one) {
  const Mesh torus = shapes::torus(2.0, 0.5, 48, 24);
  Slicer slicer(torus);
  Contour reused;
  for (double d = -0.45; d < 0.45; d += 0.05) {
    slicer.slice(Plane{Vec3d(0, 0.3, 1).normalized(), d}, reused);
    const Contour fresh = Slicer(torus).slice(Plane{Vec3d(0, 0.3, 1).normalized(), d});
    EXPECT_EQ(reused.points, fresh.points);
    EXPECT_EQ(reused.polylines.size(), fresh.polylines.size());
  }
}

TEST(Slicer, one_off_slice_matches_the_slicer) {
  const Mesh s = shapes::uv_sphere(1.0, 10, 20);
  EXPECT_EQ(slice(s, Plane{Vec3d(0, 0, 1), 0.2}).points,
            Slicer(s).slice(Plane{Vec3d(0, 0, 1), 0.2}).points);
}

TEST(Slicer, rejects_bad_options) {
  const Mesh s = shapes::uv_sphere(1.0, 10, 20);
  EXPECT_THROW(Slicer(s, SlicerOptions{SliceMethod::octree, 9}), InputError);
  EXPECT_THROW(Slicer(s, SlicerOptions{SliceMethod::octree, -2}), InputError);
  SlicerOptions bad_leaf;
  bad_leaf.bvh_leaf_size = 0;
  EXPECT_THROW(Slicer(s, bad_leaf), InputError);
  EXPECT_THROW(parse_slice_method("fast"), InputError);
  EXPECT_EQ(parse_slice_method("octree"), SliceMethod::octree);
}

TEST(Slicer, rejects_invalid_meshes) {
  Mesh m;
  EXPECT_THROW(Slicer{m}, InputError);
}

TEST(OctreeLevel, follows_the_measured_level_study) {
  EXPECT_EQ(octree_level_for(5660), 4);
  EXPECT_EQ(octree_level_for(51996), 5);
  EXPECT_EQ(octree_level_for(831936), 6);
  EXPECT_EQ(octree_level_for(3327744), 7);
}

}  // namespace
}  // namespace lightpaint

namespace lightpaint {
namespace {

// The plane z = 0.5 through the unit cube: one closed square, drawn as one polygon of its corners
// in the plane's coordinates, in a picture 5 % larger than the square.
TEST(ContourSvg, a_square_cut_is_one_polygon_in_a_picture_with_its_margin) {
  const Mesh cube = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  const Plane plane = Plane::from_normal_offset(Vec3d::UnitZ(), 0.5);
  Slicer slicer(cube);
  Contour c;
  slicer.slice(plane, c);
  const std::string svg = contour_svg(c, plane);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  std::size_t polygons = 0;
  for (std::size_t at = svg.find("<polygon"); at != std::string::npos;
       at = svg.find("<polygon", at + 1))
    ++polygons;
  EXPECT_EQ(polygons, 1u);
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find(" 1.1 1.1\""), std::string::npos) << svg;  // viewBox: 1 + 2 x 5 %
  EXPECT_NE(svg.find("height=\"800\""), std::string::npos);     // a square picture
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  // Nothing cut: still a picture, empty.
  slicer.slice(Plane::from_normal_offset(Vec3d::UnitZ(), 5), c);
  EXPECT_EQ(contour_svg(c, plane).find("<polygon"), std::string::npos);
}

}  // namespace
}  // namespace lightpaint
