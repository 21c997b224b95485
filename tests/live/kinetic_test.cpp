// Kinetic photography (live/kinetic.hpp, plan --kinetic): the camera's path of a fixed display,
// its viewpoint chosen for the arm, the checks of the view, the kinetic file, and the photo that
// agrees with the light painting's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/live/kinetic.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/live/pose_source.hpp"
#include "lightpaint/planning/plan_file.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180;

// The 50" TV upright 2.4 m in front of the arm, its centre 1 m up, its screen facing the arm
// (display x = -y, y = -z, z = +x of the base): the README's kinetic rig.
Pose tv_pose() {
  return parse_pose_mm("2400,0,1000,-1.2092,1.2092,-1.2092", "tv");
}

CameraModel lens() {
  return kinetic_lens("", "960x540", 24);
}

// An ellipsoid 1000 x 500 x 300 mm.
Mesh ellipsoid() {
  Mesh m = shapes::uv_sphere(1, 24, 48);
  for (Vec3d& p : m.positions) p = p.cwiseProduct(Vec3d(0.5, 0.25, 0.15));
  return m;
}

// Planning for kinetic photography on the TV at 1000 mm (5 s, 20 fps).
PlanOptions tv_kinetic() {
  PlanOptions o;
  o.display = display_preset("tv-50");
  o.size_m = 1.0;
  o.kinetic = true;
  o.fps = 20;
  o.exposure_s = 5;
  return o;
}

// The ellipsoid planned so.
const PlanFile& ellipsoid_plan(Mesh* model = nullptr) {
  static const Mesh mesh = ellipsoid();
  static const PlanFile plan = plan_file_of(plan_sweep(mesh, tv_kinetic()), "ellipsoid.off");
  if (model) *model = scaled_model(mesh, plan.scale);
  return plan;
}

KineticRig tv_rig() {
  return kinetic_rig("", tv_pose(), std::nullopt, lens());
}

KineticOptions quick_options() {
  KineticOptions o;
  o.sweep.exposure_s = 5;
  return o;
}

TEST(KineticPlanning, plans_the_shortest_straight_sweep_that_fits_the_display) {
  const PlanFile& plan = ellipsoid_plan();
  double a = 0, b = 0;
  ASSERT_TRUE(lit_range(plan.stations, a, b));
  // Along the 500 mm axis, level: its 1000 x 300 cross-section fits the 1107 x 623 mm screen.
  // Not the 1000 mm one the light-painting planner takes, nor the vertical 300 mm one (shorter,
  // and its cross-section fits too, but the camera would look down on the model).
  EXPECT_NEAR(plan.lit_length_m, 0.5, 0.02);
  const Mat3d R0 = plan.stations.front().T_model_display.linear();
  for (const Station& st : plan.stations)
    EXPECT_LT(rotation_angle_between(R0, st.T_model_display.linear()), 1e-9);
  // A cross-section that does not fit the short way is swept along the next axis.
  const Mesh tall = shapes::box(Vec3d(-0.5, -0.45, -0.15), Vec3d(0.5, 0.45, 0.15));
  const Plan p = plan_sweep(tall, tv_kinetic());
  EXPECT_NEAR(p.lit_length_m, 0.9, 0.02);  // 1000 x 300 fits, 1000 x 900 does not
  EXPECT_TRUE(p.fits_display);
}

// A display swept straight along the model's z from 0 to 0.4 m, not turning, and a camera 1 m
// before its first station looking along z: the answers are known.
PlanFile straight_plan() {
  PlanFile p;
  p.display.name = "test";
  p.display.width_m = 0.4;
  p.display.height_m = 0.3;
  p.display.width_px = 400;
  p.display.height_px = 300;
  p.fps = 10;
  p.speed_m_s = 0.1;
  for (int i = 0; i <= 40; ++i) {
    Station st;
    st.s = 0.01 * i;
    st.lit = i >= 5 && i < 35;
    st.T_model_display = Pose::Identity();
    st.T_model_display.translation() = Vec3d(0, 0, st.s);
    p.stations.push_back(st);
  }
  return p;
}

TEST(KineticFigures, the_camera_path_and_the_view_of_a_known_sweep) {
  const PlanFile plan = straight_plan();
  KineticRig rig;
  rig.camera = ideal_camera(1000, 1000, 500);
  rig.T_base_display = tv_pose();
  Pose C = Pose::Identity();
  C.translation() = Vec3d(0, 0, -1);
  KineticOptions o;
  std::vector<std::string> problems;
  const KineticFigures f = kinetic_figures(plan, rig, C, o, &problems);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_NEAR(f.path_length_m, 0.4, 1e-9);       // the display's own path, seen from it
  EXPECT_NEAR(f.lit_path_length_m, 0.29, 1e-9);  // stations 5 to 34
  EXPECT_NEAR(f.lit_speed_m_s, 0.29 / 3, 1e-9);  // over the plan's 30 lit frames at 10 fps
  EXPECT_NEAR(f.min_display_distance_m, 1.0, 1e-9);
  // The nearest lit station is 1.05 m away: its corner (0.2, 0.15) lands at u = 500 * 0.2 / 1.05
  // + 500 pixels of 1000.
  EXPECT_NEAR(f.min_fov_margin, 0.5 - 0.2 / 1.05 * 0.5, 1e-9);
  EXPECT_NEAR(f.largest_view_angle_deg, std::atan(0.25 / 1.05) / kDeg, 1e-9);

  // Too near: the display leaves the image and the camera comes within 300 mm.
  C.translation() = Vec3d(0, 0, -0.1);
  problems.clear();
  kinetic_figures(plan, rig, C, o, &problems);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("leaves the camera's view"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("within 100 mm of the display"), std::string::npos) << problems[1];
  // Behind the screen: the camera would see its back.
  C.translation() = Vec3d(0, 0, 1.5);
  C.linear() = Eigen::AngleAxisd(std::numbers::pi, Vec3d::UnitY()).toRotationMatrix();
  problems.clear();
  kinetic_figures(plan, rig, C, o, &problems);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems[0].find("back of the display"), std::string::npos) << problems[0];
}

TEST(Kinetic, chooses_viewpoints_the_arm_can_follow_with_the_display_in_view) {
  Mesh model;
  const PlanFile& plan = ellipsoid_plan(&model);
  const KineticRig rig = tv_rig();
  KineticOptions o = quick_options();
  o.viewpoints = 2;
  const KineticPlan k = plan_kinetic(ur_arm("ur10"), plan, model, rig, o);
  ASSERT_EQ(k.viewpoints.size(), 2u);
  for (std::size_t i = 0; i < k.viewpoints.size(); ++i) {
    const KineticViewpoint& v = k.viewpoints[i];
    EXPECT_TRUE(v.feasible()) << v.problems.front();
    EXPECT_TRUE(v.sweep.problems.empty());
    EXPECT_TRUE(v.sweep.figures.reachable);
    EXPECT_GE(v.figures.min_fov_margin, o.fov_margin);
    EXPECT_GE(v.figures.min_display_distance_m, o.min_display_distance_m);
    EXPECT_GE(v.sweep.figures.min_clearance.distance_m, o.sweep.clearance_m);
    // The camera sees the fixed display exactly as the virtual camera sees the moving one.
    const Pose T_base_virtual = plan.T_base_model * v.T_model_camera;
    for (const SweepSample& x : v.sweep.samples) {
      const Pose seen = x.T_base_tool.inverse() * rig.T_base_display;
      const Pose shown = kinetic_content_pose(x.T_base_tool, plan.T_base_model, rig.T_base_display,
                                              T_base_virtual);
      const Pose virtual_seen = v.T_model_camera.inverse() * shown;
      EXPECT_LT((seen.translation() - virtual_seen.translation()).norm(), 1e-9);
    }
    for (std::size_t j = 0; j < i; ++j) {
      const Vec3d a = v.T_model_camera.translation().normalized();
      const Vec3d b = k.viewpoints[j].T_model_camera.translation().normalized();
      EXPECT_GE(std::acos(std::clamp(a.dot(b), -1.0, 1.0)) / kDeg, o.min_separation_deg - 1e-6);
    }
  }
}

TEST(Kinetic, a_viewpoint_the_arm_cannot_follow_is_refused_with_one_that_works) {
  Mesh model;
  const PlanFile& plan = ellipsoid_plan(&model);
  KineticOptions o = quick_options();
  o.views = {View::top};  // from above the box: the camera's path is out of the arm's reach
  std::string msg;
  try {
    plan_kinetic(ur_arm("ur10"), plan, model, tv_rig(), o);
  } catch (const InputError& e) {
    msg = e.what();
  }
  ASSERT_NE(msg.find("cannot be taken through viewpoint top"), std::string::npos) << msg;
  const std::smatch m = [&] {
    std::smatch r;
    std::regex_search(msg, r, std::regex("--virtual-camera-pose ([-0-9.,]+)"));
    return r;
  }();
  ASSERT_EQ(m.size(), 2u) << msg;
  // The suggestion is honoured.
  o.views.clear();
  o.T_base_camera_virtual = parse_pose_mm(m[1].str(), "suggested");
  const KineticPlan k = plan_kinetic(ur_arm("ur10"), plan, model, tv_rig(), o);
  ASSERT_EQ(k.viewpoints.size(), 1u);
  EXPECT_TRUE(k.viewpoints[0].feasible());
  EXPECT_EQ(k.viewpoints[0].name, "virtual pose");

  // A view that loses the display: front at the framing distance, where the TV (larger than the
  // model's framing) leaves the image; refused with a farther viewpoint that works.
  o.T_base_camera_virtual.reset();
  o.views = {View::front};
  msg.clear();
  try {
    plan_kinetic(ur_arm("ur10"), plan, model, tv_rig(), o);
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("the display leaves the camera's view"), std::string::npos) << msg;
  EXPECT_NE(msg.find("the nearest viewpoint that works"), std::string::npos) << msg;
  o.views.clear();

  // A display out of every viewpoint's reach: refused, saying what to move.
  const KineticRig far = kinetic_rig("", parse_pose_mm("9000,0,1000,-1.2092,1.2092,-1.2092", "x"),
                                     std::nullopt, lens());
  o.T_base_camera_virtual.reset();
  try {
    plan_kinetic(ur_arm("ur10"), plan, model, far, o);
    ADD_FAILURE() << "a display 9 m away was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no viewpoint lets the ur10"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("--display-pose"), std::string::npos);
  }
  // A lens too long to hold the display at any distance the arm allows.
  KineticRig tele = tv_rig();
  tele.camera = kinetic_lens("", "960x540", 400);
  EXPECT_THROW(plan_kinetic(ur_arm("ur10"), plan, model, tele, quick_options()), InputError);
}

TEST(Kinetic, the_rig_comes_from_a_camera_on_robot_calibration_or_a_display_pose) {
  const fs::path dir = fs::temp_directory_path() / "lightpaint-kinetic-rig";
  fs::create_directories(dir);
  EXPECT_THROW(kinetic_rig("", std::nullopt, std::nullopt, lens()), InputError);  // neither
  EXPECT_THROW(kinetic_rig(dir / "h.json", tv_pose(), std::nullopt, lens()), InputError);  // both
  const KineticRig r = kinetic_rig("", tv_pose(), std::nullopt, lens());
  EXPECT_LT((r.T_ee_camera.translation() - default_camera_mount().translation()).norm(), 1e-12);
  EXPECT_THROW(kinetic_lens("", "960x540", 0.5), InputError);
  EXPECT_THROW(kinetic_lens("", "12x9", 24), InputError);
}

TEST(KineticFile, round_trips_and_every_malformed_file_is_a_clear_error) {
  Mesh model;
  const PlanFile& plan = ellipsoid_plan(&model);
  const fs::path dir = fs::temp_directory_path() / "lightpaint-kinetic-file";
  fs::create_directories(dir);
  // The plan file the kinetic file names: written from the plan (as plan --kinetic does).
  std::ofstream(dir / "plan.json")
      << plan_to_json(plan_sweep(ellipsoid(), tv_kinetic()), "ellipsoid.off");
  const KineticRig rig = tv_rig();
  KineticOptions o = quick_options();
  const KineticPlan k = plan_kinetic(ur_arm("ur10"), plan, model, rig, o);
  const std::string text = kinetic_to_json(k, rig, (dir / "plan.json").string(), "ur10", o.sweep);
  std::ofstream(dir / "kinetic.json") << text;
  ASSERT_TRUE(is_kinetic_file(dir / "kinetic.json"));
  EXPECT_FALSE(is_kinetic_file(dir / "plan.json"));
  const KineticFile f = read_kinetic(dir / "kinetic.json");
  EXPECT_EQ(f.robot, "ur10");
  EXPECT_NEAR(f.exposure_s, 5, 1e-9);
  ASSERT_EQ(f.viewpoints.size(), 1u);
  EXPECT_LT(
      (f.viewpoints[0].T_model_camera.matrix() - k.viewpoints[0].T_model_camera.matrix()).norm(),
      1e-9);
  EXPECT_LT((f.rig.T_base_display.matrix() - rig.T_base_display.matrix()).norm(), 1e-9);
  EXPECT_NEAR(f.rig.camera.K(0, 0), rig.camera.K(0, 0), 1e-9);
  const SweepInput in = kinetic_sweep_input(f, 0);
  EXPECT_EQ(in.mode, SweepMode::kinetic);
  EXPECT_THROW(kinetic_sweep_input(f, 1), InputError);
  // Found beside the kinetic file when the recorded path is gone.
  {
    nlohmann::json j = nlohmann::json::parse(text);
    j["plan"] = "elsewhere/plan.json";
    std::ofstream(dir / "moved.json") << j.dump();
    EXPECT_NO_THROW(read_kinetic(dir / "moved.json"));
  }
  // Each kind of malformed file, with what is wrong in the message.
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> bad = {
      {"not a kinetic file", [](nlohmann::json& j) { j["format"] = "lightpaint-plan"; }},
      {"missing \"viewpoints\"", [](nlohmann::json& j) { j.erase("viewpoints"); }},
      {"non-empty array", [](nlohmann::json& j) { j["viewpoints"] = nlohmann::json::array(); }},
      {"T_model_camera",
       [](nlohmann::json& j) {
         j["viewpoints"][0]["T_model_camera"] = {1, 2};
       }},
      {"T_base_display", [](nlohmann::json& j) { j["T_base_display"][0] = 7; }},
      {"exposure_s", [](nlohmann::json& j) { j["exposure_s"] = -1; }},
      {"camera: missing \"K\"", [](nlohmann::json& j) { j["camera"].erase("K"); }},
      {"\"robot\"", [](nlohmann::json& j) { j["robot"] = 10; }},
      {"cannot open plan", [](nlohmann::json& j) { j["plan"] = "/nonexistent/plan.json"; }},
      {"half_extent_m", [](nlohmann::json& j) {
         j["obstacles"] = {{{"name", "box"}, {"T_base_box", j["T_ee_camera"]}}};
       }}};
  for (const auto& [what, edit] : bad) {
    nlohmann::json j = nlohmann::json::parse(text);
    edit(j);
    std::ofstream(dir / "bad.json") << j.dump();
    try {
      read_kinetic(dir / "bad.json");
      ADD_FAILURE() << "accepted a file with a bad " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir / "bad.json") << "{ not json";
  EXPECT_THROW(read_kinetic(dir / "bad.json"), InputError);
  EXPECT_THROW(read_kinetic(dir / "missing.json"), InputError);
}

// The photo's model pixels: brighter than a tenth of the brightest.
std::vector<bool> lit_mask(const Image& im) {
  int peak = 0;
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) peak = std::max<int>(peak, im.rgba[i]);
  std::vector<bool> m;
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) m.push_back(im.rgba[i] > peak / 10);
  return m;
}

TEST(Kinetic, the_kinetic_photo_agrees_with_the_light_painting_of_the_same_viewpoint) {
  Mesh model;
  const PlanFile& plan = ellipsoid_plan(&model);
  const KineticRig rig = tv_rig();
  const KineticPlan k = plan_kinetic(ur_arm("ur10"), plan, model, rig, quick_options());
  const KineticViewpoint& v = k.viewpoints.at(0);
  const Pose T_base_virtual = plan.T_base_model * v.T_model_camera;

  // Light painting: the display moves, the camera stands at the virtual camera.
  PhotoOptions lp;
  lp.camera = rig.camera;
  lp.T_base_camera = T_base_virtual;
  lp.view_compensation = true;
  lp.contrast = 1e6;                // the TV's black glow off: the silhouette is the model's
  lp.frame.mode = FrameMode::slab;  // filled cross-sections, as preview draws by default
  const Photo painted = simulate_photo(plan, model, lp);

  // Kinetic: the camera's recorded poses along its checked sweep (servo rate), the content
  // following them.
  KineticFile kf;
  kf.plan = plan;
  kf.rig = rig;
  kf.viewpoints = {{v.name, v.T_model_camera}};
  PhotoOptions kp;
  kp.contrast = 1e6;
  kp.frame.mode = FrameMode::slab;
  // On the plan's clock: its first lit station is shown at index / fps.
  std::size_t first_station = 0;
  while (!plan.stations[first_station].lit) ++first_station;
  double first_lit = -1;
  for (const SweepSample& x : v.sweep.samples)
    if (x.lit && first_lit < 0) first_lit = x.t;
  for (const SweepSample& x : v.sweep.samples)
    kp.pose_log.push_back(
        {x.t - first_lit + static_cast<double>(first_station) / plan.fps, x.T_base_tool});
  ASSERT_GT(kp.pose_log.size(), 100u);
  kinetic_photo_options(kf, 0, kp);
  // What the camera's poses stand for: the display on the plan's path, within 0.2 mm at every
  // corner of the screen.
  const ToolPath path = display_path(plan.stations, plan.T_base_model);
  const double hw = plan.display.width_m / 2, hh = plan.display.height_m / 2;
  double hint = path.start(), worst = 0;
  for (const LoggedPose& p : kp.pose_log) {
    hint = path.nearest_s(p.T_base_tool.translation(), hint);
    const Pose q = path.at(hint);
    for (const Vec3d& c :
         {Vec3d(-hw, -hh, 0), Vec3d(hw, -hh, 0), Vec3d(hw, hh, 0), Vec3d(-hw, hh, 0)})
      worst = std::max(worst, (p.T_base_tool * c - q * c).norm());
  }
  EXPECT_LT(worst, 0.2e-3);
  const Photo kinetic = simulate_photo(plan, model, kp);

  const std::vector<bool> a = lit_mask(painted.photo), b = lit_mask(kinetic.photo);
  ASSERT_EQ(a.size(), b.size());
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) both += a[i] && b[i], either += a[i] || b[i];
  ASSERT_GT(either, 1000u);
  EXPECT_GE(static_cast<double>(both) / static_cast<double>(either), 0.95);
  EXPECT_GE(kinetic.figures.silhouette_iou, 0.95);
  EXPECT_GE(painted.figures.silhouette_iou, 0.95);
  EXPECT_NEAR(kinetic.figures.mean_error_mm, painted.figures.mean_error_mm, 0.2);
}

TEST(Kinetic, a_kinetic_shoots_frame_log_previews_as_the_planned_photo) {
  // The live loop on the camera's timed sweep (the servo samples, in real time), the fixed display
  // showing what each camera pose stands for; then the photo of what its frame log says was shown.
  Mesh model;
  const PlanFile& plan = ellipsoid_plan(&model);
  const KineticRig rig = tv_rig();
  const KineticPlan k = plan_kinetic(ur_arm("ur10"), plan, model, rig, quick_options());
  const KineticViewpoint& v = k.viewpoints.at(0);
  KineticFile kf;
  kf.plan = plan;
  kf.rig = rig;
  kf.viewpoints = {{v.name, v.T_model_camera}};
  FrameOptions slab;
  slab.mode = FrameMode::slab;
  LiveScene scene = plan_scene(plan, model, slab, false, true, v.T_base_camera_virtual);
  scene.kinetic = LiveScene::Kinetic{rig.T_base_display, v.T_base_camera_virtual};
  LiveLoop loop(scene);
  ScheduledStream stream(plan_clock_source(v.sweep));
  SimulatedDisplay display(60, std::chrono::milliseconds(2));
  LiveOptions lo;
  lo.display_latency = std::chrono::milliseconds(2);  // the simulated display's
  const LiveSummary sum = loop.run(stream, display, lo);
  ASSERT_GT(sum.lit, 200u);
  PhotoOptions shown;
  shown.frame = slab;
  shown.frame_log = loop.records();
  kinetic_photo_options(kf, 0, shown);
  const Photo from_log = simulate_photo(plan, model, shown);
  EXPECT_GT(from_log.shown.frames.size(), 200u);
  PhotoOptions planned;
  planned.frame = slab;
  kinetic_photo_options(kf, 0, planned);
  const Photo p = simulate_photo(plan, model, planned);
  EXPECT_NEAR(from_log.figures.silhouette_iou, p.figures.silhouette_iou, 0.02);
  EXPECT_LT(from_log.figures.mean_error_mm, p.figures.mean_error_mm + 0.2);
  // The live loop's prediction error (0.4 mm measured on a loaded machine); frames placed by the
  // camera's pose instead of the display pose it stands for would be metres off.
  EXPECT_LT(from_log.figures.mean_displacement_mm, 2.0);
}

}  // namespace
}  // namespace lightpaint
