// End to end on loopback: plan -> program -> the simulated controller runs it -> the RTDE client
// receives the poses -> they follow the plan within 0.1 mm / 0.05 degrees at the controller's
// rate, and the lit part runs at the requested constant speed within 1%.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "lightpaint/robot/urscript.hpp"
#include "robot_test_util.hpp"

namespace lightpaint {
namespace {
constexpr double kPi = std::numbers::pi;

struct SweepRun {
  std::vector<rtde::RobotState> samples;  ///< while the sweep ran (register 24 != 0)
  RtdeStats stats;
  double rate_hz = 0;
};

SweepRun execute(const std::string& arm, const Script& script, double frequency, const Joints& home) {
  SimRobotOptions so = test::sim_options(arm);
  so.home = home;  // near the start: the approach takes no time
  SimRobot sim(so);
  sim.start();
  RtdeClientOptions co;
  co.port = sim.rtde_port();
  co.frequency = frequency;
  RtdeClient client(co);
  client.start();
  SweepRun run;
  run.rate_hz = client.actual_frequency();
  send_script("127.0.0.1", sim.script_port(), script.text);
  std::vector<rtde::RobotState> all;
  bool started = false;
  for (int i = 0; i < 3000; ++i) {  // at most 60 s
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    client.drain(all);
    if (!started) started = sim.program_running();
    if (started && !sim.program_running()) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  client.drain(all);
  run.stats = client.stats();
  client.stop();
  for (const auto& s : all)
    if (s.output_int_register[kSweepRegister] != kIdle) run.samples.push_back(s);
  return run;
}

void check_follows_plan(const Sweep& sw, const SweepRun& run, const std::string& what) {
  ASSERT_GT(run.samples.size(), 100u) << what;
  double worst_mm = 0, worst_deg = 0, worst_deg_s = 0, hint = sw.path.start();
  std::vector<double> t_lit, s_lit;
  std::size_t on_rate = 0;
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const rtde::RobotState& x = run.samples[i];
    const Pose P = pose_from_ur(x.actual_TCP_pose);
    const double s = sw.path.nearest_s(P.translation(), hint);
    hint = s;
    const Pose Q = sw.path.at(s);
    worst_mm = std::max(worst_mm, (P.translation() - Q.translation()).norm() * 1000);
    const double deg = rotation_angle_between(P.linear(), Q.linear()) * 180 / kPi;
    if (deg > worst_deg) worst_deg = deg, worst_deg_s = s;
    if (x.output_int_register[kSweepRegister] == kLit) {
      t_lit.push_back(x.timestamp);
      s_lit.push_back(s);
    }
    if (i > 0 && std::abs(x.timestamp - run.samples[i - 1].timestamp - 1 / run.rate_hz) < 1e-6)
      ++on_rate;
  }
  EXPECT_LT(worst_mm, 0.1) << what;
  EXPECT_LT(worst_deg, 0.05) << what << ", worst " << worst_deg_s * 1000 << " mm along the path";
  // At the controller's rate: consecutive samples one period apart (a few may be lost to the
  // machine's scheduling; they are counted, not hidden).
  EXPECT_GT(static_cast<double>(on_rate) / static_cast<double>(run.samples.size()), 0.98) << what;

  // The lit part: speed from a straight-line fit of arc length against controller time, and in
  // every 0.25 s window.
  ASSERT_GT(t_lit.size(), 50u) << what;
  const double v = sw.figures.lit_speed_m_s;
  auto fit_slope = [&](std::size_t a, std::size_t b) {
    double st = 0, ss = 0, stt = 0, sts = 0;
    const double n = static_cast<double>(b - a);
    for (std::size_t k = a; k < b; ++k)
      st += t_lit[k], ss += s_lit[k], stt += t_lit[k] * t_lit[k], sts += t_lit[k] * s_lit[k];
    return (n * sts - st * ss) / (n * stt - st * st);
  };
  EXPECT_NEAR(fit_slope(0, t_lit.size()) / v, 1, 0.01) << what;
  const std::size_t window = static_cast<std::size_t>(0.25 * run.rate_hz);
  for (std::size_t a = 0; a + window <= t_lit.size(); a += window)
    EXPECT_NEAR(fit_slope(a, a + window) / v, 1, 0.01) << what << " window at " << t_lit[a];
  const double lit_time = t_lit.back() - t_lit.front() + 1 / run.rate_hz;
  EXPECT_NEAR(lit_time, sw.figures.lit_duration_s, 2 / run.rate_hz + 0.01 * sw.figures.lit_duration_s)
      << what;
}

TEST(SimEndToEnd, servoj_sweep_follows_the_plan_at_constant_speed_on_an_e_series) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  const Script script = write_urscript(sw, ScriptOptions{});
  const SweepRun run = execute("ur10e", script, 500, sw.samples.front().q);
  EXPECT_EQ(run.rate_hz, 500);
  check_follows_plan(sw, run, "servoj ur10e 500 Hz");
  std::cout << "servoj: " << run.samples.size() << " samples, drops " << run.stats.drops
            << ", skipped " << run.stats.skipped << "\n";
}

TEST(SimEndToEnd, movep_sweep_follows_the_plan_at_constant_speed_on_a_cb3) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  ScriptOptions o;
  o.strategy = ScriptStrategy::movep;
  const Script script = write_urscript(sw, o);
  // movep has no lit marker (the display tells lit from the pose): mark the lit samples from
  // the sweep's arc lengths for the speed check.
  SweepRun run = execute("ur10", script, 125, sw.samples.front().q);
  EXPECT_EQ(run.rate_hz, 125);
  double hint = sw.path.start();
  for (auto& x : run.samples) {
    const double s = sw.path.nearest_s(pose_from_ur(x.actual_TCP_pose).translation(), hint);
    hint = s;
    if (s >= sw.figures.lit_start_s_m && s <= sw.figures.lit_end_s_m)
      x.output_int_register[kSweepRegister] = kLit;
  }
  check_follows_plan(sw, run, "movep ur10 125 Hz");
  std::cout << "movep: " << script.motion_commands << " waypoints, " << run.samples.size()
            << " samples, drops " << run.stats.drops << "\n";
}

}  // namespace
}  // namespace lightpaint
