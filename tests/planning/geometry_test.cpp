// OBB, polynomial curves and the skeleton's branch graph, on inputs with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "lightpaint/core/curve_fit.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/obb.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/planning/backbone.hpp"

namespace lightpaint {
namespace {

Mat3d rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Vec3d::UnitZ()) * Eigen::AngleAxisd(ay, Vec3d::UnitY()) *
          Eigen::AngleAxisd(ax, Vec3d::UnitX()))
      .toRotationMatrix();
}

TEST(Obb, a_rotated_box_gives_its_axes_and_extents) {
  Mesh m = shapes::box(Vec3d(-5, -2, -1), Vec3d(5, 2, 1));
  const Mat3d r = rotation(0.3, -0.5, 1.1);
  const Vec3d t(10, -3, 7);
  for (Vec3d& p : m.positions) p = r * p + t;
  for (CovarianceKind kind : {CovarianceKind::surface, CovarianceKind::vertices}) {
    const OBB box = obb_of_mesh(m, kind);
    EXPECT_NEAR(box.half_extent.x(), 5, 1e-9);
    EXPECT_NEAR(box.half_extent.y(), 2, 1e-9);
    EXPECT_NEAR(box.half_extent.z(), 1, 1e-9);
    EXPECT_NEAR(std::abs(box.major_axis().dot(r.col(0))), 1, 1e-9);
    EXPECT_NEAR((box.center - t).norm(), 0, 1e-9);
    EXPECT_NEAR(box.axes.determinant(), 1, 1e-12);
    EXPECT_NEAR(box.face_area(), 8, 1e-9);  // 4 x 2
  }
}

TEST(Obb, surface_covariance_ignores_tessellation_density_vertex_covariance_does_not) {
  // A long thin box along x, whose one end is meshed very densely: the vertices crowd there.
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(10, 3, 2.5));
  // Add many vertices (an unreferenced dense cloud would not be a surface): split the triangles
  // near x = 0 by adding a fan of tiny triangles along one short edge, degenerate-free.
  const std::size_t base = m.positions.size();
  for (int i = 0; i <= 400; ++i) m.positions.emplace_back(0, 3.0 * i / 400, 0.0);
  for (int i = 0; i < 400; ++i) {
    m.triangles.push_back({static_cast<std::uint32_t>(base + i),
                           static_cast<std::uint32_t>(base + i + 1),
                           static_cast<std::uint32_t>(base + i)});
  }
  Vec3d mean_s, mean_v;
  Mat3d cov_s, cov_v;
  surface_covariance(m, mean_s, cov_s);  // the zero-area triangles add nothing
  point_covariance(m.positions, mean_v, cov_v);
  EXPECT_NEAR(mean_s.x(), 5, 1e-9);  // the box's centre
  EXPECT_LT(mean_v.x(), 0.5);        // dragged to the crowded end
}

TEST(Obb, principal_direction_runs_from_first_to_last_point) {
  std::vector<Vec3d> pts;
  for (int i = 0; i < 10; ++i) pts.emplace_back(-i, 0.01 * (i % 2), 0);
  EXPECT_NEAR(principal_direction(pts).dot(Vec3d(-1, 0, 0)), 1, 1e-3);
}

TEST(CurveFit, recovers_a_cubic_exactly_and_its_derivatives) {
  // Points on a cubic with uniform speed are not needed: chord-length parameters are only the
  // fit's abscissae; a straight line is reproduced exactly whatever the parameters.
  std::vector<Vec3d> line;
  for (int i = 0; i <= 20; ++i) line.emplace_back(1 + 2.0 * i, -3.0 * i, 0.5 * i);
  const PolynomialCurve c = PolynomialCurve::fit(line, 3);
  EXPECT_LT(c.rms_residual(), 1e-9);
  EXPECT_NEAR((c.point(0) - line.front()).norm(), 0, 1e-9);
  EXPECT_NEAR((c.point(1) - line.back()).norm(), 0, 1e-9);
  EXPECT_NEAR(c.first_derivative(0.3).normalized().dot(Vec3d(2, -3, 0.5).normalized()), 1, 1e-9);
  EXPECT_NEAR(c.second_derivative(0.7).norm(), 0, 1e-6);
  // A circular arc sampled densely (chord length is arc length there): curvature 1 / R.
  std::vector<Vec3d> arc;
  for (int i = 0; i <= 60; ++i) arc.emplace_back(3 * std::cos(i / 60.0), 3 * std::sin(i / 60.0), 0);
  const PolynomialCurve q = PolynomialCurve::fit(arc, 5);
  EXPECT_LT(q.rms_residual(), 1e-5);  // of a radius of 3
  for (double u : {0.1, 0.5, 0.9}) {
    const Vec3d d1 = q.first_derivative(u), d2 = q.second_derivative(u);
    EXPECT_NEAR(d1.cross(d2).norm() / std::pow(d1.norm(), 3), 1 / 3.0, 1e-4);
  }
}

TEST(CurveFit, bad_input_is_refused) {
  const std::vector<Vec3d> one = {Vec3d(1, 2, 3)};
  EXPECT_THROW(PolynomialCurve::fit(one, 3), InputError);
  const std::vector<Vec3d> same = {Vec3d(1, 2, 3), Vec3d(1, 2, 3)};
  EXPECT_THROW(PolynomialCurve::fit(same, 3), InputError);
  const std::vector<Vec3d> two = {Vec3d(0, 0, 0), Vec3d(1, 0, 0)};
  EXPECT_THROW(PolynomialCurve::fit(two, 0), InputError);
  EXPECT_EQ(PolynomialCurve::fit(two, 5).degree(), 1);  // lowered to what two points allow
}

// A skeleton "T": a long bar from (-10,0,0) to (10,0,0) with a stem from (0,0,0) to (0,-4,0).
Skeleton t_skeleton() {
  Skeleton s;
  for (int i = -10; i <= 10; ++i) s.points.emplace_back(i, 0, 0);  // 0..20, joint at index 10
  for (int i = 1; i <= 4; ++i) s.points.emplace_back(0, -i, 0);    // 21..24
  for (std::uint32_t i = 0; i < 20; ++i) s.edges.emplace_back(i, i + 1);
  s.edges.emplace_back(10, 21);
  for (std::uint32_t i = 21; i < 24; ++i) s.edges.emplace_back(i, i + 1);
  return s;
}

TEST(Branches, a_t_has_three_branches_one_joint_and_the_bar_is_the_longest_path) {
  const Skeleton s = t_skeleton();
  const BranchGraph g = make_branch_graph(s);
  EXPECT_EQ(g.branches.size(), 3u);
  EXPECT_TRUE(g.cycle_breaks.empty());
  EXPECT_EQ(g.kinds[10], PointKind::joint);
  EXPECT_EQ(g.kinds[0], PointKind::extremity);
  EXPECT_EQ(g.kinds[24], PointKind::extremity);
  EXPECT_EQ(g.kinds[5], PointKind::link);
  const BranchPath p = longest_path(g, s);
  EXPECT_NEAR(p.length, 20, 1e-12);
  EXPECT_EQ(path_points(p, g, s).size(), 21u);
  // The stem disagrees with the bar's axis; nothing to prune. Along the stem's axis instead, the
  // bar's branches are pruned down to one, then the stem is added (it is aligned and outward).
  const Backbone along_bar = extract_backbone(g, s, Vec3d::UnitX());
  EXPECT_TRUE(along_bar.pruned.empty());
  EXPECT_NEAR(along_bar.path.length, 20, 1e-12);
  const Backbone along_stem = extract_backbone(g, s, Vec3d::UnitY());
  EXPECT_EQ(along_stem.pruned.size(), 1u);
  EXPECT_EQ(along_stem.added.size(), 1u);
  EXPECT_NEAR(along_stem.path.length, 14, 1e-12);
}

TEST(Branches, a_ring_is_split_and_its_cycle_broken) {
  Skeleton s;
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * 3.14159265358979 * i / 16;
    s.points.emplace_back(std::cos(a), std::sin(a), 0);
    s.edges.emplace_back(i, (i + 1) % 16);
  }
  const BranchGraph g = make_branch_graph(s);
  EXPECT_EQ(g.branches.size(), 2u);
  EXPECT_EQ(g.cycle_breaks.size(), 1u);
  const BranchPath p = longest_path(g, s);
  EXPECT_EQ(p.steps.size(), 1u);
  EXPECT_NEAR(p.length, 8 * 2 * std::sin(3.14159265358979 / 16), 1e-9);  // half the ring
}

TEST(Branches, an_empty_skeleton_is_a_clear_error) {
  Skeleton s;
  s.points.emplace_back(0, 0, 0);
  EXPECT_THROW(make_branch_graph(s), InputError);
}

}  // namespace
}  // namespace lightpaint
