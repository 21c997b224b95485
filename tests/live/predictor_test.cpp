// The live loop's prediction and safety gate on paths whose answers are known: a straight line
// and a circular arc swept at constant speed, sampled at the controller's rate.
#include "lightpaint/live/predictor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace lightpaint {
namespace {

constexpr double kPi = std::numbers::pi;

// A display path of n stations along x (straight) or round a circle of radius r in the xy plane,
// the display's normal along the way (its z the tangent), 0.3 m long.
ToolPath make_path(bool arc, double r = 0.25, int n = 301) {
  std::vector<double> s;
  std::vector<Pose> T;
  for (int i = 0; i < n; ++i) {
    const double si = 0.3 * i / (n - 1);
    Pose P = Pose::Identity();
    if (arc) {
      const double a = si / r;
      P.translation() = Vec3d(r * std::sin(a), r * (1 - std::cos(a)), 0.4);
      P.linear() = Eigen::AngleAxisd(a, Vec3d::UnitZ()).toRotationMatrix() *
                   Eigen::AngleAxisd(kPi / 2, Vec3d::UnitY()).toRotationMatrix();
    } else {
      P.translation() = Vec3d(0.5 + si, 0, 0.4);
      P.linear() = Eigen::AngleAxisd(kPi / 2, Vec3d::UnitY()).toRotationMatrix();
    }
    s.push_back(si);
    T.push_back(P);
  }
  return ToolPath(s, T);
}

LivePose on_path(const ToolPath& path, double t, double s) {
  LivePose x;
  x.t_s = t;
  x.T_base_tool = path.at(s);
  x.program_lit = true;
  x.running = true;
  return x;
}

TEST(Predictor, advances_along_the_path_by_latency_times_speed) {
  for (bool arc : {false, true}) {
    const ToolPath path = make_path(arc);
    PlanPredictor pr(path);
    const double v = 0.020, hz = 500;  // 20 mm/s at 500 Hz
    double t = 0;
    for (int i = 0; i < 200; ++i) {
      t = 1.0 + i / hz;
      pr.update(on_path(path, t, 0.05 + v * (t - 1.0)));
    }
    const double s_now = 0.05 + v * (t - 1.0);
    const Prediction p = pr.predict(t + 0.002, 0.050);
    EXPECT_TRUE(p.lit()) << p.reason;
    EXPECT_NEAR(p.s_measured_m, s_now, 1e-6) << arc;
    EXPECT_NEAR(p.speed_m_s, v, 1e-5) << arc;
    // 50 ms at 20 mm/s: 1 mm ahead, on the path (the arc's chord would leave it).
    EXPECT_NEAR(p.s_predicted_m, s_now + 0.001, 1e-6) << arc;
    EXPECT_NEAR((p.T_predicted.translation() - path.at(s_now + 0.001).translation()).norm(), 0,
                1e-9);
    // (an angle from acos: exact to about the square root of the machine epsilon)
    EXPECT_NEAR(rotation_angle_between(p.T_predicted.linear(), path.at(s_now + 0.001).linear()), 0,
                1e-7);
  }
}

TEST(Predictor, the_display_is_dark_without_a_fresh_lit_running_pose_on_the_plan) {
  const ToolPath path = make_path(true);
  PlanPredictor pr(path);
  EXPECT_EQ(pr.predict(0, 0.01).state, GateState::no_pose);
  pr.update(on_path(path, 1.000, 0.10));
  pr.update(on_path(path, 1.002, 0.10004));
  EXPECT_EQ(pr.predict(1.003, 0.01).state, GateState::lit);
  // The stream stops: dark once the newest pose is older than max_age (12 ms by default).
  const Prediction stale = pr.predict(1.002 + 0.013, 0.01);
  EXPECT_EQ(stale.state, GateState::stale);
  EXPECT_NE(stale.reason.find("13.0 ms old"), std::string::npos) << stale.reason;
  // ...and comes back: lit again without a restart.
  pr.update(on_path(path, 1.100, 0.102));
  pr.update(on_path(path, 1.102, 0.10204));
  EXPECT_EQ(pr.predict(1.103, 0.01).state, GateState::lit);
  // The program says dark; the arm stops.
  LivePose s = on_path(path, 1.104, 0.10208);
  s.program_lit = false;
  pr.update(s);
  EXPECT_EQ(pr.predict(1.105, 0.01).state, GateState::program_dark);
  s = on_path(path, 1.106, 0.10212);
  s.running = false;
  pr.update(s);
  EXPECT_EQ(pr.predict(1.107, 0.01).state, GateState::not_running);
  // An older sample than the newest changes nothing.
  pr.update(on_path(path, 1.0, 0.2));
  EXPECT_NEAR(pr.predict(1.107, 0).s_measured_m, 0.10212, 1e-6);
}

TEST(Predictor, off_the_plan_it_is_dark_and_extrapolates_the_pose) {
  const ToolPath path = make_path(false);
  PlanPredictor pr(path);
  // 5 mm beside the line, moving at 20 mm/s along x: off the plan (2 mm), predicted by velocity.
  for (int i = 0; i < 20; ++i) {
    LivePose s = on_path(path, 2.0 + i * 0.002, 0.1 + 0.00004 * i);
    s.T_base_tool.translation().y() += 0.005;
    pr.update(s);
  }
  const Prediction p = pr.predict(2.040, 0.05);
  EXPECT_EQ(p.state, GateState::off_plan);
  EXPECT_FALSE(p.on_plan);
  EXPECT_NEAR(p.off_plan_m, 0.005, 1e-9);
  EXPECT_NE(p.reason.find("5.00 mm"), std::string::npos) << p.reason;
  const Vec3d expected = path.at(0.1 + 0.00004 * 19).translation() + Vec3d(0.001, 0.005, 0);
  EXPECT_NEAR((p.T_predicted.translation() - expected).norm(), 0, 1e-9);
  // Turned by 2 degrees on the path: off the plan too.
  PlanPredictor turned(path);
  LivePose s = on_path(path, 3.0, 0.2);
  s.T_base_tool.linear() =
      Eigen::AngleAxisd(2 * kPi / 180, Vec3d::UnitX()).toRotationMatrix() * s.T_base_tool.linear();
  turned.update(s);
  EXPECT_EQ(turned.predict(3.0, 0).state, GateState::off_plan);
  EXPECT_NEAR(turned.predict(3.0, 0).off_plan_rad, 2 * kPi / 180, 1e-9);
}

TEST(Predictor, a_pose_that_jumps_along_the_path_is_found_again) {
  // A reconnect far along the path: the arc length is searched over the whole path, not only
  // near the last one.
  const ToolPath path = make_path(true);
  PlanPredictor pr(path);
  pr.update(on_path(path, 1.0, 0.02));
  pr.update(on_path(path, 1.002, 0.27));
  EXPECT_NEAR(pr.predict(1.002, 0).s_measured_m, 0.27, 1e-6);
  EXPECT_TRUE(pr.predict(1.002, 0).on_plan);
  pr.reset();
  EXPECT_EQ(pr.predict(1.002, 0).state, GateState::no_pose);
}

}  // namespace
}  // namespace lightpaint
