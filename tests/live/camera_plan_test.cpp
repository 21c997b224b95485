// Planning for the photograph (issue 17, live/camera_plan.hpp): the display faces the camera
// within the limit, the plan records the camera, and the preview and the frames use it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/live/camera_plan.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/live/plan_frames.hpp"
#include "lightpaint/planning/plan_file.hpp"

namespace lightpaint {
namespace {

constexpr double kPi = std::numbers::pi;

// A tube bent along 150° of a circle: followed by the sweep, the display turns by about that.
Mesh bent_tube() {
  std::vector<Vec3d> arc;
  for (int i = 0; i <= 40; ++i) {
    const double a = (-75 + 150.0 * i / 40) * kPi / 180;
    arc.emplace_back(std::sin(a), 1 - std::cos(a), 0);
  }
  return shapes::tube(arc, 0.12, 24);
}

PlanOptions quick() {
  PlanOptions o;
  o.proxy.max_triangles = 2500;
  o.refine_evaluations = 20;
  o.optimize_evaluations = 30;
  return o;
}

// The candidates only (no optimiser), 100 lit frames: for the tests whose point is not the path.
PlanOptions fast() {
  PlanOptions o = quick();
  o.optimize_path = false;
  o.refine_evaluations = 0;
  o.fps = 20;
  o.exposure_s = 5;
  return o;
}

TEST(CameraPlan, a_path_that_would_turn_the_display_past_the_limit_is_planned_within_it) {
  const Mesh tube = bent_tube();
  CameraRequest front;
  front.view = View::front;
  front.width = 640;
  front.height = 360;
  const Plan plan = plan_for_camera(tube, quick(), front);
  ASSERT_TRUE(plan.camera);
  // The camera-free plan (the same heading) follows the bend: its display is seen well past 60°
  // from that camera, over its lit contours.
  PlanOptions free_options = quick();
  free_options.heading_rad = plan.heading_rad;
  const Plan free = plan_sweep(tube, free_options);
  EXPECT_NEAR(free.gamma, plan.gamma_camera_free, 1e-9);
  const Vec3d c = plan.T_base_model.inverse() * plan.camera->T_base_camera.translation();
  const Mesh model = scaled_model(tube, plan.scale);
  const DisplayModel display = display_model("ipad-pro-12.9");
  const double seen_free =
      view_compensation(model, display, free.stations, c, kPi / 3).largest_angle_rad;
  EXPECT_GT(seen_free * 180 / kPi, 70);
  // Planned for the camera: within 60° everywhere, at the cost of some display area.
  EXPECT_LE(plan.max_view_angle_deg, 60.0 + 1e-6);
  EXPECT_EQ(plan.beyond_view_fraction, 0.0);
  EXPECT_NEAR(plan.view_angle_limit_deg, 60, 1e-9);
  EXPECT_TRUE(plan.sweep_valid);
  EXPECT_GE(plan.gamma, plan.gamma_camera_free - 1e-9);
  EXPECT_LE(view_compensation(model, display, plan.stations, c, kPi / 3).largest_angle_rad,
            kPi / 3 + 1e-6);
  // The display's light side faces the camera: every lit station's z points away from it.
  for (const Station& st : plan.stations) {
    if (!st.lit) continue;
    EXPECT_GT(st.T_model_display.linear().col(2).dot(st.T_model_display.translation() - c), 0);
  }
}

TEST(CameraPlan, the_plan_file_round_trips_the_camera) {
  const Mesh ball = shapes::uv_sphere(0.1, 24, 48);
  CameraRequest r;
  r.T_base_camera = Pose::Identity();
  // 0.5 m before the ball (which goes to 600, 0, 300 mm), looking at it along +x.
  r.T_base_camera->linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  r.T_base_camera->translation() = Vec3d(0.1, 0, 0.3);
  r.camera = ideal_camera(800, 600, 1000);
  PlanOptions o = fast();
  o.max_view_angle_rad = 50 * kPi / 180;
  const Plan plan = plan_for_camera(ball, o, r);
  ASSERT_TRUE(plan.camera);
  EXPECT_EQ(plan.camera->view, "camera-pose");
  EXPECT_TRUE(plan.camera->T_base_camera.isApprox(*r.T_base_camera, 1e-12));
  const auto path = std::filesystem::temp_directory_path() / "lightpaint_camera_plan.json";
  std::ofstream(path) << plan_to_json(plan, "ball.off");
  const PlanFile back = read_plan(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(back.camera);
  EXPECT_EQ(back.camera->camera.view, "camera-pose");
  EXPECT_TRUE(back.camera->camera.T_base_camera.isApprox(*r.T_base_camera, 1e-9));
  EXPECT_EQ(back.camera->camera.width, 800);
  EXPECT_EQ(back.camera->camera.height, 600);
  EXPECT_DOUBLE_EQ(back.camera->camera.fx, 1000);
  EXPECT_DOUBLE_EQ(back.camera->camera.cy, 299.5);
  EXPECT_NEAR(back.camera->max_view_angle_deg, 50, 1e-9);
  // A plan made without a camera has none.
  std::ofstream(path) << plan_to_json(plan_sweep(ball, fast()), "ball.off");
  EXPECT_FALSE(read_plan(path).camera);
  std::filesystem::remove(path);
}

TEST(CameraPlan, refuses_a_camera_that_does_not_see_the_model) {
  // The camera of the last test turned round: the ball is behind it.
  CameraRequest r;
  r.T_base_camera = Pose::Identity();
  r.T_base_camera->linear() << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  r.T_base_camera->translation() = Vec3d(0.1, 0, 0.3);
  try {
    plan_for_camera(shapes::uv_sphere(0.1, 16, 32), fast(), r);
    FAIL() << "planned for a camera looking away";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not see the model"), std::string::npos);
  }
}

TEST(CameraPlan, refuses_a_camera_inside_the_model) {
  CameraRequest r;
  r.T_base_camera = Pose::Identity();
  r.T_base_camera->translation() = Vec3d(0.6, 0, 0.3);  // the ball's centre
  try {
    plan_for_camera(shapes::uv_sphere(0.1, 16, 32), fast(), r);
    FAIL() << "planned for a camera inside the model";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inside the model"), std::string::npos);
  }
}

TEST(CameraPlan, refuses_neither_or_both_of_a_view_and_a_pose) {
  const Mesh ball = shapes::uv_sphere(0.1, 16, 32);
  EXPECT_THROW(plan_for_camera(ball, fast(), CameraRequest{}), InputError);
  CameraRequest both;
  both.view = View::top;
  both.T_base_camera = Pose::Identity();
  EXPECT_THROW(plan_for_camera(ball, fast(), both), InputError);
  PlanOptions bad = fast();
  bad.max_view_angle_rad = kPi / 2;
  EXPECT_THROW(plan_sweep(ball, bad), InputError);
}

TEST(CameraPlan, the_preview_and_the_frames_use_the_plans_camera) {
  // A 40 mm ball on a 60 x 45 mm display (600 x 450 pixels): quick to draw, also under the
  // sanitizers.
  const Mesh ball = shapes::uv_sphere(0.1, 24, 48);
  CameraRequest r;
  r.view = View::side;
  r.width = 320;
  r.height = 180;
  PlanOptions small = fast();
  small.size_m = 0.04;
  small.display = display_preset("60x45");
  const Plan plan = plan_for_camera(ball, small, r);
  const PlanFile file = plan_file_of(plan, "ball.off");
  const Mesh model = scaled_model(ball, plan.scale);
  PhotoOptions o;
  o.frame.mode = FrameMode::slab;
  const Photo p = simulate_photo(file, model, o);
  EXPECT_EQ(p.view, "plan camera (side)");
  EXPECT_EQ(p.width, 320);
  EXPECT_TRUE(p.T_base_camera.isApprox(plan.camera->T_base_camera, 1e-9));
  EXPECT_TRUE(p.figures.view_compensated);
  EXPECT_GT(p.figures.silhouette_iou, 0.9);
  // A smaller photo from the same camera: its lens scaled, the same field of view.
  PhotoOptions small_photo = o;
  small_photo.width = 160;
  const Photo quick_look = simulate_photo(file, model, small_photo);
  EXPECT_EQ(quick_look.width, 160);
  EXPECT_EQ(quick_look.height, 90);
  EXPECT_TRUE(quick_look.T_base_camera.isApprox(p.T_base_camera, 1e-9));
  EXPECT_NEAR(quick_look.figures.silhouette_iou, p.figures.silhouette_iou, 0.05);
  // Naming the plan's view is the plan's camera; another view is placed as always, and
  // compensation can be turned off.
  o.view = View::side;
  EXPECT_TRUE(simulate_photo(file, model, o).T_base_camera.isApprox(p.T_base_camera, 1e-9));
  o.view = View::top;
  o.view_compensation = false;
  const Photo top = simulate_photo(file, model, o);
  EXPECT_EQ(top.view, "top");
  EXPECT_FALSE(top.figures.view_compensated);
  EXPECT_FALSE(top.T_base_camera.isApprox(p.T_base_camera, 1e-3));
  // The frames: compensated for the plan's camera; asked of a plan without one, refused.
  PlanFramesOptions fo;
  EXPECT_TRUE(PlanFrames(file, model, fo).view_compensated());
  fo.view_compensation = false;
  EXPECT_FALSE(PlanFrames(file, model, fo).view_compensated());
  PlanFile no_camera = file;
  no_camera.camera.reset();
  fo.view_compensation = true;
  EXPECT_THROW(PlanFrames(no_camera, model, fo), InputError);
}

TEST(CameraPlan, the_live_frames_compensate_for_a_calibrated_camera) {
  // A plan made without a camera, shot with a calibrated one (live --handeye): its frames are
  // compensated for where that camera stands; without either, they are not.
  const Mesh ball = shapes::uv_sphere(0.1, 24, 48);
  const Plan plan = plan_sweep(ball, fast());
  const PlanFile file = plan_file_of(plan, "ball.off");
  const Mesh model = scaled_model(ball, plan.scale);
  // The display runs towards the robot's base (-x), its light side facing +x: the camera stands
  // 0.5 m beyond the ball, looking back at it along -x.
  Pose T_base_camera = Pose::Identity();
  T_base_camera.linear() << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  T_base_camera.translation() = Vec3d(1.1, 0, 0.3);
  const LiveScene plain = plan_scene(file, model);
  EXPECT_FALSE(plain.frame.view.on());
  const LiveScene calibrated = plan_scene(file, model, {}, false, {}, T_base_camera);
  ASSERT_TRUE(calibrated.frame.view.on());
  EXPECT_TRUE(calibrated.frame.view.camera_m.isApprox(
      plan.T_base_model.inverse() * T_base_camera.translation(), 1e-12));
  EXPECT_FALSE(plan_scene(file, model, {}, false, false, T_base_camera).frame.view.on());
  EXPECT_THROW(plan_scene(file, model, {}, false, true), InputError);
  // A camera on the base's side sees only the display's back: refused, with what to do.
  Pose behind = T_base_camera;
  behind.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  behind.translation() = Vec3d(0.1, 0, 0.3);
  try {
    plan_scene(file, model, {}, false, {}, behind);
    ADD_FAILURE() << "compensated for a camera behind the display";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plan for this camera"), std::string::npos) << e.what();
  }
}

TEST(CameraPlan, a_named_views_camera_moves_with_the_model) {
  Plan plan;
  plan.camera = PlanCamera{};
  plan.camera->T_base_camera.translation() = Vec3d(1, 0, 0);
  const Pose before = Pose::Identity();
  plan.T_base_model = Pose::Identity();
  plan.T_base_model.translation() = Vec3d(0, 0.5, 0);
  follow_model(plan, before);
  EXPECT_TRUE(plan.camera->T_base_camera.translation().isApprox(Vec3d(1, 0.5, 0), 1e-12));
}

TEST(CameraPlan, the_plan_predicts_the_haze_and_says_what_to_change) {
  const Mesh ball = shapes::uv_sphere(0.1, 24, 48);
  PlanOptions o = fast();
  const Plan lcd = plan_sweep(ball, o);
  const Mesh model = scaled_model(ball, lcd.scale);
  const ExposureFigures predicted = predict_photo(plan_file_of(lcd, "ball.off"), model);
  EXPECT_GT(predicted.haze, 0.01);
  EXPECT_GT(predicted.silhouette_iou, 0.5);  // contour mode at 2.5 mm spacing: gaps
  o.display = display_preset("ipad-pro-13");
  const Plan oled = plan_sweep(ball, o);
  EXPECT_EQ(predict_photo(plan_file_of(oled, "ball.off"), model).haze, 0.0);
  ExposureFigures glowing;
  glowing.haze = 1.7;
  EXPECT_NE(haze_note(glowing, "ipad-pro-12.9").find("OLED"), std::string::npos);
  EXPECT_TRUE(haze_note(predicted, "ipad-pro-12.9").empty());
}

}  // namespace
}  // namespace lightpaint
