// The planner on shapes whose answer is known, on the sample models, and on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/planning/skeleton.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Fast settings for tests (the sanitiser build is slow): coarser skeleton proxy, fewer
// optimiser steps, faster sweep (fewer stations).
PlanOptions test_options() {
  PlanOptions o;
  o.proxy.max_triangles = 2500;
  o.optimize_evaluations = 40;
  o.speed_m_s = 0.03;
  return o;
}

std::vector<Vec3d> arc_points(double radius, double angle, int n) {
  std::vector<Vec3d> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = angle * i / n;
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
  }
  return pts;
}

void expect_sound(const Plan& p) {
  EXPECT_DOUBLE_EQ(p.coverage, 1.0);
  EXPECT_TRUE(p.sweep_valid);
  EXPECT_TRUE(p.fits_display);
  EXPECT_GT(p.gamma, 0);
  EXPECT_LE(p.gamma, 1 + 1e-9);
  ASSERT_GT(p.stations.size(), 10u);
  // Stations: rigid, spaced by speed / fps, the display normal along the path.
  const double step = p.speed_m_s / p.fps;
  for (std::size_t k = 1; k < p.stations.size(); ++k) {
    const Pose& T = p.stations[k].T_model_display;
    ASSERT_NEAR((T.linear().transpose() * T.linear() - Mat3d::Identity()).norm(), 0, 1e-9);
    ASSERT_NEAR(T.linear().determinant(), 1, 1e-9);
    if (k + 1 < p.stations.size()) {
      ASSERT_NEAR(p.stations[k].s - p.stations[k - 1].s, step, 1e-9);
    }
  }
  EXPECT_FALSE(p.stations.front().lit);
  EXPECT_FALSE(p.stations.back().lit);
}

TEST(Planner, a_straight_capsule_is_swept_along_its_axis_with_gamma_one) {
  std::vector<Vec3d> axis;
  for (int i = 0; i <= 30; ++i) axis.emplace_back(0.2 * i, 0.1 * i, 0.05 * i);
  const Plan p = plan_sweep(shapes::tube(axis, 0.8, 24), test_options());
  expect_sound(p);
  EXPECT_NEAR(p.gamma, 1.0, 0.03);
  const Vec3d dir = (axis.back() - axis.front()).normalized();
  for (const Station& st : p.stations) {
    EXPECT_NEAR(std::abs(st.T_model_display.linear().col(2).dot(dir)), 1, 0.02);
  }
  // The model is scaled to 200 mm along its longest extent.
  EXPECT_NEAR(2 * p.obb.half_extent.x(), 0.2, 1e-9);
}

TEST(Planner, the_model_is_turned_so_its_up_axis_points_up_in_the_base_frame) {
  // Placement only: the same sweep in model coordinates, the model turned and its OBB centre at
  // the requested position.
  std::vector<Vec3d> axis;
  for (int i = 0; i <= 30; ++i) axis.emplace_back(0.2 * i, 0.1 * i, 0.05 * i);
  const Mesh m = shapes::tube(axis, 0.8, 24);
  PlanOptions o = test_options();
  o.optimize_path = false;
  o.heading_rad = 0;  // no turn about the vertical (the next test turns it)
  const Plan z_up = plan_sweep(m, o);
  EXPECT_TRUE(z_up.T_base_model.linear().isIdentity(1e-12));
  for (const Vec3d& up : {Vec3d(0, 1, 0), Vec3d(0, 0, -1), Vec3d(1, 1, 0)}) {
    SCOPED_TRACE(up.transpose());
    o.model_up = up;
    const Plan p = plan_sweep(m, o);
    const Pose& T = p.T_base_model;
    EXPECT_NEAR((T.linear() * up.normalized() - Vec3d::UnitZ()).norm(), 0, 1e-12);
    EXPECT_NEAR(T.linear().determinant(), 1, 1e-12);
    EXPECT_NEAR((T * p.obb.center - o.model_position_m).norm(), 0, 1e-12);
    ASSERT_EQ(p.stations.size(), z_up.stations.size());
    for (std::size_t k = 0; k < p.stations.size(); k += 50) {
      EXPECT_TRUE(p.stations[k].T_model_display.isApprox(z_up.stations[k].T_model_display, 1e-9));
    }
  }
  o.model_up = Vec3d::Zero();
  EXPECT_THROW(plan_sweep(m, o), InputError);
}

TEST(Planner, the_model_is_turned_so_the_display_heads_toward_the_robot) {
  // By default the model turns about the vertical so that, across the lit part, the display
  // moves toward the robot's base: the arm draws back along the sweep (docs/planning.md). The
  // sweep in the model frame is the same as without the turn.
  std::vector<Vec3d> axis;
  for (int i = 0; i <= 30; ++i) axis.emplace_back(0.2 * i, 0.1 * i, 0.02 * i);
  const Mesh m = shapes::tube(axis, 0.8, 24);
  PlanOptions o = test_options();
  o.optimize_path = false;
  for (const Eigen::Vector3d& at : {Eigen::Vector3d(0.6, 0, 0.3), Eigen::Vector3d(0, -0.5, 0.4)}) {
    o.model_position_m = at;
    const Plan p = plan_sweep(m, o);
    Vec3d first = Vec3d::Zero(), last = Vec3d::Zero();
    bool any = false;
    for (const Station& st : p.stations) {
      if (!st.lit) continue;
      const Vec3d x = p.T_base_model * st.T_model_display.translation();
      if (!any) first = x;
      last = x, any = true;
    }
    const Eigen::Vector2d chord = (last - first).head<2>(), toward = -at.head<2>();
    EXPECT_GT(chord.normalized().dot(toward.normalized()), 0.999) << at.transpose();
    EXPECT_NEAR((p.T_base_model * p.obb.center - at).norm(), 0, 1e-12);
    EXPECT_NEAR((p.T_base_model.linear() * Vec3d::UnitZ() - Vec3d::UnitZ()).norm(), 0, 1e-12);
  }
}

TEST(Planner, a_bent_tube_is_swept_along_its_arc_with_a_small_display) {
  const double radius = 100, tube = 12;
  const Plan p = plan_sweep(shapes::tube(arc_points(radius, kPi, 60), tube, 24), test_options());
  expect_sound(p);
  EXPECT_LT(p.gamma, 0.5);
  // The backbone follows the arc: every point near the circle of the tube's centre line.
  ASSERT_GE(p.backbone.points.size(), 5u);
  for (const Vec3d& q : p.backbone.points) {
    const Vec3d m = q / p.scale;  // back to the model's units
    EXPECT_NEAR(std::hypot(m.x(), m.y()), radius, tube * 0.6);
  }
  // The display needs about the tube's diameter, not the arc's.
  EXPECT_LT(p.content_extent_m.maxCoeff() / p.scale, 3.5 * tube);
}

TEST(Planner, every_lit_station_shows_content_but_at_most_one_at_each_end) {
  // The lit part is trimmed to the planes that cut the model: exposure x fps frames, every one
  // of them showing a contour but for the first and the last (half a spacing outside the model).
  const Mesh tube = shapes::tube(arc_points(100, 0.8 * kPi, 60), 12, 24);
  PlanOptions o = test_options();
  o.exposure_s = 6;
  const Plan p = plan_sweep(tube, o);
  expect_sound(p);
  EXPECT_EQ(p.lit_stations, static_cast<std::size_t>(std::lround(o.exposure_s * o.fps)));
  EXPECT_NEAR(p.lit_length_m / p.speed_m_s, o.exposure_s, 1e-9);
  const Mesh model = scaled_model(tube, p.scale);
  Slicer slicer(model);
  Contour c;
  std::vector<std::size_t> lit;
  for (std::size_t k = 0; k < p.stations.size(); ++k)
    if (p.stations[k].lit) lit.push_back(k);
  ASSERT_EQ(lit.size(), p.lit_stations);
  EXPECT_EQ(lit.back() - lit.front() + 1, lit.size());  // one run
  std::size_t empty = 0;
  for (std::size_t i = 0; i < lit.size(); ++i) {
    const Pose& T = p.stations[lit[i]].T_model_display;
    const Vec3d n = T.linear().col(2);
    slicer.slice(Plane{n, n.dot(T.translation())}, c);
    if (c.points.empty()) {
      ++empty;
      EXPECT_TRUE(i == 0 || i + 1 == lit.size()) << "lit station " << i << " of " << lit.size();
    }
  }
  EXPECT_EQ(empty, p.empty_lit_stations);
  EXPECT_LE(empty, 2u);
}

TEST(Planner, the_displays_turn_accelerates_no_faster_than_the_limit) {
  // Curvature fades at the ends of the fitted curve, sized from the speed: the display's
  // angular acceleration stays near the limit (a fifth over for the fades' shape), where a
  // millimetre's fade (the plan before) stepped it far beyond. A lower limit, a gentler turn.
  const Mesh tube = shapes::tube(arc_points(100, 0.8 * kPi, 60), 12, 24);
  PlanOptions o = test_options();
  o.exposure_s = 3;
  const Plan smooth = plan_sweep(tube, o);
  expect_sound(smooth);
  EXPECT_LE(smooth.max_turn_accel_rad_s2, 1.2 * o.max_turn_accel_rad_s2);
  EXPECT_GT(smooth.transition_start_m, 0.01);
  EXPECT_GT(smooth.transition_end_m, 0.01);
  PlanOptions gentle = o;
  gentle.max_turn_accel_rad_s2 = 0.25;
  const Plan g = plan_sweep(tube, gentle);
  if (g.degree_used > 1) {
    EXPECT_LE(g.max_turn_accel_rad_s2, 1.2 * gentle.max_turn_accel_rad_s2);
    // The gentler limit is what the plan reaches, and both plans fade over centimetres, not the
    // millimetre of before. (Their fades do not compare: the optimiser may pick another curve
    // for the lower limit, with less curvature at one end.)
    EXPECT_LT(g.max_turn_accel_rad_s2, 0.5 * smooth.max_turn_accel_rad_s2);
    EXPECT_GT(g.transition_start_m, 0.01);
    EXPECT_GT(g.transition_end_m, 0.01);
  }
}

TEST(Planner, a_cross_of_cylinders_keeps_the_long_axis) {
  // Two capsules crossing: one long along x, one short along y; two parts, so a proxy is made.
  Mesh m = shapes::tube({Vec3d(-100, 0, 0), Vec3d(100, 0, 0)}, 8, 24);
  const Mesh bar = shapes::tube({Vec3d(0, -35, 0), Vec3d(0, 35, 0)}, 8, 24);
  const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), bar.positions.begin(), bar.positions.end());
  for (Triangle t : bar.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const Plan p = plan_sweep(m, test_options());
  expect_sound(p);
  EXPECT_TRUE(p.proxy.wrapped);
  const Vec3d dir = (p.backbone.points.back() - p.backbone.points.front()).normalized();
  EXPECT_GT(std::abs(dir.x()), 0.95);
  EXPECT_GT((p.backbone.points.back() - p.backbone.points.front()).norm(), 0.6 * 0.2);
}

TEST(Planner, a_torus_with_its_cycle_is_planned) {
  const Plan p = plan_sweep(shapes::torus(80, 20, 64, 24), test_options());
  expect_sound(p);
  EXPECT_GE(p.branches.cycle_breaks.size(), 1u);
}

TEST(Planner, a_model_in_two_parts_gets_a_proxy_and_a_plan) {
  Mesh m = shapes::tube({Vec3d(0, 0, 0), Vec3d(100, 0, 0)}, 10, 24);
  const Mesh other = shapes::tube({Vec3d(110, 0, 0), Vec3d(200, 0, 0)}, 10, 24);
  const std::uint32_t base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), other.positions.begin(), other.positions.end());
  for (Triangle t : other.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const Plan p = plan_sweep(m, test_options());
  expect_sound(p);
  EXPECT_TRUE(p.proxy.wrapped);
  ASSERT_FALSE(p.notes.empty());
  EXPECT_NE(p.notes.front().find("2 parts"), std::string::npos) << p.notes.front();
}

TEST(Planner, a_model_with_holes_gets_a_proxy_and_a_plan) {
  const Mesh m = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/elephant-with-holes.off").mesh;
  const Plan p = plan_sweep(m, test_options());
  expect_sound(p);
  EXPECT_TRUE(p.proxy.wrapped);
  EXPECT_NE(p.notes.front().find("boundary edges"), std::string::npos) << p.notes.front();
}

TEST(Planner, every_sample_model_plans_with_full_coverage_and_gamma_at_most_one) {
  for (const char* name :
       {"ChineseDragon-10kv.off", "triceratops.off", "cow.off", "dino.off", "elephant.off"}) {
    SCOPED_TRACE(name);
    const Mesh m = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/" + name).mesh;
    PlanOptions o = test_options();
    o.proxy = ProxyOptions{};  // the default skeleton proxy
    const Plan p = plan_sweep(m, o);
    expect_sound(p);
    EXPECT_GT(p.skeleton.points.size(), 10u);
    // The flow leaves some points of thin parts (legs, horns) just outside the surface; those
    // are moved to their surface vertices' centroid. docs/planning.md gives the fractions.
    EXPECT_GT(p.skeleton.inside_fraction, 0.95);
  }
}

TEST(Planner, refining_on_the_model_shrinks_the_dragons_display) {
  // The coarse search judges paths on the skeleton's proxy at 80 stations, and on the dragon
  // its optimum needs 2% more display on the model than it measured; the refinement on the model
  // itself finds a smaller one.
  const Mesh dragon =
      load_model(std::string(LIGHTPAINT_TEST_DATA) + "/ChineseDragon-10kv.off").mesh;
  PlanOptions o = test_options();
  o.refine_evaluations = 0;
  const Plan coarse = plan_sweep(dragon, o);
  o.refine_evaluations = 40;
  const Plan refined = plan_sweep(dragon, o);
  expect_sound(refined);
  EXPECT_LT(refined.display_area_curved_m2, coarse.display_area_curved_m2 * (1 - 1e-3));
  bool noted = false;
  for (const std::string& n : refined.notes)
    noted = noted || n.rfind("refined on the model", 0) == 0;
  EXPECT_TRUE(noted);
}

TEST(Planner, the_skeleton_does_not_depend_on_the_heaps_history) {
  // CGAL's flow orders its meso-skeleton's edges by address; the dragon's skeleton used to change
  // with the length of a command-line argument. Compute it twice with a different heap between.
  const Mesh dragon =
      load_model(std::string(LIGHTPAINT_TEST_DATA) + "/ChineseDragon-10kv.off").mesh;
  const Proxy proxy = make_skeleton_proxy(dragon);
  const Skeleton first = mean_curvature_skeleton(proxy, dragon);
  std::vector<std::vector<char>> clutter;
  for (int i = 0; i < 2000; ++i)
    clutter.emplace_back(static_cast<std::size_t>(17 + (i * 7919) % 3001));
  for (std::size_t i = 0; i < clutter.size(); i += 3)
    clutter[i].clear(), clutter[i].shrink_to_fit();
  const Skeleton second = mean_curvature_skeleton(make_skeleton_proxy(dragon), dragon);
  ASSERT_EQ(first.points.size(), second.points.size());
  for (std::size_t i = 0; i < first.points.size(); ++i)
    EXPECT_EQ(first.points[i], second.points[i]) << i;
  EXPECT_EQ(first.edges, second.edges);
}

TEST(Planner, a_display_too_small_says_the_largest_size_that_fits) {
  PlanOptions o = test_options();
  o.display = display_preset("60x40");
  const Plan p = plan_sweep(shapes::tube(arc_points(100, kPi / 2, 30), 20, 24), o);
  EXPECT_FALSE(p.fits_display);
  EXPECT_LT(p.coverage, 1.0);
  EXPECT_GT(p.needed_display_fraction, 1.0);
  // Somewhat under the size it names, the cross-sections fit.
  PlanOptions o2 = o;
  o2.size_m = p.largest_size_m * 0.9;  // a new plan at that size may pick a slightly other path
  const Plan q = plan_sweep(shapes::tube(arc_points(100, kPi / 2, 30), 20, 24), o2);
  EXPECT_TRUE(q.fits_display);
  EXPECT_DOUBLE_EQ(q.coverage, 1.0);
}

TEST(Planner, coverage_is_measured_on_the_surface_not_the_vertices) {
  // A cube 2% taller than the display is tall, swept along an axis: its eight corners all lie
  // outside the display (vertex coverage 0), but only the two faces parallel to the display's
  // width fall outside it; the other four are swept inside over 1/1.02 of their height.
  PlanOptions o = test_options();
  o.display = display_preset("60x40");
  o.size_m = 1.02 * o.display.height_m;
  const Plan p = plan_sweep(shapes::box(Vec3d(-1, -1, -1), Vec3d(1, 1, 1)), o);
  EXPECT_FALSE(p.fits_display);
  EXPECT_DOUBLE_EQ(p.vertex_coverage, 0.0);
  EXPECT_NEAR(p.coverage, 4.0 / 6 / 1.02, 0.01);
}

TEST(Planner, exposure_sets_the_speed_of_the_lit_part) {
  PlanOptions o = test_options();
  o.exposure_s = 20;
  const Plan p = plan_sweep(shapes::torus(80, 20, 32, 12), o);
  EXPECT_NEAR(p.lit_length_m / p.speed_m_s, 20, 1e-9);
}

TEST(PlannerBadInput, a_flat_model_is_refused) {
  Mesh m = shapes::box(Vec3d(0, 0, 0), Vec3d(10, 5, 1));
  for (Vec3d& p : m.positions) p.z() = 0;
  try {
    plan_sweep(m, test_options());
    FAIL() << "a flat model was planned";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flat"), std::string::npos) << e.what();
  }
}

TEST(PlannerBadInput, a_few_triangles_are_refused) {
  Mesh m;
  m.positions = {Vec3d(0, 0, 0), Vec3d(1, 0, 0), Vec3d(0, 1, 0), Vec3d(0, 0, 1)};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_THROW(plan_sweep(m, test_options()), InputError);
}

TEST(PlannerBadInput, options_out_of_range_are_refused) {
  const Mesh m = shapes::torus(80, 20, 32, 12);
  PlanOptions o = test_options();
  o.size_m = -1;
  EXPECT_THROW(plan_sweep(m, o), InputError);
  o = test_options();
  o.fps = 0;
  EXPECT_THROW(plan_sweep(m, o), InputError);
  o = test_options();
  o.speed_m_s = 1e-9;  // hundreds of millions of stations
  EXPECT_THROW(plan_sweep(m, o), InputError);
  o = test_options();
  o.refine_stations = 2;
  EXPECT_THROW(plan_sweep(m, o), InputError);
  o = test_options();
  o.refine_evaluations = -1;
  EXPECT_THROW(plan_sweep(m, o), InputError);
  EXPECT_THROW(display_preset("ipad"), InputError);
  EXPECT_THROW(display_preset("0x10"), InputError);
  EXPECT_NEAR(display_preset("300x200").width_m, 0.3, 1e-12);
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("lightpaint-plan-test-" + name);
}

TEST(PlanFile, round_trips_stations_display_and_placement) {
  const Plan p = plan_sweep(shapes::torus(80, 20, 32, 12), test_options());
  const auto path = temp_file("roundtrip.json");
  { std::ofstream(path) << plan_to_json(p, "torus.off"); }
  const PlanFile f = read_plan(path);
  EXPECT_EQ(f.model_file, "torus.off");
  EXPECT_NEAR(f.scale, p.scale, 1e-12);
  EXPECT_EQ(f.display.width_px, 2732);
  EXPECT_NEAR(f.display.width_m, 0.2629, 1e-12);
  // The body the robot's collision check uses: the iPad's 280.6 x 214.9 x 6.4 mm, not the
  // fallback bezel (a plan checked in memory and its program must see the same display).
  EXPECT_NEAR(f.display.outer_width_m(), 0.2806, 1e-12);
  EXPECT_NEAR(f.display.outer_height_m(), 0.2149, 1e-12);
  EXPECT_NEAR(f.display.thickness_m, 0.0064, 1e-12);
  EXPECT_NEAR(f.speed_m_s, p.speed_m_s, 1e-12);
  ASSERT_EQ(f.stations.size(), p.stations.size());
  for (std::size_t k = 0; k < f.stations.size(); k += 7) {
    EXPECT_NEAR(f.stations[k].s, p.stations[k].s, 1e-12);
    EXPECT_EQ(f.stations[k].lit, p.stations[k].lit);
    EXPECT_NEAR(
        (f.stations[k].T_model_display.matrix() - p.stations[k].T_model_display.matrix()).norm(), 0,
        1e-9);
  }
  EXPECT_NEAR((f.T_base_model.matrix() - p.T_base_model.matrix()).norm(), 0, 1e-12);
  std::filesystem::remove(path);
}

void expect_bad_plan(const std::string& name, const std::string& text, const std::string& says) {
  const auto path = temp_file(name);
  { std::ofstream(path) << text; }
  try {
    read_plan(path);
    ADD_FAILURE() << name << " was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(PlanFile, bad_files_are_refused_with_the_field_named) {
  EXPECT_THROW(read_plan(temp_file("does-not-exist.json")), InputError);
  expect_bad_plan("notjson.json", "{ this is not json", "not valid JSON");
  expect_bad_plan("other.json", R"({"format": "something"})", "not a lightpaint plan");
  const Plan p = plan_sweep(shapes::torus(80, 20, 32, 12), test_options());
  nlohmann::json good = nlohmann::json::parse(plan_to_json(p, "m.off"));
  nlohmann::json j = good;
  j["model"].erase("T_base_model");
  expect_bad_plan("missing.json", j.dump(), "model.T_base_model");
  j = good;
  j["stations"][3]["T_model_display"][0] = 2.0;  // not a rotation any more
  expect_bad_plan("nonrigid.json", j.dump(), "not a rigid transform");
  j = good;
  j["stations"][5]["s_mm"] = -1.0;
  expect_bad_plan("order.json", j.dump(), "does not increase");
  j = good;
  j["timing"]["fps"] = "sixty";
  expect_bad_plan("type.json", j.dump(), "timing.fps");
  j = good;
  j["display"]["outer_width_mm"] = 100.0;  // smaller than the active area
  expect_bad_plan("outer.json", j.dump(), "outer size");
  j = good;
  j["display"].erase("thickness_mm");
  expect_bad_plan("thickness.json", j.dump(), "display.thickness_mm");
  // A plan file from before the outer size: the conservative default body.
  j = good;
  for (const char* k : {"outer_width_mm", "outer_height_mm", "thickness_mm"}) j["display"].erase(k);
  const auto old = temp_file("old-display.json");
  { std::ofstream(old) << j.dump(); }
  EXPECT_NEAR(read_plan(old).display.outer_width_m(), 0.2629 + 0.02, 1e-12);
  std::filesystem::remove(old);
}

TEST(PlanFile, a_bad_camera_is_refused_with_the_field_named) {
  Plan p = plan_sweep(shapes::torus(80, 20, 32, 12), test_options());
  p.camera = PlanCamera{};
  p.view_angle_limit_deg = 60;
  const nlohmann::json good = nlohmann::json::parse(plan_to_json(p, "m.off"));
  nlohmann::json j = good;
  j["camera"].erase("fx");
  expect_bad_plan("camera-fx.json", j.dump(), "camera.fx");
  j = good;
  j["camera"]["T_base_camera"][0] = 3.0;
  expect_bad_plan("camera-pose.json", j.dump(), "not a rigid transform");
  j = good;
  j["camera"]["width_px"] = 4;
  expect_bad_plan("camera-size.json", j.dump(), "16 to 16384 pixels");
  j = good;
  j["camera"]["max_view_angle_limit_deg"] = 95;
  expect_bad_plan("camera-angle.json", j.dump(), "between 0 and 90");
  j = good;
  j["camera"]["view"] = 7;
  expect_bad_plan("camera-view.json", j.dump(), "camera.view is not a string");
}

}  // namespace
}  // namespace lightpaint
