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

struct SweepRun {
  std::vector<rtde::RobotState> samples;  ///< while the sweep ran (register 24 != 0)
  RtdeStats stats;
  double rate_hz = 0;
};

SweepRun execute(const std::string& arm, const Script& script, double frequency,
                 const Joints& home) {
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

void check_follows_plan(const Sweep& sw, const SweepRun& run, bool use_register,
                        const std::string& what) {
  ASSERT_GT(run.samples.size(), 100u) << what;
  std::vector<double> t;
  std::vector<Pose> T;
  std::vector<bool> lit;
  std::size_t on_rate = 0;
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const rtde::RobotState& x = run.samples[i];
    t.push_back(x.timestamp);
    T.push_back(pose_from_ur(x.actual_TCP_pose));
    lit.push_back(x.output_int_register[kSweepRegister] == kLit);
    if (i > 0 && std::abs(x.timestamp - run.samples[i - 1].timestamp - 1 / run.rate_hz) < 1e-6)
      ++on_rate;
  }
  const double v = sw.figures.lit_speed_m_s;
  const FollowFigures f = compare_to_path(sw.path, t, T, sw.figures.lit_start_s_m,
                                          sw.figures.lit_end_s_m, v, use_register ? &lit : nullptr);
  EXPECT_LT(f.max_mm, 0.1) << what << ", worst " << f.worst_s_m * 1000 << " mm along the path";
  EXPECT_LT(f.max_deg, 0.05) << what;
  // At the controller's rate: consecutive samples one period apart (a few may be lost to the
  // machine's scheduling; they are counted, not hidden).
  EXPECT_GT(static_cast<double>(on_rate) / static_cast<double>(run.samples.size()), 0.98) << what;
  // A reader the machine held up past the stall limit reconnects and loses those samples: they
  // are counted (stalls, reconnects), and the rate is then judged on what arrived.
  EXPECT_NEAR(f.rate_hz, run.rate_hz, (run.stats.reconnects > 0 ? 0.05 : 0.01) * run.rate_hz)
      << what << " (reconnects " << run.stats.reconnects << ")";
  ASSERT_GT(f.lit_samples, 50u) << what;
  EXPECT_NEAR(f.lit_speed_m_s / v, 1, 0.01) << what;
  EXPECT_NEAR(f.worst_window_speed_m_s / v, 1, 0.01) << what;
  EXPECT_NEAR(f.lit_duration_s, sw.figures.lit_duration_s,
              2 / run.rate_hz + 0.01 * sw.figures.lit_duration_s)
      << what;
  std::cout << what << ": " << f.samples << " samples at " << f.rate_hz << " Hz, max " << f.max_mm
            << " mm / " << f.max_deg << " deg from the plan, lit speed " << f.lit_speed_m_s * 1000
            << " mm/s for " << v * 1000 << " (worst 0.25 s window "
            << f.worst_window_speed_m_s * 1000 << "), stalls " << run.stats.stalls
            << ", reconnects " << run.stats.reconnects << "\n";
}

TEST(SimEndToEnd, servoj_sweep_follows_the_plan_at_constant_speed_on_an_e_series) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  const Script script = write_urscript(sw, ScriptOptions{});
  const SweepRun run = execute("ur10e", script, 500, sw.samples.front().q);
  EXPECT_EQ(run.rate_hz, 500);
  check_follows_plan(sw, run, true, "servoj ur10e 500 Hz");
}

TEST(SimEndToEnd, movep_sweep_follows_the_plan_at_constant_speed_on_a_cb3) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  ScriptOptions o;
  o.strategy = ScriptStrategy::movep;
  const Script script = write_urscript(sw, o);
  // movep has no lit marker (the display tells lit from the pose): the lit samples are those
  // whose arc length is in the lit part.
  const SweepRun run = execute("ur10", script, 125, sw.samples.front().q);
  EXPECT_EQ(run.rate_hz, 125);
  check_follows_plan(
      sw, run, false,
      "movep ur10 125 Hz (" + std::to_string(script.motion_commands) + " waypoints)");
}

}  // namespace
}  // namespace lightpaint
