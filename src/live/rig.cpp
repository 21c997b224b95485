#include "lightpaint/live/rig.hpp"

#include <cmath>
#include <numbers>

#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/live/kinetic.hpp"
#include "lightpaint/robot/obstacles.hpp"
#include "lightpaint/robot/sweep_json.hpp"

namespace lightpaint {
namespace {

// What the robot needs of a plan (Plan, or PlanFile as read back): its stations, placement,
// display and speed.
template <class P>
SweepInput plan_input(const P& plan) {
  SweepInput in;
  in.stations = plan.stations;
  in.T_base_model = plan.T_base_model;
  in.display = plan.display;
  in.plan_speed_m_s = plan.speed_m_s;
  return in;
}

}  // namespace

std::string kinetic_first(const std::filesystem::path& handeye) {
  return "kinetic photography (" + handeye.string() +
         " is camera-on-robot): choose its viewpoint first, lightpaint kinetic PLAN --handeye " +
         handeye.string() +
         " (the camera's path the arm can follow, the display in view), then give the kinetic "
         "file it writes instead of the plan";
}

SweepInput sweep_input(const PlanFile& plan, const RigSetup& rig) {
  if (rig.handeye.empty() == !rig.T_ee_display)
    throw InputError(
        "give the display's (camera's) mount on the flange: --handeye handeye.json "
        "(from lightpaint calibrate hand-eye) or --mount x,y,z,rx,ry,rz");
  SweepInput in = plan_input(plan);
  in.T_base_camera = rig.T_base_camera;
  if (rig.T_ee_display) {
    in.T_ee_tool = *rig.T_ee_display;
  } else {
    const HandEyeFile he = read_hand_eye_file(rig.handeye);
    in.T_ee_tool = he.T_ee_mounted;
    if (he.setup == Setup::camera_on_robot) throw InputError(kinetic_first(rig.handeye));
    if (!rig.T_base_camera) {
      in.T_base_camera = he.T_base_fixed;  // the fixed camera of the calibration: an obstacle
    }
  }
  if (!rig.obstacles.empty()) in.obstacles = read_obstacles(rig.obstacles);
  return in;
}

SweepInput program_input(const std::filesystem::path& path, const RigSetup& rig,
                         std::size_t viewpoint, SweepOptions& o, std::string& robot) {
  if (!is_kinetic_file(path)) {
    if (robot.empty()) robot = "ur10";
    return sweep_input(read_plan(path), rig);
  }
  if (!rig.handeye.empty() || rig.T_ee_display || rig.T_base_camera || !rig.obstacles.empty())
    throw InputError(path.string() +
                     " is a kinetic file: it holds the rig (the display, the camera's mount, the "
                     "viewpoint, the obstacles); leave out --handeye, --mount, --camera-pose and "
                     "--obstacles, or make it again with lightpaint kinetic");
  const KineticFile k = read_kinetic(path);
  if (robot.empty()) robot = k.robot;
  if (!(o.exposure_s > 0)) o.exposure_s = k.exposure_s;
  o.floor_m = std::max(o.floor_m, k.floor_m);
  o.clearance_m = std::max(o.clearance_m, k.clearance_m);
  o.max_tcp_speed_m_s = std::min(o.max_tcp_speed_m_s, k.max_tcp_speed_m_s);
  o.max_joint_accel_rad_s2 = std::min(o.max_joint_accel_rad_s2, k.max_joint_accel_rad_s2);
  o.max_joint_speed_fraction = std::min(o.max_joint_speed_fraction, k.max_joint_speed_fraction);
  return kinetic_sweep_input(k, viewpoint);
}

std::optional<FollowFigures> follow_file(const std::vector<rtde::RobotState>& samples,
                                         const std::filesystem::path& path, std::size_t viewpoint) {
  if (!is_kinetic_file(path)) {
    const PlanFile plan = read_plan(path);
    return follow_stations(samples, plan.stations, plan.T_base_model, plan.speed_m_s);
  }
  const KineticFile k = read_kinetic(path);
  const SweepInput in = kinetic_sweep_input(k, viewpoint);
  double lit_start = 0, lit_end = 0;
  lit_range(in.stations, lit_start, lit_end);
  return follow_figures(samples,
                        kinetic_camera_path(in.stations, in.T_base_model, in.T_base_display_fixed,
                                            in.T_base_camera_virtual),
                        lit_start, lit_end, k.plan.speed_m_s);
}

PlacementChoice place_for_arm(Plan& plan, const URArm& arm, const Pose& T_ee_display,
                              const Vec3d& position, bool search,
                              const std::function<void(int, int)>& progress) {
  SweepInput in = plan_input(plan);
  in.T_ee_tool = T_ee_display;
  const std::vector<Vec3d> places =
      search ? placement_candidates(arm, position, plan.obb.half_extent.norm())
             : std::vector<Vec3d>{position};
  const PlacementChoice h =
      choose_placement(arm, in, position, places, SweepOptions{}, 24, 50, progress);
  plan.T_base_model = h.T_base_model;
  plan.heading_rad = std::remainder(plan.heading_rad + h.heading_rad, 2 * std::numbers::pi);
  plan.notes.push_back(placement_note(h, arm.name, plan.heading_rad));
  return h;
}

}  // namespace lightpaint
