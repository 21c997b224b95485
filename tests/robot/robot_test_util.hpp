#pragma once
// Shared set-ups of the robot tests: a small plan along an arc, the display's mount, the
// simulated controller on free ports.
#include <numbers>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint::test {

/// A tube bent along a half circle, planned small and quickly: a curved sweep (the display
/// turns along it) of about 3 s.
inline Plan arc_plan(double exposure_s = 4, Eigen::Vector3d position = {0.6, 0.15, 0.35}) {
  std::vector<Vec3d> pts;
  for (int i = 0; i <= 40; ++i) {
    const double a = std::numbers::pi * 0.35 * i / 40;
    pts.emplace_back(100 * std::cos(a), 100 * std::sin(a), 0);
  }
  PlanOptions o;
  o.proxy.max_triangles = 2500;
  o.optimize_evaluations = 20;
  o.size_m = 0.12;
  o.exposure_s = exposure_s;
  o.model_position_m = position;
  return plan_sweep(shapes::tube(pts, 12, 16), o);
}

/// The display 40 mm in front of the flange, its screen facing away from it.
inline Pose display_mount() {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi, Vec3d::UnitX()).toRotationMatrix();
  T.translation() = Vec3d(0, 0, 0.04);
  return T;
}

inline SweepInput sweep_input(const Plan& plan) {
  SweepInput in;
  in.stations = plan.stations;
  in.T_base_model = plan.T_base_model;
  in.display = plan.display;
  in.plan_speed_m_s = plan.speed_m_s;
  in.T_ee_tool = display_mount();
  return in;
}

/// The end-to-end tests check following and timing, not the acceleration limit (a test of its
/// own): the plan's path has a curvature step where its straight extensions join the fitted
/// curve, which spikes the wrist's acceleration over one station interval (docs/robot.md).
inline SweepOptions e2e_options() {
  SweepOptions o;
  o.max_joint_accel_rad_s2 = 40;
  return o;
}

inline Sweep sweep_for(const Plan& plan, const std::string& arm, SweepOptions o = e2e_options()) {
  return plan_robot_sweep(ur_arm(arm), sweep_input(plan), o);
}

inline SimRobotOptions sim_options(const std::string& arm) {
  SimRobotOptions o;
  o.arm = arm;
  o.rtde_port = o.script_port = o.dashboard_port = 0;
  return o;
}

}  // namespace lightpaint::test
