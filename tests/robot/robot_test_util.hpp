#pragma once
// Shared set-ups of the robot tests: a small plan along an arc, the display's mount, the
// simulated controller on free ports.
#include <numbers>
#include <string>
#include <vector>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "lightpaint/robot/sweep.hpp"
#include "lightpaint/robot/urscript_program.hpp"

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

/// A URScript host that is an ideal arm: what a program commands, period by period, with no
/// servo filter and no limits (the simulator's tests check those). movej jumps to its target,
/// servoj sets the joints to its target for each of its periods, speedj integrates its speeds;
/// every period's joints and register 24 are kept, with every call's name.
class IdealArm : public urscript::Host {
 public:
  explicit IdealArm(double period_s) : dt(period_s) {}
  struct Period {
    Joints q{};
    int reg24 = 0;
  };
  double dt;
  Joints q{};
  int reg24 = 0;
  std::vector<Period> periods;
  std::vector<std::string> calls;
  std::vector<int> register_writes;
  std::vector<Joints> servo_targets;
  std::vector<double> servo_t;
  URPose tcp{};

  void at_line(int) override {}
  urscript::Value call(std::string_view f, std::vector<urscript::Value>& a, int) override {
    calls.emplace_back(f);
    auto six = [](const urscript::Value& v) {
      Joints j{};
      const auto n = v.numbers();
      for (std::size_t i = 0; i < 6 && i < n.size(); ++i) j[i] = n[i];
      return j;
    };
    auto periods_of = [&](const urscript::Value& t) {
      return t.kind == urscript::Value::Kind::none ? 1L : std::max(1L, std::lround(t.x / dt));
    };
    if (f == "write_output_integer_register") {
      register_writes.push_back(static_cast<int>(a[1].x));
      if (a[0].x == 24) reg24 = static_cast<int>(a[1].x);
    } else if (f == "set_tcp") {
      tcp = six(a[0]);
    } else if (f == "movej") {
      q = six(a[0]);
      tick();
    } else if (f == "servoj") {
      servo_targets.push_back(six(a[0]));
      servo_t.push_back(a[3].x);
      for (long n = periods_of(a[3]); n > 0; --n) q = six(a[0]), tick();
    } else if (f == "speedj") {
      const Joints v = six(a[0]);
      for (long n = periods_of(a[2]); n > 0; --n) {
        for (int i = 0; i < 6; ++i) q[i] += v[i] * dt;
        tick();
      }
    } else if (f == "sleep") {
      for (long n = std::lround(a[0].x / dt); n > 0; --n) tick();
    } else if (f == "get_target_joint_positions" || f == "get_actual_joint_positions") {
      return urscript::Value::list({q.begin(), q.end()});
    } else if (f == "get_steptime") {
      return urscript::Value::number(dt);
    }
    return {};
  }
  void tick() { periods.push_back({q, reg24}); }
};

/// Compiles and runs a program on an IdealArm; fails the test on an error.
inline IdealArm run_ideal(const std::string& text, double period_s) {
  IdealArm arm(period_s);
  urscript::Program p;
  urscript::CompileError e;
  if (!urscript::parse_program(text, p, e))
    throw std::runtime_error("line " + std::to_string(e.line) + ": " + e.message);
  urscript::run(p, arm);
  return arm;
}

}  // namespace lightpaint::test
