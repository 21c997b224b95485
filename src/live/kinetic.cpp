#include "lightpaint/live/kinetic.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>
#include <thread>

#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/calibration/camera_formats.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/live/camera_plan.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/robot/obstacles.hpp"
#include "lightpaint/robot/sweep_json.hpp"

namespace lightpaint {

namespace {
using json = nlohmann::json;
namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180;

std::string mm_text(double m) {
  return format_text("%.0f mm", m * 1000);
}

// The lit part's duration: the exposure asked for, else the plan's speed.
double exposure_of(const PlanFile& plan, const SweepOptions& o) {
  if (o.exposure_s > 0) return o.exposure_s;
  double a = 0, b = 0;
  if (!lit_range(plan.stations, a, b) || !(plan.speed_m_s > 0)) return 0;
  return (b - a) / plan.speed_m_s;
}

}  // namespace

Pose kinetic_studio_display() {
  return parse_pose_mm("2400,0,1000,-1.2092,1.2092,-1.2092", "tv");
}

Pose default_camera_mount() {
  Pose T = Pose::Identity();
  T.translation() = Vec3d(0, 0, 0.25);
  return T;
}

CameraModel kinetic_lens(const std::string& camera_file, const std::string& image_size,
                         double focal_mm) {
  if (!camera_file.empty()) return read_camera_any(camera_file);
  const auto [w, h] = parse_image_size(image_size);
  const PinholeCamera p = full_frame_camera(w, h, focal_mm);  // checks the size and the lens
  return ideal_camera(p.width, p.height, p.fx);
}

KineticRig kinetic_rig(const fs::path& handeye, const std::optional<Pose>& display_pose,
                       const std::optional<Pose>& camera_mount, const CameraModel& camera) {
  if (handeye.empty() == !display_pose)
    throw InputError(
        "give where the display stands: --handeye handeye.json (a camera-on-robot calibration, "
        "lightpaint calibrate hand-eye --setup camera-on-robot) or --display-pose "
        "x,y,z,rx,ry,rz (mm, rad; its centre, base frame), not both");
  KineticRig rig;
  rig.camera = camera;
  if (!handeye.empty()) {
    const HandEyeFile he = read_hand_eye_file(handeye);
    if (he.setup != Setup::camera_on_robot)
      throw InputError("--handeye " + handeye.string() +
                       ": a display-on-robot calibration is for light painting (lightpaint "
                       "program PLAN --handeye); kinetic photography needs the camera on the "
                       "robot (calibrate hand-eye --setup camera-on-robot)");
    if (camera_mount)
      throw InputError("--mount: the camera's mount comes from " + handeye.string() +
                       "; leave --mount out");
    rig.T_ee_camera = he.T_ee_mounted;
    rig.T_base_display = he.T_base_fixed;
    rig.source = handeye.string();
  } else {
    rig.T_base_display = *display_pose;
    rig.T_ee_camera = camera_mount.value_or(default_camera_mount());
    rig.source = "--display-pose";
  }
  return rig;
}

KineticFigures kinetic_figures(const PlanFile& plan, const KineticRig& rig,
                               const Pose& T_model_camera, const KineticOptions& o,
                               std::vector<std::string>* problems) {
  KineticFigures f;
  const PinholeCamera cam = pinhole_camera(rig.camera);
  const double hw = plan.display.width_m / 2, hh = plan.display.height_m / 2;
  const Vec3d corners[4] = {{-hw, -hh, 0}, {hw, -hh, 0}, {hw, hh, 0}, {-hw, hh, 0}};
  f.min_fov_margin = std::numeric_limits<double>::infinity();
  f.min_display_distance_m = std::numeric_limits<double>::infinity();
  double worst_margin_s = 0, nearest_s = 0, behind_s = -1;
  Vec3d prev = Vec3d::Zero();
  for (std::size_t i = 0; i < plan.stations.size(); ++i) {
    const Station& st = plan.stations[i];
    const Pose T_display_camera = st.T_model_display.inverse() * T_model_camera;
    const Vec3d p = T_display_camera.translation();
    const Vec3d in_base = rig.T_base_display * p;
    if (i > 0) {
      const double step = (in_base - prev).norm();
      f.path_length_m += step;
      if (st.lit && plan.stations[i - 1].lit) f.lit_path_length_m += step;
    }
    prev = in_base;
    const Vec3d q(std::clamp(p.x(), -hw, hw), std::clamp(p.y(), -hh, hh), 0);
    if ((p - q).norm() < f.min_display_distance_m)
      f.min_display_distance_m = (p - q).norm(), nearest_s = st.s;
    if (!st.lit) continue;
    // The screen's light leaves towards -z of its frame: the camera must stand there.
    if (p.z() >= 0 && behind_s < 0) behind_s = st.s;
    const Pose T_camera_display = T_display_camera.inverse();
    for (const Vec3d& c : corners) {
      const Vec3d to_camera = p - c;
      f.largest_view_angle_deg =
          std::max(f.largest_view_angle_deg,
                   std::acos(std::clamp(-to_camera.z() / to_camera.norm(), -1.0, 1.0)) / kDeg);
      const Vec3d pc = T_camera_display * c;
      double margin = -1;
      if (pc.z() > 1e-6) {
        const double u = (cam.fx * pc.x() / pc.z() + cam.cx + 0.5) / cam.width;
        const double v = (cam.fy * pc.y() / pc.z() + cam.cy + 0.5) / cam.height;
        margin = std::min({u, 1 - u, v, 1 - v});
      }
      if (margin < f.min_fov_margin) f.min_fov_margin = margin, worst_margin_s = st.s;
    }
  }
  const double exposure = exposure_of(plan, o.sweep);
  f.lit_speed_m_s = exposure > 0 ? f.lit_path_length_m / exposure : 0;
  if (!problems) return f;
  if (behind_s >= 0)
    problems->push_back("the camera would see the back of the display " + mm_text(behind_s) +
                        " along the path: choose a viewpoint on the side the plan's display "
                        "faces (kinetic --view front, or let kinetic choose)");
  if (f.min_fov_margin < o.fov_margin)
    problems->push_back(format_text(
        "the display leaves the camera's view %s along the path (a corner %.1f%% of the image "
        "%s its edge, %.0f%% required): choose a farther viewpoint (kinetic --distance-factor, "
        "or let kinetic choose) or a wider lens (--camera, --focal-mm)",
        mm_text(worst_margin_s).c_str(), std::abs(f.min_fov_margin) * 100,
        f.min_fov_margin < 0 ? "beyond" : "inside", o.fov_margin * 100));
  if (f.min_display_distance_m < o.min_display_distance_m)
    problems->push_back("the camera would come within " + mm_text(f.min_display_distance_m) +
                        " of the display " + mm_text(nearest_s) + " along the path (at least " +
                        mm_text(o.min_display_distance_m) +
                        " kept, --min-display-distance): choose a farther viewpoint");
  return f;
}

namespace {

struct Candidate {
  KineticViewpoint v;
  Vec3d direction = Vec3d::Zero();  // from the model's centre to the camera, model frame
  double cost = 0;                  // how far from the viewpoint preferred (the sort key)
  bool view_ok = false, angle_ok = false, arm_checked = false;
};

struct Context {
  const URArm& arm;
  const PlanFile& plan;
  const KineticRig& rig;
  const KineticOptions& o;
  const std::vector<Vec3d>& points;
  PinholeCamera lens;
  Vec3d up = Vec3d::UnitZ(), centre = Vec3d::Zero();
};

std::string viewpoint_name(const Viewpoint& v) {
  return format_text("yaw %+.0f deg, pitch %+.0f deg, %.2fx the framing distance", v.yaw_rad / kDeg,
                     v.pitch_rad / kDeg, v.distance_factor);
}

// The flange must stay within the arm's reach: a bound (the wrist centre no farther from the
// shoulder than the arm's reach and shoulder offset) that skips hopeless viewpoints before the
// arm's motion is solved.
std::string reach_problem(const Context& x, const Pose& T_model_camera) {
  const Pose T_camera_ee = x.rig.T_ee_camera.inverse();
  const Vec3d shoulder(0, 0, x.arm.d1);
  for (const Station& st : x.plan.stations) {
    const Pose T_base_ee =
        x.rig.T_base_display * st.T_model_display.inverse() * T_model_camera * T_camera_ee;
    const Vec3d wrist = T_base_ee.translation() - x.arm.d6 * T_base_ee.linear().col(2);
    const double d = (wrist - shoulder).norm();
    if (d > x.arm.reach() + std::abs(x.arm.d4))
      return "out of reach: " + mm_text(st.s) + " along the path the camera's path takes the " +
             x.arm.name + "'s wrist " + mm_text(d) + " from its shoulder (at most " +
             mm_text(x.arm.reach() + std::abs(x.arm.d4)) +
             " with its shoulder offset): choose a nearer viewpoint, or move the display closer to "
             "the robot (--display-pose)";
  }
  return {};
}

Candidate make_candidate(const Context& x, std::string name, const Pose& T_model_camera,
                         const Viewpoint& vp) {
  Candidate c;
  c.v.name = std::move(name);
  c.v.viewpoint = vp;
  c.v.T_model_camera = T_model_camera;
  c.v.T_base_camera_virtual = x.plan.T_base_model * T_model_camera;
  c.v.figures = kinetic_figures(x.plan, x.rig, T_model_camera, x.o, &c.v.problems);
  const Vec3d d = T_model_camera.translation() - x.centre;
  c.v.figures.distance_m = d.norm();
  c.direction = d.normalized();
  c.view_ok = c.v.problems.empty();
  c.angle_ok = c.v.figures.largest_view_angle_deg <= x.o.max_view_angle_deg;
  if (c.view_ok)
    if (std::string r = reach_problem(x, T_model_camera); !r.empty())
      c.v.problems.push_back(std::move(r)), c.arm_checked = true;
  return c;
}

Candidate at_viewpoint(const Context& x, const Viewpoint& vp, std::string name) {
  PinholeCamera cam = x.lens;
  place_camera(cam, vp, x.points, x.plan.stations, x.up);
  return make_candidate(x, std::move(name), cam.T_model_camera, vp);
}

// How far a viewpoint is from the one preferred: the angle between their directions from the
// model's centre, plus 60 degrees per e-fold of distance.
double viewpoint_cost(const Candidate& c, const Candidate& preferred) {
  const double angle = std::acos(std::clamp(c.direction.dot(preferred.direction), -1.0, 1.0));
  return angle / kDeg + 60 * std::abs(std::log(c.v.figures.distance_m /
                                               std::max(preferred.v.figures.distance_m, 1e-9)));
}

// The viewpoints kinetic chooses from: turned about the vertical from -75 to 75 degrees, looking
// from 15 degrees below to 60 above, from the framing distance to five times it (a model much
// smaller than the display needs the distance that holds the display in view).
std::vector<Candidate> viewpoint_grid(const Context& x) {
  std::vector<Candidate> grid;
  for (int yaw = -75; yaw <= 75; yaw += 15)
    for (int pitch = -15; pitch <= 60; pitch += 15)
      for (double df : {1.0, 1.15, 1.3, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0}) {
        const Viewpoint vp{yaw * kDeg, pitch * kDeg, df};
        grid.push_back(at_viewpoint(x, vp, viewpoint_name(vp)));
      }
  return grid;
}

SweepInput sweep_input_for(const PlanFile& plan, const KineticRig& rig,
                           const Pose& T_model_camera) {
  SweepInput in;
  in.stations = plan.stations;
  in.T_base_model = plan.T_base_model;
  in.display = plan.display;
  in.plan_speed_m_s = plan.speed_m_s;
  in.mode = SweepMode::kinetic;
  in.T_ee_tool = rig.T_ee_camera;
  in.T_base_display_fixed = rig.T_base_display;
  in.T_base_camera_virtual = plan.T_base_model * T_model_camera;
  in.obstacles = rig.obstacles;
  return in;
}

// The arm's check of a viewpoint whose view is right, at `hz` (0: the controller's rate).
void check_arm(const Context& x, Candidate& c, double hz) {
  SweepOptions so = x.o.sweep;
  so.sample_hz = hz;
  c.v.sweep = plan_robot_sweep(x.arm, sweep_input_for(x.plan, x.rig, c.v.T_model_camera), so);
  c.v.problems = c.v.sweep.problems;
  c.arm_checked = true;
}

using Accept = std::function<bool(const Candidate&, const std::vector<std::size_t>& kept)>;

// Goes down `order` (indices into `all`, best first) checking each with the arm (the quick rate,
// two at a time, then the full rate) and keeps those `accept` takes, until `count` are kept.
std::vector<std::size_t> first_feasible(const Context& x, std::vector<Candidate>& all,
                                        const std::vector<std::size_t>& order, int count,
                                        const Accept& accept, int& checked) {
  std::vector<std::size_t> kept;
  const std::size_t workers = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 4);
  std::size_t done = 0;
  for (std::size_t i = 0; i < order.size() && static_cast<int>(kept.size()) < count;) {
    std::vector<std::size_t> batch;
    while (i < order.size() && batch.size() < workers) {
      Candidate& c = all[order[i++]];
      if (c.view_ok && !c.arm_checked && accept(c, kept)) batch.push_back(order[i - 1]);
      ++done;
    }
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex m;
    for (std::size_t k = 0; k < batch.size(); ++k)
      pool.emplace_back([&, k] {
        try {
          check_arm(x, all[batch[k]], x.o.search_hz);
        } catch (...) {
          std::lock_guard lock(m);
          failure = std::current_exception();
        }
      });
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
    checked += static_cast<int>(batch.size());
    for (std::size_t b : batch) {
      if (!all[b].v.feasible() || !accept(all[b], kept) || static_cast<int>(kept.size()) >= count)
        continue;
      check_arm(x, all[b], 0);  // the full rate: an acceleration peak the quick step misses
      if (all[b].v.feasible()) kept.push_back(b);
    }
    if (x.o.progress) x.o.progress(static_cast<int>(done), static_cast<int>(order.size()));
  }
  return kept;
}

// The grid's indices by their cost from `preferred`; with `prefer_angle`, those that see the
// display within the angle limit first.
std::vector<std::size_t> by_cost(std::vector<Candidate>& grid, const Candidate& preferred,
                                 bool prefer_angle) {
  std::vector<std::size_t> order(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    order[i] = i;
    grid[i].cost = viewpoint_cost(grid[i], preferred);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (prefer_angle && grid[a].angle_ok != grid[b].angle_ok) return grid[a].angle_ok;
    return grid[a].cost < grid[b].cost;
  });
  return order;
}

// When the plan's display turns, the camera swings by its distance for every radian: a hint to
// plan straight for kinetic photography.
std::string turn_hint(const PlanFile& plan, double distance_m) {
  const Station* first = nullptr;
  double turn = 0;
  for (const Station& st : plan.stations) {
    if (!st.lit) continue;
    if (!first) first = &st;
    turn = std::max(
        turn, rotation_angle_between(first->T_model_display.linear(), st.T_model_display.linear()));
  }
  if (turn < 10 * kDeg) return {};
  return format_text(
      "\nthe plan's display turns by %.0f degrees, which swings the camera by about %.0f mm at "
      "this distance: plan it for kinetic photography (plan --kinetic: the shortest straight "
      "sweep that fits the display)",
      turn / kDeg, turn * distance_m * 1000);
}

std::string pose_suggestion(const KineticViewpoint& v) {
  return "--virtual-camera-pose " + pose_mm_text(v.T_base_camera_virtual);
}

// The refusal of a viewpoint asked for, with the nearest one that works.
[[noreturn]] void refuse(const Context& x, const Candidate& asked, std::vector<Candidate>& grid,
                         int& checked) {
  std::string msg =
      "the camera cannot be taken through viewpoint " + asked.v.name + ", nothing was written:";
  for (const std::string& p : asked.v.problems) msg += "\n  - " + p;
  const std::vector<std::size_t> order = by_cost(grid, asked, false);
  const auto near = first_feasible(
      x, grid, order, 1, [](const Candidate&, const std::vector<std::size_t>&) { return true; },
      checked);
  if (near.empty()) {
    msg += "\nno viewpoint of the " + std::to_string(grid.size()) +
           " kinetic tries works with this display pose: move the display so the camera's path "
           "is within the arm's reach (--display-pose), or use a wider lens";
    msg += turn_hint(x.plan, asked.v.figures.distance_m);
  } else {
    const Candidate& c = grid[near.front()];
    const double angle = std::acos(std::clamp(c.direction.dot(asked.direction), -1.0, 1.0));
    msg += format_text(
        "\nthe nearest viewpoint that works: %s (%.0f mm from the model's centre, its direction "
        "%.0f deg from the one asked for): %s",
        c.v.name.c_str(), c.v.figures.distance_m * 1000, angle / kDeg,
        pose_suggestion(c.v).c_str());
  }
  throw InputError(msg);
}

}  // namespace

KineticPlan plan_kinetic(const URArm& arm, const PlanFile& plan, const Mesh& model,
                         const KineticRig& rig, const KineticOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  double a = 0, b = 0;
  if (!lit_range(plan.stations, a, b)) throw InputError("the plan has no lit part: re-plan it");
  if (o.viewpoints < 1 || o.viewpoints > 12)
    throw InputError("--viewpoints takes 1 to 12 viewpoints");
  Context x{arm, plan, rig, o, model.positions, pinhole_camera(rig.camera)};
  x.up = plan.T_base_model.linear().transpose() * Vec3d::UnitZ();
  AABB box;
  for (const Vec3d& p : model.positions) box.add(p);
  x.centre = box.center();

  KineticPlan k;
  k.exposure_s = exposure_of(plan, o.sweep);
  std::vector<Candidate> grid = viewpoint_grid(x);
  k.candidates = static_cast<int>(grid.size());
  for (const Candidate& c : grid) k.view_feasible += c.view_ok;

  // What was asked for: each honoured if the arm can follow it, else refused.
  std::vector<Candidate> asked;
  if (!(o.distance_factor >= 1 && o.distance_factor <= 10))
    throw InputError("--distance-factor must be from 1 (the framing distance) to 10");
  for (View v : o.views) {
    Viewpoint vp = named_viewpoint(v);
    vp.distance_factor = o.distance_factor;
    std::string name(to_string(v));
    if (o.distance_factor != 1)
      name += format_text(" at %.2fx the framing distance", o.distance_factor);
    asked.push_back(at_viewpoint(x, vp, name));
  }
  if (o.T_base_camera_virtual)
    asked.push_back(make_candidate(x, "virtual pose",
                                   plan.T_base_model.inverse() * *o.T_base_camera_virtual, {}));
  k.asked = asked.empty() ? o.viewpoints : static_cast<int>(asked.size());
  for (Candidate& c : asked) {
    if (c.view_ok && !c.arm_checked) {
      check_arm(x, c, o.search_hz);
      ++k.arm_checked;
      if (c.v.feasible()) check_arm(x, c, 0);
    }
    if (!c.v.feasible()) refuse(x, c, grid, k.arm_checked);
    k.viewpoints.push_back(std::move(c.v));
  }
  if (asked.empty()) {
    // The plan's own camera, when it was made for one, else three-quarter (preview's default).
    Candidate preferred =
        plan.camera
            ? make_candidate(x, "the plan's camera",
                             plan.T_base_model.inverse() * plan.camera->camera.T_base_camera, {})
            : at_viewpoint(x, named_viewpoint(View::three_quarter), "three-quarter");
    auto spread = [&](const Candidate& c, const std::vector<std::size_t>& kept) {
      for (std::size_t i : kept)
        if (std::acos(std::clamp(grid[i].direction.dot(c.direction), -1.0, 1.0)) / kDeg <
            o.min_separation_deg)
          return false;
      return true;
    };
    const std::vector<std::size_t> order = by_cost(grid, preferred, true);
    for (std::size_t i : first_feasible(x, grid, order, o.viewpoints, spread, k.arm_checked))
      k.viewpoints.push_back(grid[i].v);
    if (k.viewpoints.empty()) {
      // Say why the most preferred failed, and what would change it: the first with the display
      // in view, else the first.
      std::size_t shown = order.front();
      for (std::size_t i : order)
        if (grid[i].view_ok) {
          shown = i;
          break;
        }
      const Candidate& best = grid[shown];
      std::string msg = format_text(
          "no viewpoint lets the %s take the camera through this plan (%d tried, %d with the "
          "display in view and at its distance, %d checked with the arm); the preferred one, %s:",
          arm.name.c_str(), k.candidates, k.view_feasible, k.arm_checked, best.v.name.c_str());
      for (const std::string& p : best.v.problems) msg += "\n  - " + p;
      msg +=
          "\nmove the display so the camera's path is within the arm's reach "
          "(--display-pose), use a wider lens (--camera), or plan a smaller model (plan --size)";
      msg += turn_hint(plan, best.v.figures.distance_m);
      throw InputError(msg);
    }
  }
  k.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return k;
}

// ---- kinetic.json ----

namespace {

json pose_json(const Pose& T) {
  const auto m = row_major(T);
  return json(std::vector<double>(m.begin(), m.end()));
}

json figures_json(const KineticViewpoint& v) {
  const KineticFigures& f = v.figures;
  return {{"virtual_camera_pose", pose_mm_text(v.T_base_camera_virtual)},
          {"distance_mm", f.distance_m * 1000},
          {"path_length_mm", f.path_length_m * 1000},
          {"lit_path_length_mm", f.lit_path_length_m * 1000},
          {"lit_speed_mm_s", f.lit_speed_m_s * 1000},
          {"max_tcp_speed_mm_s", v.sweep.figures.max_tcp_speed_m_s * 1000},
          {"min_fov_margin_percent", f.min_fov_margin * 100},
          {"min_display_distance_mm", f.min_display_distance_m * 1000},
          {"largest_view_angle_deg", f.largest_view_angle_deg}};
}

const json& member(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": missing \"" + key + "\"");
  return j.at(key);
}

double member_number(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw InputError(where + ": \"" + key + "\" must be a number");
  return v.get<double>();
}

Pose member_pose(const json& j, const char* key, const std::string& where) {
  const json& v = member(j, key, where);
  std::vector<double> m;
  if (v.is_array())
    for (const json& e : v)
      if (e.is_number()) m.push_back(e.get<double>());
  if (m.size() != 16 || v.size() != 16)
    throw InputError(where + ": \"" + key + "\" must be 16 numbers (a 4x4 transform, metres)");
  return pose_from_row_major(m, where + ": " + key);
}

}  // namespace

std::string kinetic_to_json(const KineticPlan& k, const KineticRig& rig, const std::string& plan,
                            const std::string& robot, const SweepOptions& so) {
  json views = json::array();
  for (const KineticViewpoint& v : k.viewpoints)
    views.push_back({{"name", v.name},
                     {"yaw_deg", v.viewpoint.yaw_rad / kDeg},
                     {"pitch_deg", v.viewpoint.pitch_rad / kDeg},
                     {"distance_factor", v.viewpoint.distance_factor},
                     {"T_model_camera", pose_json(v.T_model_camera)},
                     {"figures", figures_json(v)}});
  json obstacles = json::array();
  for (const NamedBox& b : rig.obstacles)
    obstacles.push_back(
        {{"name", b.name},
         {"T_base_box", pose_json(b.box.T_frame_box)},
         {"half_extent_m", {b.box.half_extent.x(), b.box.half_extent.y(), b.box.half_extent.z()}}});
  const json j = {{"format", "lightpaint kinetic"},
                  {"version", 1},
                  {"plan", plan},
                  {"robot", robot},
                  {"exposure_s", k.exposure_s},
                  {"floor_mm", so.floor_m * 1000},
                  {"clearance_mm", so.clearance_m * 1000},
                  {"max_tcp_speed_mm_s", so.max_tcp_speed_m_s * 1000},
                  {"max_joint_accel_rad_s2", so.max_joint_accel_rad_s2},
                  {"max_joint_speed_fraction", so.max_joint_speed_fraction},
                  {"rig_source", rig.source},
                  {"T_base_display", pose_json(rig.T_base_display)},
                  {"T_ee_camera", pose_json(rig.T_ee_camera)},
                  {"camera", camera_model_json(rig.camera)},
                  {"obstacles", obstacles},
                  {"viewpoints", views}};
  return j.dump(2) + "\n";
}

bool is_kinetic_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  std::ifstream in(path);
  if (!in) return false;
  try {
    const json j = json::parse(in);
    return j.is_object() && j.value("format", "") == "lightpaint kinetic";
  } catch (const std::exception&) {  // not JSON, or not readable: not a kinetic file
    return false;
  }
}

KineticFile read_kinetic(const fs::path& path) {
  std::error_code ec;
  std::ifstream in(path);
  if (!in || !fs::is_regular_file(path, ec))
    throw InputError("cannot open the kinetic file " + path.string() + ": check the path");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string() + " is not valid JSON (" + e.what() + ")");
  }
  const std::string w = path.string();
  if (!j.is_object() || j.value("format", "") != "lightpaint kinetic")
    throw InputError(w +
                     ": not a kinetic file (\"format\": \"lightpaint kinetic\"); make one "
                     "with lightpaint kinetic PLAN");
  KineticFile f;
  const json& plan = member(j, "plan", w);
  if (!plan.is_string()) throw InputError(w + ": \"plan\" must be the plan file's path");
  f.plan_path = plan.get<std::string>();
  // As recorded (relative to where kinetic ran), else beside the kinetic file.
  if (!fs::exists(f.plan_path) && f.plan_path.is_relative() &&
      fs::exists(path.parent_path() / f.plan_path.filename()))
    f.plan_path = path.parent_path() / f.plan_path.filename();
  f.plan = read_plan(f.plan_path);
  const json& robot = member(j, "robot", w);
  if (!robot.is_string()) throw InputError(w + ": \"robot\" must be an arm's name");
  f.robot = robot.get<std::string>();
  f.exposure_s = member_number(j, "exposure_s", w);
  f.floor_m = member_number(j, "floor_mm", w) / 1000;
  f.clearance_m = member_number(j, "clearance_mm", w) / 1000;
  f.max_tcp_speed_m_s = j.value("max_tcp_speed_mm_s", 1000.0) / 1000;
  f.max_joint_accel_rad_s2 = j.value("max_joint_accel_rad_s2", 4.0);
  f.max_joint_speed_fraction = j.value("max_joint_speed_fraction", 0.9);
  if (!(f.exposure_s > 0) || !(f.clearance_m >= 0))
    throw InputError(w + ": exposure_s must be positive and clearance_mm not negative");
  if (!(f.max_tcp_speed_m_s > 0) || !(f.max_joint_accel_rad_s2 > 0) ||
      !(f.max_joint_speed_fraction > 0 && f.max_joint_speed_fraction <= 1))
    throw InputError(w + ": the arm's limits must be positive (a speed fraction at most 1)");
  f.rig.T_base_display = member_pose(j, "T_base_display", w);
  f.rig.T_ee_camera = member_pose(j, "T_ee_camera", w);
  f.rig.camera = camera_from_json(member(j, "camera", w), w + ": camera");
  f.rig.source = j.value("rig_source", std::string(w));
  if (j.contains("obstacles")) {
    const json& obs = j.at("obstacles");
    if (!obs.is_array()) throw InputError(w + ": \"obstacles\" must be an array");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string wi = w + ": obstacles[" + std::to_string(i) + "]";
      NamedBox b;
      b.name = obs[i].value("name", "obstacle");
      b.box.T_frame_box = member_pose(obs[i], "T_base_box", wi);
      const json& he = member(obs[i], "half_extent_m", wi);
      if (!he.is_array() || he.size() != 3 || !he[0].is_number() || !he[1].is_number() ||
          !he[2].is_number())
        throw InputError(wi + ": half_extent_m must be three numbers");
      b.box.half_extent = Vec3d(he[0].get<double>(), he[1].get<double>(), he[2].get<double>());
      f.rig.obstacles.push_back(b);
    }
  }
  const json& views = member(j, "viewpoints", w);
  if (!views.is_array() || views.empty())
    throw InputError(w + ": \"viewpoints\" must be a non-empty array");
  for (std::size_t i = 0; i < views.size(); ++i) {
    const std::string wi = w + ": viewpoints[" + std::to_string(i) + "]";
    f.viewpoints.push_back({views[i].value("name", "viewpoint " + std::to_string(i + 1)),
                            member_pose(views[i], "T_model_camera", wi)});
  }
  return f;
}

namespace {
// Viewpoint `index` (0-based) of the file, refused when it has none of that number.
const Pose& viewpoint_camera(const KineticFile& k, std::size_t index) {
  if (index >= k.viewpoints.size())
    throw InputError("--viewpoint " + std::to_string(index + 1) + ": the kinetic file has " +
                     std::to_string(k.viewpoints.size()) + " viewpoint(s)");
  return k.viewpoints[index].T_model_camera;
}
}  // namespace

SweepInput kinetic_sweep_input(const KineticFile& k, std::size_t index) {
  return sweep_input_for(k.plan, k.rig, viewpoint_camera(k, index));
}

Pose kinetic_virtual_camera(const KineticFile& k, std::size_t index) {
  return k.plan.T_base_model * viewpoint_camera(k, index);
}

void kinetic_photo_options(const KineticFile& k, std::size_t index, PhotoOptions& o) {
  const Pose T_base_virtual = kinetic_virtual_camera(k, index);
  o.camera = k.rig.camera;
  if (o.width > 0) {
    // A quick look at another size: the lens scaled to it (the same field of view).
    CameraModel& c = *o.camera;
    const double fw = static_cast<double>(o.width) / c.width;
    const int h = o.height > 0 ? o.height : static_cast<int>(std::lround(c.height * fw));
    const double fh = static_cast<double>(h) / c.height;
    c.K(0, 0) *= fw, c.K(0, 1) *= fw, c.K(1, 1) *= fw;
    c.K(0, 2) = (c.K(0, 2) + 0.5) * fw - 0.5;
    c.K(1, 2) = (c.K(1, 2) + 0.5) * fh - 0.5;
    c.width = o.width;
    c.height = h;
  }
  o.T_base_camera = T_base_virtual;
  o.view.reset();
  o.kinetic = LiveScene::Kinetic{k.rig.T_base_display, T_base_virtual};
  // The frames are view-compensated for the virtual camera, as the live display draws them.
  if (!o.view_compensation) o.view_compensation = true;
  // The moving camera's poses stand for the display poses of the equivalent light painting.
  for (LoggedPose& p : o.pose_log)
    p.T_base_tool =
        k.plan.T_base_model * kinetic_content_pose(p.T_base_tool, k.plan.T_base_model,
                                                   k.rig.T_base_display, T_base_virtual);
}

nlohmann::json kinetic_json(const KineticPlan& k, const URArm& arm) {
  json views = json::array();
  for (const KineticViewpoint& v : k.viewpoints) {
    json e = figures_json(v);
    e["name"] = v.name;
    e["yaw_deg"] = v.viewpoint.yaw_rad / kDeg;
    e["pitch_deg"] = v.viewpoint.pitch_rad / kDeg;
    e["distance_factor"] = v.viewpoint.distance_factor;
    e["sweep"] = sweep_json(v.sweep);
    views.push_back(e);
  }
  return {{"robot", arm.name},
          {"asked", k.asked},
          {"exposure_s", k.exposure_s},
          {"candidates", k.candidates},
          {"view_feasible", k.view_feasible},
          {"arm_checked", k.arm_checked},
          {"seconds", k.seconds},
          {"viewpoints", views}};
}

std::string kinetic_summary_text(const KineticPlan& k, const URArm& arm) {
  std::string s = format_text(
      "%zu viewpoint(s) the %s can take the camera through in %.1f s of exposure (%d tried, %d "
      "with the display in view, %d checked with the arm, %.1f s):\n",
      k.viewpoints.size(), arm.name.c_str(), k.exposure_s, k.candidates, k.view_feasible,
      k.arm_checked, k.seconds);
  if (static_cast<int>(k.viewpoints.size()) < k.asked)
    s += format_text("  only %zu of the %d asked for pass and stand 30 degrees apart\n",
                     k.viewpoints.size(), k.asked);
  for (std::size_t i = 0; i < k.viewpoints.size(); ++i) {
    const KineticViewpoint& v = k.viewpoints[i];
    const KineticFigures& f = v.figures;
    s += format_text(
        "  %zu. %s: %.0f mm from the model's centre\n"
        "     camera path %.0f mm (%.0f mm lit, %.1f mm/s; at most %.0f mm/s), display in view "
        "with %.1f%% to spare, nearest %.0f mm, seen at up to %.0f deg\n"
        "     clearance %.0f mm (%s), singularity margin %.2f\n",
        i + 1, v.name.c_str(), f.distance_m * 1000, f.path_length_m * 1000,
        f.lit_path_length_m * 1000, f.lit_speed_m_s * 1000,
        v.sweep.figures.max_tcp_speed_m_s * 1000, f.min_fov_margin * 100,
        f.min_display_distance_m * 1000, f.largest_view_angle_deg,
        v.sweep.figures.min_clearance.distance_m * 1000,
        (v.sweep.figures.min_clearance.a + " to " + v.sweep.figures.min_clearance.b).c_str(),
        v.sweep.figures.min_singularity_margin);
  }
  return s;
}

}  // namespace lightpaint
