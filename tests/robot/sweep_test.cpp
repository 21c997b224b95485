// The sweep's timing and checks, and the programs written from it: the lit part at constant
// speed, every command within the arm's limits, and refusals that say what to change.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/robot/placement.hpp"
#include "lightpaint/robot/sweep_json.hpp"
#include "lightpaint/robot/urscript.hpp"
#include "lightpaint/robot/urscript_program.hpp"
#include "robot_test_util.hpp"

namespace lightpaint {
namespace {
constexpr double kPi = std::numbers::pi;

const Plan& arc() {
  static const Plan p = test::arc_plan();
  return p;
}

bool mentions(const Sweep& sw, const std::string& word) {
  for (const std::string& p : sw.problems)
    if (p.find(word) != std::string::npos) return true;
  return false;
}

std::string all_problems(const Sweep& sw) {
  std::string s;
  for (const std::string& p : sw.problems) s += p + "\n";
  return s;
}

TEST(Sweep, the_lit_part_runs_at_constant_speed_and_the_ends_at_rest) {
  const Sweep sw = test::sweep_for(arc(), "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << all_problems(sw);
  const auto& x = sw.samples;
  const double v = sw.figures.lit_speed_m_s;
  EXPECT_NEAR(v, arc().speed_m_s, 1e-12);
  // The lit part runs from the first lit station to the last: within a frame of the exposure.
  EXPECT_NEAR(sw.figures.lit_duration_s, 4, 1.0 / arc().fps + 1e-9);
  EXPECT_DOUBLE_EQ(x.front().s, arc().stations.front().s);
  EXPECT_NEAR(x.back().s, arc().stations.back().s, 1e-12);
  std::size_t lit = 0;
  for (std::size_t k = 1; k < x.size(); ++k) {
    EXPECT_GE(x[k].s, x[k - 1].s);
    if (x[k].lit && x[k - 1].lit) {
      EXPECT_NEAR((x[k].s - x[k - 1].s) / sw.sample_dt, v, 1e-9);
      ++lit;
    }
  }
  EXPECT_NEAR(static_cast<double>(lit) * sw.sample_dt, sw.figures.lit_duration_s, 2 * sw.sample_dt);
  // From rest and to rest.
  EXPECT_LT((x[1].s - x[0].s) / sw.sample_dt, 0.01 * v);
  EXPECT_LT((x.back().s - x[x.size() - 2].s) / sw.sample_dt, 0.01 * v);
  // Every sample's joints put the display where the path says.
  for (std::size_t k = 0; k < x.size(); k += 37) {
    const Pose T = forward_kinematics(sw.arm, x[k].q) * sw.T_ee_tool;
    EXPECT_LT((T.translation() - x[k].T_base_tool.translation()).norm(), 1e-9);
  }
  EXPECT_TRUE(sw.figures.reachable);
  EXPECT_GT(sw.figures.min_singularity_margin, 0.05);
}

TEST(Sweep, an_exposure_sets_the_speed_and_a_slow_dry_run_divides_it) {
  SweepOptions o = test::e2e_options();
  o.exposure_s = 8;
  const Sweep sw = test::sweep_for(arc(), "ur10", o);
  EXPECT_NEAR(sw.figures.lit_duration_s, 8, 1e-9);
  o.slow_factor = 0.5;
  const Sweep slow = test::sweep_for(arc(), "ur10", o);
  EXPECT_NEAR(slow.figures.lit_duration_s, 16, 1e-9);
  EXPECT_NEAR(slow.figures.max_tcp_speed_m_s, sw.figures.max_tcp_speed_m_s / 2, 1e-3);
}

TEST(Sweep, servoj_program_stays_within_the_limits_and_marks_the_lit_part) {
  const Sweep sw = test::sweep_for(arc(), "ur10");
  ASSERT_TRUE(sw.problems.empty()) << all_problems(sw);
  ScriptOptions o;
  o.strategy = ScriptStrategy::servoj;
  const Script s = write_urscript(sw, o);
  EXPECT_EQ(s.motion_commands, sw.samples.size() - 1 + 1);  // and the movej
  const test::IdealArm run = test::run_ideal(s.text, sw.sample_dt);
  ASSERT_EQ(run.servo_targets.size(), sw.samples.size() - 1);
  Joints prev = sw.samples.front().q;
  for (std::size_t k = 0; k < run.servo_targets.size(); ++k) {
    const Joints& q = run.servo_targets[k];
    for (int i = 0; i < 6; ++i) {
      ASSERT_LE(std::abs(q[i] - prev[i]) / run.servo_t[k], 0.9 * sw.arm.max_speed[i] + 1e-6);
      ASSERT_LE(std::abs(q[i]), 2 * kPi);
    }
    prev = q;
  }
  const Pose T = pose_from_ur(run.tcp);
  EXPECT_LT((T.translation() - test::display_mount().translation()).norm(), 1e-6);
  EXPECT_EQ(run.register_writes, (std::vector<int>{kIdle, kRunUp, kLit, kRunUp, kIdle}));
  // The register follows the targets by servoj's lag: it says lit that many periods after the
  // first lit target, when the arm gets there.
  EXPECT_EQ(s.register_lag_periods,
            std::lround(servoj_lag_s(0.1, 300, 1 / sw.arm.controller_hz) / sw.sample_dt));
  std::size_t first_lit_target = 0, first_lit_register = 0;
  while (!sw.samples[first_lit_target].lit) ++first_lit_target;
  // The periods: movej's, the half second's settling, then one per servoj.
  const std::size_t first_servo = 1 + static_cast<std::size_t>(std::lround(0.5 / sw.sample_dt));
  while (run.periods[first_servo + first_lit_register].reg24 != kLit) ++first_lit_register;
  EXPECT_EQ(static_cast<long>(first_lit_register) + 1 - static_cast<long>(first_lit_target),
            s.register_lag_periods);

  ScriptOptions dry = o;
  dry.dry_run = true;
  const Script d = write_urscript(sw, dry);
  const test::IdealArm dry_run = test::run_ideal(d.text, sw.sample_dt);
  EXPECT_EQ(dry_run.register_writes, (std::vector<int>{kIdle, kDryRun, kDryRun, kDryRun, kIdle}));
}

TEST(Sweep, spline_program_is_small_and_plays_the_plan_within_its_tolerance) {
  for (const char* arm_name : {"ur10", "ur10e"}) {
    const Sweep sw = test::sweep_for(arc(), arm_name);
    ASSERT_TRUE(sw.problems.empty()) << all_problems(sw);
    ScriptOptions o;
    o.payload = Payload{0.982, Vec3d(0, 0, 0.03)};
    const Script s = write_urscript(sw, o);
    EXPECT_EQ(s.strategy, ScriptStrategy::spline);
    EXPECT_EQ(s.motion_commands, 2u) << "movej and the player's speedj";
    EXPECT_GT(s.segments, 2u);
    EXPECT_LT(s.lines, 60 + s.segments);
    EXPECT_LE(s.fit_error_mm, 0.025 + 1e-9);
    EXPECT_LE(s.fit_error_deg, 0.01 + 1e-9);
    EXPECT_LE(s.spline_max_joint_speed_fraction, 0.9 * 1.01);
    EXPECT_NE(s.text.find("set_payload(0.9820, [0.00000, 0.00000, 0.03000])"), std::string::npos);
    // Run on an ideal arm, the program puts the display on the plan's pose at every period.
    const test::IdealArm run = test::run_ideal(s.text, 1 / sw.arm.controller_hz);
    const std::size_t settle = 1 + static_cast<std::size_t>(std::lround(0.5 / sw.sample_dt));
    ASSERT_GE(run.periods.size(), settle + sw.samples.size() - 1);
    double worst_mm = 0, worst_deg = 0;
    std::size_t first_lit = 0, last_lit = 0;
    for (std::size_t k = 1; k < sw.samples.size(); ++k) {
      const test::IdealArm::Period& p = run.periods[settle + k - 1];
      const Pose T = forward_kinematics(sw.arm, p.q) * sw.T_ee_tool;
      worst_mm = std::max(
          worst_mm, 1000 * (T.translation() - sw.samples[k].T_base_tool.translation()).norm());
      worst_deg = std::max(
          worst_deg,
          rotation_angle_between(T.linear(), sw.samples[k].T_base_tool.linear()) * 180 / kPi);
      if (p.reg24 == kLit && !first_lit) first_lit = k;
      if (p.reg24 == kLit) last_lit = k;
    }
    EXPECT_LE(worst_mm, 0.025 + 1e-6) << arm_name;
    EXPECT_LE(worst_deg, 0.01 + 1e-6) << arm_name;
    // The register turns lit with the period that puts the arm on the first lit sample, and
    // back with the one that puts it past the last.
    std::size_t lit0 = 0, lit1 = 0;
    for (std::size_t k = 0; k < sw.samples.size(); ++k) {
      if (sw.samples[k].lit && lit0 == 0) lit0 = k;
      if (sw.samples[k].lit) lit1 = k;
    }
    EXPECT_EQ(first_lit, lit0);
    EXPECT_EQ(last_lit, lit1);
    EXPECT_EQ(run.register_writes, (std::vector<int>{kIdle, kRunUp, kLit, kRunUp, kIdle}));
    // The timing header says when the light comes: the ideal arm's periods from register 1 on.
    const std::size_t at = s.text.find("run_up_s=");
    ASSERT_NE(at, std::string::npos);
    EXPECT_NEAR(std::stod(s.text.substr(at + 9, 12)),
                static_cast<double>(first_lit - 1) * sw.sample_dt, 1e-9);
  }
}

TEST(Sweep, spline_program_size_does_not_grow_with_the_controllers_rate) {
  const Sweep at125 = test::sweep_for(arc(), "ur10");
  SweepOptions o = test::e2e_options();
  o.sample_hz = 500;
  const Sweep at500 = plan_robot_sweep(ur_arm("ur10e"), test::sweep_input(arc()), o);
  const Script a = write_urscript(at125, {}), b = write_urscript(at500, {});
  ScriptOptions servo;
  servo.strategy = ScriptStrategy::servoj;
  const Script c = write_urscript(at500, servo);
  EXPECT_LT(std::abs(static_cast<double>(a.segments) - static_cast<double>(b.segments)),
            0.5 * static_cast<double>(a.segments) + 2);
  EXPECT_GT(c.lines, 4 * b.lines);
}

TEST(Sweep, a_payload_over_the_arms_rating_is_refused) {
  const Sweep sw = test::sweep_for(arc(), "ur5e");
  ScriptOptions o;
  o.payload = Payload{5.5, Vec3d(0, 0, 0.03)};
  try {
    write_urscript(sw, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rated 5.00 kg"), std::string::npos) << e.what();
  }
}

TEST(Sweep, movep_program_blends_short_of_overlap_and_within_the_path) {
  const Sweep sw = test::sweep_for(arc(), "ur10e");
  ScriptOptions o;
  o.strategy = ScriptStrategy::movep;
  const Script s = write_urscript(sw, o);
  ASSERT_GT(s.waypoints.size(), 3u);
  for (std::size_t k = 1; k + 1 < s.waypoints.size(); ++k) {
    const double a =
        (s.waypoints[k].T_base_tool.translation() - s.waypoints[k - 1].T_base_tool.translation())
            .norm();
    const double b =
        (s.waypoints[k + 1].T_base_tool.translation() - s.waypoints[k].T_base_tool.translation())
            .norm();
    EXPECT_LT(s.waypoints[k].blend_m, 0.5 * std::min(a, b));
    EXPECT_GT(s.waypoints[k].blend_m, 0);
  }
  EXPECT_EQ(s.waypoints.back().blend_m, 0);  // stops at the end
  // Every station lies within the tolerance of the waypoint chords.
  for (const Station& st : arc().stations) {
    const Pose P = arc().T_base_model * st.T_model_display;
    std::size_t k = 1;
    while (k + 1 < s.waypoints.size() && s.waypoints[k].s < st.s) ++k;
    const Waypoint &a = s.waypoints[k - 1], &b = s.waypoints[k];
    const Pose Q = interpolate(a.T_base_tool, b.T_base_tool, (st.s - a.s) / (b.s - a.s));
    EXPECT_LT((P.translation() - Q.translation()).norm(), o.movep_tolerance_m + 1e-9);
  }
  // movep's acceleration reaches the speed within the run-up.
  EXPECT_LE(sw.figures.lit_speed_m_s * sw.figures.lit_speed_m_s / (2 * s.movep_accel_m_s2),
            sw.figures.lit_start_s_m - sw.path.start());
}

TEST(Sweep, a_path_out_of_reach_is_refused_with_what_to_change) {
  const Plan far = test::arc_plan(4, {1.6, 0.0, 0.3});
  const Sweep sw = test::sweep_for(far, "ur5e");
  EXPECT_FALSE(sw.figures.reachable);
  ASSERT_TRUE(mentions(sw, "out of reach")) << all_problems(sw);
  EXPECT_TRUE(mentions(sw, "closer"));
  EXPECT_THROW(require_feasible(sw), InputError);
  EXPECT_THROW(write_urscript(sw, ScriptOptions{}), InputError);
}

TEST(Sweep, a_path_too_fast_is_refused_and_the_suggested_exposure_is_enough) {
  SweepOptions o = test::e2e_options();
  o.exposure_s = 0.2;  // 130 mm in 0.2 s
  const Sweep fast = test::sweep_for(arc(), "ur10", o);
  ASSERT_TRUE(mentions(fast, "--exposure")) << all_problems(fast);
  EXPECT_TRUE(mentions(fast, "too fast") || mentions(fast, "mm/s"));
  // Take the suggestion of the speed problem.
  double suggested = 0;
  for (const std::string& p : fast.problems)
    if (p.find("too fast") != std::string::npos)
      suggested = std::stod(p.substr(p.find("--exposure ") + 11));
  ASSERT_GT(suggested, 0.2);
  o.exposure_s = suggested;
  const Sweep ok = test::sweep_for(arc(), "ur10", o);
  EXPECT_FALSE(mentions(ok, "too fast")) << all_problems(ok);
  EXPECT_LE(ok.figures.max_joint_speed_fraction, 0.9);
}

TEST(Sweep, joint_acceleration_over_the_limit_is_refused) {
  SweepOptions o;  // the default 4 rad/s2
  o.exposure_s = 1.5;
  const Sweep sw = test::sweep_for(arc(), "ur10e", o);
  ASSERT_TRUE(mentions(sw, "accelerate")) << all_problems(sw);
}

/// A straight sweep of the flange through the pose of a given joint state, orientation fixed.
SweepInput straight_through(const URArm& arm, const Joints& q, const Vec3d& dir, double half_m) {
  const Pose T = forward_kinematics(arm, q) * test::display_mount();
  SweepInput in;
  in.display = display_preset("ipad-pro-12.9");
  in.T_ee_tool = test::display_mount();
  in.plan_speed_m_s = 0.02;
  const int n = 200;
  for (int k = 0; k <= n; ++k) {
    Station st;
    st.s = 2 * half_m * k / n;
    st.lit = k > 20 && k < n - 20;
    st.T_model_display = T;
    st.T_model_display.translation() += (st.s - half_m) * dir;
    in.stations.push_back(st);
  }
  return in;
}

TEST(Sweep, a_path_through_the_elbow_singularity_is_refused) {
  // The arm nearly stretched out (elbow 1 degree from straight) in the middle of the sweep: every
  // branch of the inverse kinematics is (the elbow's reach does not depend on the shoulder side).
  const URArm& arm = ur_arm("ur10");
  const Joints q{0.2, -1.0, 0.02, -1.9, -1.2, 0.3};
  const Pose F = forward_kinematics(arm, q);
  const Sweep sw = plan_robot_sweep(arm, straight_through(arm, q, F.linear().col(0), 0.03), {});
  ASSERT_TRUE(mentions(sw, "singularity") || mentions(sw, "out of reach")) << all_problems(sw);
  EXPECT_THROW(require_feasible(sw), InputError);
  // The same sweep with the elbow well bent is fine.
  const Joints bent{0.2, -1.0, 1.2, -1.9, -1.2, 0.3};
  const Pose G = forward_kinematics(arm, bent);
  SweepOptions o;
  o.exposure_s = 10;
  const Sweep ok = plan_robot_sweep(arm, straight_through(arm, bent, G.linear().col(0), 0.03), o);
  EXPECT_TRUE(ok.problems.empty()) << all_problems(ok);
}

TEST(Sweep, a_path_over_the_base_axis_is_refused_as_the_shoulder_singularity) {
  const URArm& arm = ur_arm("ur5e");
  // A pose with the wrist centre near the base axis, swept across it.
  Joints q{0.0, -2.0, 1.3, -1.0, -1.57, 0.0};
  const Pose F = forward_kinematics(arm, q);
  const Vec3d p05 = F.translation() - arm.d6 * F.linear().col(2);
  // Move the sweep so its middle is where the wrist centre is d4 from the axis (singular).
  const Vec3d radial = Vec3d(p05.x(), p05.y(), 0).normalized();
  SweepInput in = straight_through(arm, q, radial, 0.08);
  const double r = std::hypot(p05.x(), p05.y());
  const double shift = std::sqrt(std::max(0.0, r * r - arm.d4 * arm.d4));
  for (Station& st : in.stations) st.T_model_display.translation() -= radial * (shift * 0.98);
  const Sweep sw = plan_robot_sweep(arm, in, {});
  EXPECT_FALSE(sw.problems.empty());
  EXPECT_TRUE(mentions(sw, "singularity") || mentions(sw, "no continuous") ||
              mentions(sw, "out of reach"))
      << all_problems(sw);
}

TEST(Sweep, a_display_below_the_floor_is_refused) {
  const Plan low = test::arc_plan(4, {0.6, 0.15, 0.02});
  const Sweep sw = test::sweep_for(low, "ur10");
  ASSERT_TRUE(mentions(sw, "floor")) << all_problems(sw);
  SweepOptions o = test::e2e_options();
  o.floor_m = -1;
  EXPECT_FALSE(mentions(test::sweep_for(low, "ur10", o), "floor"));
}

TEST(Sweep, spinning_the_display_beyond_the_wrist_range_is_refused) {
  const URArm& arm = ur_arm("ur10");
  SweepInput in = straight_through(arm, {0.2, -1.3, 1.6, -1.9, -1.2, 0.3}, Vec3d::UnitZ(), 0.05);
  // Turn the display 2.2 turns about its normal along the path: wrist 3 would need 792 degrees.
  for (Station& st : in.stations)
    st.T_model_display.linear() =
        st.T_model_display.linear() *
        Eigen::AngleAxisd(2.2 * 2 * kPi * st.s / 0.1, Vec3d::UnitZ()).toRotationMatrix();
  SweepOptions o;
  o.max_joint_accel_rad_s2 = 1e3;
  o.exposure_s = 60;
  const Sweep sw = plan_robot_sweep(arm, in, o);
  ASSERT_TRUE(mentions(sw, "joint 6 would turn")) << all_problems(sw);
}

TEST(Sweep, kinetic_mode_moves_the_camera_so_the_relative_pose_is_the_light_paintings) {
  const Plan& p = arc();
  SweepInput in = test::sweep_input(p);
  in.mode = SweepMode::kinetic;
  in.T_base_display_fixed = Pose::Identity();
  in.T_base_display_fixed.translation() = Vec3d(0.5, -0.3, 0.4);
  in.T_base_camera_virtual = Pose::Identity();
  in.T_base_camera_virtual.linear() = Eigen::AngleAxisd(kPi / 2, Vec3d::UnitY()).toRotationMatrix();
  in.T_base_camera_virtual.translation() = Vec3d(0.1, 0.15, 0.35);
  SweepOptions o = test::e2e_options();
  o.floor_m = -10;
  const Sweep sw = plan_robot_sweep(ur_arm("ur10e"), in, o);
  for (std::size_t k = 0; k < p.stations.size(); k += 25) {
    const Pose cam = sw.path.poses()[k];
    // camera-to-display in kinetic = camera-to-display in light painting
    const Pose kinetic = cam.inverse() * in.T_base_display_fixed;
    const Pose painting =
        in.T_base_camera_virtual.inverse() * p.T_base_model * p.stations[k].T_model_display;
    EXPECT_LT((kinetic.translation() - painting.translation()).norm(), 1e-12);
    EXPECT_LT(rotation_angle_between(kinetic.linear(), painting.linear()), 1e-12);
  }
}

TEST(Sweep, the_programs_clock_matches_the_plans_at_the_end_of_the_sweep) {
  // Lit station i is shown i / fps after the first: the sampled motion passes the last lit
  // station (N - 1) / fps after the first, and the display is lit for N / fps, each to within
  // one servo period.
  const Plan& plan = arc();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << all_problems(sw);
  std::vector<double> lit_s;
  for (const Station& st : plan.stations)
    if (st.lit) lit_s.push_back(st.s);
  ASSERT_GT(lit_s.size(), 10u);
  const double N = static_cast<double>(lit_s.size());
  auto time_at = [&](double s) {  // when the sampled motion reaches arc length s
    for (std::size_t k = 1; k < sw.samples.size(); ++k)
      if (sw.samples[k].s >= s) {
        const auto& a = sw.samples[k - 1];
        const auto& b = sw.samples[k];
        return a.t + (s - a.s) / (b.s - a.s) * (b.t - a.t);
      }
    return -1.0;
  };
  const double dt = sw.sample_dt;
  EXPECT_NEAR(time_at(lit_s.back()) - time_at(lit_s.front()), (N - 1) / plan.fps, dt);
  std::size_t lit_samples = 0;
  for (const SweepSample& x : sw.samples) lit_samples += x.lit;
  EXPECT_NEAR(static_cast<double>(lit_samples) * dt, N / plan.fps, 1.01 * dt);
  EXPECT_NEAR(sw.figures.lit_duration_s, N / plan.fps, 1e-9);
}

TEST(Sweep, the_branch_is_elbow_up_when_the_margins_tie) {
  // Elbow-up and elbow-down solutions mirror each other about the shoulder-wrist line: the same
  // singularity margins. The choice is elbow up, and the figures say why.
  const Sweep sw = test::sweep_for(arc(), "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << all_problems(sw);
  EXPECT_EQ(sw.figures.branch_name.rfind("elbow up", 0), 0u) << sw.figures.branch_name;
  EXPECT_NE(sw.figures.branch_reason.find("elbow up"), std::string::npos)
      << sw.figures.branch_reason;
  EXPECT_GE(sw.figures.branches_continuous, 2);
  EXPECT_GE(sw.figures.min_clearance.distance_m, 0.02);
}

TEST(Sweep, a_camera_in_the_way_is_refused) {
  // The camera stood where the display passes mid-sweep.
  const Plan& plan = arc();
  SweepInput in = test::sweep_input(plan);
  const Station& mid = plan.stations[plan.stations.size() / 2];
  in.T_base_camera = plan.T_base_model * mid.T_model_display;
  SweepOptions o;
  o.exposure_s = 4;
  const Sweep sw = plan_robot_sweep(ur_arm("ur10e"), in, o);
  EXPECT_TRUE(mentions(sw, "camera") || mentions(sw, "tripod")) << all_problems(sw);
  EXPECT_THROW(require_feasible(sw), InputError);
}

TEST(Placement, the_chosen_heading_passes_every_check_where_others_do_not) {
  // The arc turned about the vertical through its place: of 12 headings some put the arm into
  // the display or out of reach; the one chosen passes every check at the controller's rate.
  const Plan& plan = arc();
  const SweepInput in = test::sweep_input(plan);
  SweepOptions o;
  o.exposure_s = 4;
  const Vec3d pivot = plan.T_base_model * plan.obb.center;
  const PlacementChoice h = choose_placement(ur_arm("ur5e"), in, pivot, {pivot}, o, 12);
  EXPECT_EQ(h.tried, 12);
  ASSERT_TRUE(h.feasible);
  SweepInput placed = in;
  placed.T_base_model = h.T_base_model;
  const Sweep sw = plan_robot_sweep(ur_arm("ur5e"), placed, o);
  EXPECT_TRUE(sw.problems.empty()) << all_problems(sw);
  EXPECT_NEAR((h.T_base_model * plan.obb.center - pivot).norm(), 0, 1e-12);
  int failing = 0;
  for (int k = 0; k < 12; ++k) {
    SweepInput turned = in;
    Pose R = Pose::Identity();
    R.linear() = Eigen::AngleAxisd(2 * kPi * k / 12, Vec3d::UnitZ()).toRotationMatrix();
    R.translation() = pivot - R.linear() * pivot;
    turned.T_base_model = R * in.T_base_model;
    failing += !plan_robot_sweep(ur_arm("ur5e"), turned, o).problems.empty();
  }
  EXPECT_GT(failing, 0);
}

TEST(Placement, a_place_out_of_reach_gives_way_to_one_in_reach) {
  // The arc placed 3 m from a UR5e (reach 0.85 m) cannot be swept at any heading; among the
  // candidates the placement search moves it to one where every check passes.
  const Plan& plan = arc();
  const SweepInput in = test::sweep_input(plan);
  SweepOptions o;
  o.exposure_s = 4;
  const Vec3d pivot = plan.T_base_model * plan.obb.center;
  const Vec3d far(3.0, 0, pivot.z());
  const URArm& arm = ur_arm("ur5e");
  const std::vector<Vec3d> places =
      placement_candidates(arm, far, plan.obb.half_extent.norm(), o.floor_m);
  ASSERT_GT(places.size(), 10u);
  EXPECT_EQ(places.front(), far);
  for (const Vec3d& p : places) {
    if (p == far) continue;
    EXPECT_LT(p.head<2>().norm(), arm.reach());
    EXPECT_GT(p.z(), o.floor_m + plan.obb.half_extent.norm());
  }
  const PlacementChoice only_far = choose_placement(arm, in, pivot, {far}, o, 6);
  EXPECT_FALSE(only_far.feasible);
  EXPECT_EQ(only_far.coarse_feasible, 0);
  const PlacementChoice h = choose_placement(arm, in, pivot, places, o, 6);
  EXPECT_EQ(h.tried, static_cast<int>(places.size()) * 6);
  ASSERT_TRUE(h.feasible);
  EXPECT_NE(h.position, far);
  EXPECT_NEAR((h.T_base_model * plan.obb.center - h.position).norm(), 0, 1e-12);
  SweepInput placed = in;
  placed.T_base_model = h.T_base_model;
  EXPECT_TRUE(plan_robot_sweep(arm, placed, o).problems.empty());
}

TEST(Sweep, malformed_input_is_an_input_error) {
  SweepInput in = test::sweep_input(arc());
  for (Station& st : in.stations) st.lit = false;
  EXPECT_THROW(plan_robot_sweep(ur_arm("ur10"), in, {}), InputError);
  in = test::sweep_input(arc());
  in.stations.resize(1);
  EXPECT_THROW(plan_robot_sweep(ur_arm("ur10"), in, {}), InputError);
  in = test::sweep_input(arc());
  in.stations.front().lit = true;  // no run-up
  EXPECT_THROW(plan_robot_sweep(ur_arm("ur10"), in, {}), InputError);
  SweepOptions o;
  o.slow_factor = 2;
  EXPECT_THROW(plan_robot_sweep(ur_arm("ur10"), test::sweep_input(arc()), o), InputError);
}

}  // namespace
}  // namespace lightpaint

namespace lightpaint {
namespace {

// The figures as JSON carry the sweep's numbers in the units their keys name.
TEST(SweepJson, the_figures_are_in_the_units_of_their_keys) {
  const Sweep sw = test::sweep_for(arc(), "ur10e");
  const nlohmann::json j = sweep_json(sw);
  EXPECT_EQ(j["robot"], sw.arm.name);
  EXPECT_EQ(j["mode"], "light-painting");
  EXPECT_EQ(j["feasible"].get<bool>(), sw.problems.empty());
  EXPECT_DOUBLE_EQ(j["lit_speed_mm_s"].get<double>(), sw.figures.lit_speed_m_s * 1000);
  EXPECT_DOUBLE_EQ(j["min_height_mm"].get<double>(), sw.figures.min_height_m * 1000);
  ASSERT_EQ(j["start_joints_deg"].size(), 6u);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(j["start_joints_deg"][i].get<double>(), sw.samples.front().q[i] * 180 / M_PI, 1e-9);
  double fastest = 0;
  for (int i = 0; i < 6; ++i) fastest = std::max(fastest, j["joint_speed_deg_s"][i].get<double>());
  EXPECT_DOUBLE_EQ(j["max_joint_speed_deg_s"].get<double>(), fastest);
  EXPECT_NEAR(j["sample_hz"].get<double>(), 1 / sw.sample_dt, 1e-9);
  Sweep open = sw;
  open.figures.min_clearance.distance_m = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(sweep_json(open)["min_clearance_mm"].is_null());  // nothing was near
}

}  // namespace
}  // namespace lightpaint
