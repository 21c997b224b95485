// Each stage of plan_sweep (src/planning/plan_stages.hpp) on inputs whose answer is known.
#include <gtest/gtest.h>

#include <cmath>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "planning/plan_stages.hpp"

namespace lightpaint::plan_stages {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A placed model with its slicers, as plan_sweep sets them up (the model is its own proxy).
struct Scene {
  PlanOptions o;
  Mesh mesh;
  Slicer slicer;
  Slicer proxy;
  Contour scratch;
  SweepInputs in;
  explicit Scene(Mesh m, PlanOptions options = {})
      : o(options), mesh(std::move(m)), slicer(mesh), proxy(mesh) {
    in.options = &o;
    in.mesh = &mesh;
    in.model_slicer = &slicer;
    in.proxy_slicer = &proxy;
    in.hull_points = mesh.positions;
    in.report = [](const std::string&, double) {};
    in.scratch = &scratch;
  }
};

PolynomialCurve line_along_x(double from, double to) {
  const std::vector<Vec3d> ends = {Vec3d(from, 0, 0), Vec3d(to, 0, 0)};
  return PolynomialCurve::fit(ends, 1);
}

TEST(PlanStages, every_option_no_plan_can_be_made_with_is_refused) {
  const auto refused = [](auto change) {
    PlanOptions o;
    change(o);
    EXPECT_THROW(check_plan_options(o), InputError);
  };
  EXPECT_NO_THROW(check_plan_options(PlanOptions{}));
  refused([](PlanOptions& o) { o.size_m = 0; });
  refused([](PlanOptions& o) { o.size_m = 20; });
  refused([](PlanOptions& o) { o.fps = 0; });
  refused([](PlanOptions& o) { o.speed_m_s = 0; });
  refused([](PlanOptions& o) { o.exposure_s = std::nan(""); });
  refused([](PlanOptions& o) { o.exposure_s = -1; });
  refused([](PlanOptions& o) { o.display.width_m = 0; });
  refused([](PlanOptions& o) { o.degree = 0; });
  refused([](PlanOptions& o) { o.heading_rad = INFINITY; });
  refused([](PlanOptions& o) { o.model_up = Vec3d::Zero(); });
  refused([](PlanOptions& o) { o.refine_stations = 4; });
}

TEST(PlanStages, the_model_is_scaled_to_its_size_stood_up_and_centred_where_asked) {
  // A 4 x 1 x 2 box whose up axis is y: scaled to 0.2 m long, y to the base's z, centre placed.
  PlanOptions o;
  o.size_m = 0.2;
  o.model_up = Vec3d::UnitY();
  o.model_position_m = Vec3d(0.5, 0.1, 0.3);
  Plan plan;
  const Mesh placed = place_model(shapes::box(Vec3d(0, 0, 0), Vec3d(4, 1, 2)), o, plan);
  EXPECT_NEAR(plan.scale, 0.05, 1e-12);
  EXPECT_NEAR(2 * plan.obb.half_extent.x(), 0.2, 1e-9);
  EXPECT_TRUE((plan.T_base_model.linear() * Vec3d::UnitY()).isApprox(Vec3d::UnitZ(), 1e-12));
  EXPECT_TRUE((plan.T_base_model * plan.obb.center).isApprox(o.model_position_m, 1e-12));
  EXPECT_NEAR(placed.positions[0].norm() + placed.positions[7].norm(),
              0.05 * (Vec3d(4, 1, 2).norm()), 1e-12);
  EXPECT_THROW(place_model(shapes::box(Vec3d(1, 1, 1), Vec3d(1, 1, 1)), o, plan), InputError);
}

TEST(PlanStages, a_bent_tube_is_followed_and_a_ball_is_swept_straight) {
  PlanOptions o;
  o.proxy.max_triangles = 2500;
  const Report quiet = [](const std::string&, double) {};
  // A tube along a quarter circle: the backbone follows it, end to end.
  std::vector<Vec3d> arc;
  for (int i = 0; i <= 30; ++i)
    arc.emplace_back(0.1 * std::cos(0.5 * kPi * i / 30), 0.1 * std::sin(0.5 * kPi * i / 30), 0);
  Plan tube;
  const Mesh bent = place_model(shapes::tube(arc, 0.01, 24), o, tube);
  const std::vector<Vec3d> followed = skeleton_and_backbone(bent, o, tube, quiet);
  ASSERT_GE(followed.size(), 5u);
  double length = 0;
  for (std::size_t i = 1; i < followed.size(); ++i)
    length += (followed[i] - followed[i - 1]).norm();
  // The arc scaled to 0.2 m across its ends is 0.2 * (pi/2) / sqrt(2) long; the skeleton stops
  // short of the caps by about the radius at each end.
  EXPECT_GT(length, 0.75 * 0.2 * (kPi / 2) / std::sqrt(2.0));
  // A ball's skeleton is a point: the sweep goes straight along the OBB's major axis.
  Plan ball;
  const Mesh round = place_model(shapes::uv_sphere(1, 24, 48), o, ball);
  const std::vector<Vec3d> straight = skeleton_and_backbone(round, o, ball, quiet);
  ASSERT_EQ(straight.size(), 2u);
  EXPECT_NEAR((straight[1] - straight[0]).norm(), 0.2, 1e-6);
  EXPECT_NE(ball.notes.back().find("straight sweep"), std::string::npos);
}

TEST(PlanStages, a_straight_sweep_through_a_cylinder_has_the_frames_the_exposure_asks) {
  // A cylinder of radius 20 mm along x from -50 to 50 mm, swept straight along its axis for 2 s
  // at 60 fps: 120 lit stations over its 100 mm, no turn, no fold, a square display of 40 mm.
  std::vector<Vec3d> axis = {Vec3d(-0.05, 0, 0), Vec3d(0.05, 0, 0)};
  PlanOptions o;
  o.exposure_s = 2;
  Scene s(shapes::tube(axis, 0.02, 64), o);
  const Sweep sw = evaluate_curve(s.in, line_along_x(-0.08, 0.08), 0);
  EXPECT_TRUE(sw.valid);
  EXPECT_EQ(sw.lit_count, 120u);
  EXPECT_NEAR(sw.speed, 0.1 / 2, 0.002);
  EXPECT_NEAR(sw.step * 60, sw.speed, 1e-12);
  EXPECT_NEAR(sw.lit_length, 0.1, 0.003);
  EXPECT_LE(sw.empty_lit, 2u);
  EXPECT_NEAR(sw.turn_accel, 0, 1e-9);
  EXPECT_NEAR(std::sqrt(sw.area), 0.04, 0.0005);
  // Every station's frame is orthonormal with its normal along the path.
  for (std::size_t k = 0; k < sw.s.size(); ++k) {
    EXPECT_NEAR(sw.tangent[k].x(), 1, 1e-12);
    EXPECT_NEAR(sw.x_axis[k].dot(sw.tangent[k]), 0, 1e-12);
    EXPECT_NEAR(sw.y_axis[k].norm(), 1, 1e-12);
  }
  // Every vertex but the caps' centres is passed once.
  std::size_t passed = 0;
  for (int c : sw.crossings) passed += c == 1 ? 1 : 0;
  EXPECT_GE(passed, s.mesh.positions.size() - 2);
  // A given speed instead: the spacing is a frame's travel.
  PlanOptions by_speed;
  by_speed.speed_m_s = 0.03;
  Scene t(shapes::tube(axis, 0.02, 64), by_speed);
  EXPECT_NEAR(evaluate_curve(t.in, line_along_x(-0.08, 0.08), 0).step, 0.03 / 60, 1e-15);
}

TEST(PlanStages, a_curve_tighter_than_the_content_folds) {
  // A ball of radius 30 mm swept along a circle of radius 10 mm through its centre: the planes
  // cross inside the light.
  PlanOptions o;
  Scene s(shapes::uv_sphere(0.03, 24, 48), o);
  std::vector<Vec3d> circle;
  for (int i = 0; i <= 6; ++i)
    circle.emplace_back(0.01 * std::sin(kPi * (i / 6.0 - 0.5)),
                        0.01 - 0.01 * std::cos(kPi * (i / 6.0 - 0.5)), 0);
  const Sweep tight = evaluate_curve(s.in, PolynomialCurve::fit(circle, 4), kCoarseStations);
  EXPECT_FALSE(tight.valid);
  EXPECT_LT(tight.margin, 0);
}

TEST(PlanStages, the_candidates_of_a_bent_tube_follow_its_bend) {
  std::vector<Vec3d> arc;
  for (int i = 0; i <= 30; ++i)
    arc.emplace_back(0.1 * std::cos(0.6 * kPi * i / 30), 0.1 * std::sin(0.6 * kPi * i / 30), 0);
  PlanOptions o;
  o.proxy.max_triangles = 2500;
  Plan plan;
  const Mesh mesh = place_model(shapes::tube(arc, 0.012, 24), o, plan);
  const std::vector<Vec3d> backbone =
      skeleton_and_backbone(mesh, o, plan, [](const std::string&, double) {});
  Scene s(mesh, o);
  s.in.obb_axes = plan.obb.axes;
  const Candidates c = candidate_paths(s.in, plan, backbone);
  EXPECT_EQ(c.tried, 4);  // the backbone at degrees 1-3 and the straight sweep
  ASSERT_TRUE(c.best.valid);
  EXPECT_GT(c.best.degree, 1);
  double straight_area = 0;
  for (std::size_t i = 0; i < c.ranked.size(); ++i)
    if (c.ranked[i].first.rfind("straight", 0) == 0)
      straight_area = c.cost[i];  // without a camera: the area
  ASSERT_GT(straight_area, 0);
  // The straight sweep's display holds the arc's sagitta and the tube (1.77e-3 m² here); following
  // the bend needs little more than the tube's section (0.67e-3 m² for a round one).
  EXPECT_LT(c.best.area, 0.7 * straight_area);
  // The optimiser moves a cubic's control points to a smaller display still; its results join
  // the candidates.
  Candidates optimised = c;
  s.o.optimize_evaluations = 40;
  s.o.refine_evaluations = 20;
  std::vector<std::string> optimiser_notes;
  optimise_path(s.in, plan.obb, optimised, optimiser_notes);
  ASSERT_GT(optimised.ranked.size(), c.ranked.size());
  EXPECT_EQ(optimised.ranked[c.ranked.size()].first, "optimised curve");
  EXPECT_LT(optimised.cost[c.ranked.size()], c.best.area);
  EXPECT_FALSE(optimiser_notes.empty());
  // At the frame spacing the best is kept, and it needs less display than the straight sweep.
  std::vector<std::string> notes;
  const Sweep chosen = choose_at_frame_spacing(s.in, c, straight_area, notes);
  EXPECT_TRUE(chosen.valid);
  EXPECT_EQ(chosen.label, c.best.label);
  EXPECT_TRUE(notes.empty());
}

TEST(PlanStages, the_twist_lays_a_flat_bar_along_the_displays_width) {
  // A bar 10 x 30 mm in cross-section (long side along z), swept along x: the display (wider
  // than tall) turns by 90 degrees so the bar's 30 mm lie along its width, centred.
  PlanOptions o;
  o.exposure_s = 1;
  Scene s(shapes::box(Vec3d(-0.05, -0.005, -0.015), Vec3d(0.05, 0.005, 0.015)), o);
  const Sweep sw = evaluate_curve(s.in, line_along_x(-0.08, 0.08), 0);
  std::vector<std::string> notes;
  const Twist twist = fit_twist(sw, o, notes);
  EXPECT_NEAR(twist.rate, 0, 1e-12);  // nothing turns along the bar
  Plan plan;
  plan.obb.half_extent = Vec3d(0.05, 0.015, 0.005);
  plan.display_area_linear_m2 = 0.01 * 0.03;
  coverage_figures(sw, twist, o, plan);
  ASSERT_GT(o.display.width_m, o.display.height_m);
  EXPECT_NEAR(plan.content_extent_m.x(), 0.03, 1e-6);
  EXPECT_NEAR(plan.content_extent_m.y(), 0.01, 1e-6);
  EXPECT_DOUBLE_EQ(plan.coverage, 1.0);
  EXPECT_NEAR(plan.gamma, 1.0, 1e-6);
  // The stations carry it: the display's x axis along the bar's long side (z), the content on
  // the display's centre.
  const std::vector<Station> st = twisted_stations(sw, twist);
  ASSERT_EQ(st.size(), sw.s.size());
  const Station& mid = st[st.size() / 2];
  EXPECT_NEAR(std::abs(mid.T_model_display.linear().col(0).z()), 1, 1e-6);
  EXPECT_NEAR(mid.T_model_display.translation().y(), 0, 1e-9);
  EXPECT_NEAR(mid.T_model_display.translation().z(), 0, 1e-9);
  EXPECT_TRUE(mid.lit);
  EXPECT_FALSE(st.front().lit);
}

TEST(PlanStages, the_model_turns_so_the_lit_sweep_heads_toward_the_robots_base) {
  PlanOptions o;
  o.model_position_m = Vec3d(0, 0.6, 0.3);  // beside the base, along +y
  Plan plan;
  plan.T_base_model = Pose::Identity();
  for (int i = 0; i < 10; ++i) {
    Station st;
    st.lit = true;
    st.T_model_display.translation() = Vec3d(0.01 * i, 0, 0);  // along the model's +x
    plan.stations.push_back(st);
  }
  head_toward_robot(o, plan);
  // The chord turns to -y, toward the base axis.
  const Vec3d chord = plan.T_base_model.linear() * Vec3d::UnitX();
  EXPECT_TRUE(chord.isApprox(-Vec3d::UnitY(), 1e-12));
  EXPECT_NEAR(plan.heading_rad, -kPi / 2, 1e-12);
  EXPECT_TRUE((plan.T_base_model * plan.obb.center).isApprox(o.model_position_m, 1e-12));
  // A heading given is kept.
  o.heading_rad = 0.3;
  head_toward_robot(o, plan);
  EXPECT_DOUBLE_EQ(plan.heading_rad, 0.3);
}

}  // namespace
}  // namespace lightpaint::plan_stages
