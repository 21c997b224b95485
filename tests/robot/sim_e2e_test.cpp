// End to end on loopback: plan -> program -> the simulated controller interprets it (servoj
// through its filter, speedj with its acceleration) -> the RTDE client receives the poses ->
// they follow the plan within 0.1 mm / 0.05 degrees at the controller's rate, the lit part runs
// at the requested constant speed within 1%, and the lit register changes within two periods of
// the arm's arrival at the lit part's ends.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

#include "lightpaint/core/error.hpp"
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

SweepRun execute(const std::string& arm, const Script& script, double frequency, const Joints& home,
                 std::size_t max_motion_commands = 2500) {
  SimRobotOptions so = test::sim_options(arm);
  so.max_motion_commands = max_motion_commands;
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
                        const std::string& what, double max_deg = 0.05) {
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
  EXPECT_LT(f.max_deg, max_deg) << what;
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

/// When the arm (its measured pose) reaches arc length s_at, from the recorded samples
/// (interpolated between the two around it), and when register 24 first says `state` after
/// `from`; both in controller time.
struct Arrival {
  double arm_s = -1, register_s = -1;
};
Arrival arrival(const Sweep& sw, const SweepRun& run, double s_at, int state, double from) {
  Arrival a;
  double hint = sw.path.start(), s_prev = -1, t_prev = 0;
  for (const rtde::RobotState& x : run.samples) {
    const double s = sw.path.nearest_s(pose_from_ur(x.actual_TCP_pose).translation(), hint);
    hint = s;
    if (a.arm_s < 0 && s_prev >= 0 && s_prev < s_at && s >= s_at)
      a.arm_s = t_prev + (x.timestamp - t_prev) * (s_at - s_prev) / (s - s_prev);
    if (a.register_s < 0 && x.timestamp > from && x.output_int_register[kSweepRegister] == state)
      a.register_s = x.timestamp;
    s_prev = s, t_prev = x.timestamp;
  }
  return a;
}

/// The lit register against the arm: it turns lit within two periods of the arm reaching the
/// first lit station, and back within two of the arm passing the lit part's end (one station
/// interval past the last lit station: its frame's time).
void check_lit_window(const Sweep& sw, const SweepRun& run, const std::string& what) {
  const double period = 1 / run.rate_hz;
  const Arrival on = arrival(sw, run, sw.figures.lit_start_s_m, kLit, 0);
  const Arrival off = arrival(sw, run, sw.figures.lit_end_s_m, kRunUp, on.register_s);
  ASSERT_GT(on.arm_s, 0) << what;
  ASSERT_GT(off.arm_s, 0) << what;
  EXPECT_NEAR(on.register_s, on.arm_s, 2 * period) << what;
  EXPECT_NEAR(off.register_s, off.arm_s, 2 * period) << what;
  // compare_to_path measures the same (what robot run --plan reports).
  std::vector<double> t;
  std::vector<Pose> T;
  std::vector<bool> lit;
  for (const rtde::RobotState& x : run.samples) {
    t.push_back(x.timestamp);
    T.push_back(pose_from_ur(x.actual_TCP_pose));
    lit.push_back(x.output_int_register[kSweepRegister] == kLit);
  }
  const FollowFigures f = compare_to_path(sw.path, t, T, sw.figures.lit_start_s_m,
                                          sw.figures.lit_end_s_m, sw.figures.lit_speed_m_s, &lit);
  ASSERT_TRUE(f.lit_window_measured) << what;
  EXPECT_NEAR(f.lit_on_delay_s, on.register_s - on.arm_s, 1e-9) << what;
  EXPECT_NEAR(f.lit_off_delay_s, off.register_s - off.arm_s, 1e-9) << what;
  std::cout << what << ": register lit " << (on.register_s - on.arm_s) * 1000
            << " ms after the arm's arrival, off " << (off.register_s - off.arm_s) * 1000
            << " ms after its leaving\n";
}

TEST(SimEndToEnd, spline_sweep_follows_the_plan_and_lights_when_the_arm_arrives_on_an_e_series) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  const Script script = write_urscript(sw, ScriptOptions{});
  ASSERT_EQ(script.strategy, ScriptStrategy::spline);
  const SweepRun run = execute("ur10e", script, 500, sw.samples.front().q);
  EXPECT_EQ(run.rate_hz, 500);
  check_follows_plan(sw, run, true, "spline ur10e 500 Hz");
  check_lit_window(sw, run, "spline ur10e 500 Hz");
}

TEST(SimEndToEnd, spline_sweep_follows_the_plan_on_a_cb3) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  const SweepRun run =
      execute("ur10", write_urscript(sw, ScriptOptions{}), 125, sw.samples.front().q);
  check_follows_plan(sw, run, true, "spline ur10 125 Hz");
  check_lit_window(sw, run, "spline ur10 125 Hz");
}

TEST(SimEndToEnd, servoj_sweep_runs_behind_its_targets_and_its_register_waits_for_the_arm) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  ScriptOptions o;
  o.strategy = ScriptStrategy::servoj;
  const Script script = write_urscript(sw, o);
  EXPECT_NEAR(script.expected_lag_s, 0.1 + 1.0 / 300 - 0.002, 1e-12);
  ASSERT_GT(script.motion_commands,
            2500u);  // a controller would refuse it: this one is told not to
  const SweepRun run = execute("ur10e", script, 500, sw.samples.front().q, 0);
  // Filtered, the display keeps to the path's positions and its speed, but its turn runs behind:
  // servoj's 0.1 s lookahead smooths the joints, and the display's orientation along the path
  // strays by a few tenths of a degree (the spline program keeps it within 0.012 degrees). The
  // register follows the arm, not the targets.
  check_follows_plan(sw, run, true, "servoj ur10e 500 Hz", 0.5);
  check_lit_window(sw, run, "servoj ur10e 500 Hz");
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

namespace lightpaint {
namespace {

struct StreamRun {
  SweepRun run;
  StreamReport report;
  bool protective_stop = false;
};

StreamRun execute_stream(const Sweep& sw, const Script& script, double buffer_s,
                         double pause_at_s = -1) {
  SimRobotOptions so = test::sim_options("ur10e");
  so.home = sw.samples.front().q;
  SimRobot sim(so);
  sim.start();
  SegmentStreamerOptions o;
  o.port = 0;
  o.buffer_s = buffer_s;
  o.pause_at_s = pause_at_s;
  o.pause_for_s = 0.3;
  o.connect_timeout = Seconds(10);
  SegmentStreamer streamer(script.stream_segments, o);
  // The control script connects back to the port the streamer took.
  ScriptOptions with_port;
  with_port.strategy = ScriptStrategy::stream;
  with_port.stream_port = streamer.port();
  const Script text = write_urscript(sw, with_port);
  RtdeClientOptions co;
  co.port = sim.rtde_port();
  co.frequency = 500;
  RtdeClient client(co);
  client.start();
  streamer.start();
  send_script("127.0.0.1", sim.script_port(), text.text);
  StreamRun r;
  std::vector<rtde::RobotState> all;
  bool started = false;
  for (int i = 0; i < 3000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    client.drain(all);
    if (!started) started = sim.program_running();
    if (started && !sim.program_running()) break;
  }
  client.drain(all);
  client.stop();
  r.report = streamer.finish();
  for (const auto& s : all) {
    if (s.safety_status != 1) r.protective_stop = true;
    if (s.output_int_register[kSweepRegister] != kIdle) r.run.samples.push_back(s);
  }
  r.run.rate_hz = 500;
  return r;
}

TEST(SimEndToEnd, a_streamed_sweep_follows_the_plan_and_a_stalled_sender_stops_it_on_the_path) {
  const Plan plan = test::arc_plan();
  const Sweep sw = test::sweep_for(plan, "ur10e");
  ASSERT_TRUE(sw.problems.empty()) << sw.problems.front();
  ScriptOptions o;
  o.strategy = ScriptStrategy::stream;
  const Script script = write_urscript(sw, o);
  EXPECT_LT(script.lines, 200u);
  EXPECT_EQ(script.motion_commands, 2u);
  ASSERT_GT(script.stream_segments.size(), 50u);
  for (const StreamSegment& g : script.stream_segments) EXPECT_LE(g.T, kStreamSegmentS + 1e-9);

  // Played through: as the spline program, within the plan and its lit window.
  const StreamRun whole = execute_stream(sw, script, 0.5);
  EXPECT_EQ(whole.report.ended, "done") << whole.report.message;
  EXPECT_FALSE(whole.protective_stop);
  check_follows_plan(sw, whole.run, true, "stream ur10e 500 Hz");
  check_lit_window(sw, whole.run, "stream ur10e 500 Hz");

  // The sender stands still 300 ms, 1 s into the lit part (run-up 1.5 s here), with a 0.2 s
  // buffer: the arm brakes on the path and stops, no protective stop, dark from the braking on.
  const double run_up = sw.figures.run_up_s;
  const StreamRun dry = execute_stream(sw, script, 0.2, run_up + 1.0);
  EXPECT_EQ(dry.report.ended, "dry") << dry.report.message;
  EXPECT_FALSE(dry.protective_stop);
  EXPECT_LT(dry.report.sent, script.stream_segments.size());
  ASSERT_GT(dry.run.samples.size(), 100u);
  std::vector<double> t;
  std::vector<Pose> T;
  for (const auto& s : dry.run.samples) {
    t.push_back(s.timestamp);
    T.push_back(pose_from_ur(s.actual_TCP_pose));
  }
  const FollowFigures f = compare_to_path(sw.path, t, T, sw.figures.lit_start_s_m,
                                          sw.figures.lit_end_s_m, sw.figures.lit_speed_m_s);
  EXPECT_LT(f.max_mm, 0.1);  // on the path, braking included
  EXPECT_LT(f.max_deg, 0.05);
  // Once dark it stays dark; at the end the arm is at rest short of the path's end.
  bool dark = false;
  for (const auto& s : dry.run.samples) {
    if (dark) {
      EXPECT_NE(s.output_int_register[kSweepRegister], kLit);
    }
    if (s.output_int_register[kSweepRegister] == kLit) dark = false;
    if (s.timestamp > dry.run.samples.front().timestamp + run_up + 0.5 &&
        s.output_int_register[kSweepRegister] == kRunUp)
      dark = true;
  }
  const rtde::RobotState& last = dry.run.samples.back();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(last.actual_qd[i], 0, 1e-6);
  EXPECT_LT(sw.path.nearest_s(pose_from_ur(last.actual_TCP_pose).translation(), sw.path.start()),
            sw.figures.lit_end_s_m);

  // The same stall with a 1 s buffer changes nothing.
  const StreamRun kept = execute_stream(sw, script, 1.0, run_up + 1.0);
  EXPECT_EQ(kept.report.ended, "done") << kept.report.message;
  EXPECT_GT(kept.report.min_buffer_s, 0.5);
  check_follows_plan(sw, kept.run, true, "stream ur10e 500 Hz, 300 ms stall, 1 s buffer");
}

TEST(SimEndToEnd, a_stream_port_in_use_and_a_controller_that_never_connects_are_clear_errors) {
  net::Listener taken("127.0.0.1", 0);
  SegmentStreamerOptions o;
  o.port = taken.port();
  try {
    SegmentStreamer s({StreamSegment{0.05, {}, {}, {}, 1}}, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--stream-port"), std::string::npos) << e.what();
  }
  o.port = 0;
  o.buffer_s = 5;
  EXPECT_THROW(SegmentStreamer({StreamSegment{0.05, {}, {}, {}, 1}}, o), InputError);
  o.buffer_s = 0.5;
  o.connect_timeout = Seconds(0.3);
  SegmentStreamer s({StreamSegment{0.05, {}, {}, {}, 1}}, o);
  s.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const StreamReport r = s.finish();
  EXPECT_EQ(r.ended, "never connected");
  EXPECT_NE(r.message.find("--stream-host"), std::string::npos) << r.message;
  EXPECT_EQ(r.sent, 0u);
}

}  // namespace
}  // namespace lightpaint

namespace lightpaint {
namespace {

TEST(StreamFiles, the_segments_file_reads_back_and_a_table_the_controller_cannot_hold_is_refused) {
  const auto dir = std::filesystem::temp_directory_path() / "lightpaint_stream_files";
  std::filesystem::create_directories(dir);
  std::vector<StreamSegment> segs(3);
  for (std::size_t k = 0; k < segs.size(); ++k) {
    segs[k].T = 0.05;
    segs[k].q = {0.1 * static_cast<double>(k), -1.5, 1.5, -1.5, -1.5, 0.25};
    segs[k].qd[0] = 0.01;
    segs[k].qdd[5] = -0.002;
    segs[k].reg = k == 1 ? kLit : kRunUp;
  }
  { std::ofstream(dir / "ok.csv") << stream_segments_csv(segs); }
  const auto back = read_stream_segments(dir / "ok.csv");
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[1].reg, kLit);
  EXPECT_DOUBLE_EQ(back[2].q[0], 0.2);
  EXPECT_DOUBLE_EQ(back[0].qdd[5], -0.002);
  auto refused = [&](const std::string& text, const std::string& expect) {
    std::ofstream(dir / "bad.csv") << "header\n" << text;
    try {
      read_stream_segments(dir / "bad.csv");
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  std::string row = "0.05";
  for (int i = 0; i < 18; ++i) row += ",0";
  refused(row + ",x\n", "line 2");                        // not a number
  refused(row + "\n", "20 numbers");                      // 19 numbers
  refused("0.2" + row.substr(4) + ",1\n", "ring holds");  // longer than a segment
  EXPECT_THROW(read_stream_segments(dir / "missing.csv"), InputError);
  // The script's header: where the segments are, the port and host; a malformed one refused.
  std::filesystem::path seg;
  std::uint16_t port = 0;
  std::string host;
  EXPECT_TRUE(
      stream_header("def a():\n  # lightpaint stream: segments=s.csv port=50010 host=10.0.0.2\n",
                    dir / "a.script", seg, port, host));
  EXPECT_EQ(seg, dir / "s.csv");
  EXPECT_EQ(port, 50010);
  EXPECT_EQ(host, "10.0.0.2");
  EXPECT_FALSE(stream_header("def a():\n  sleep(1)\nend\n", dir / "a.script", seg, port, host));
  EXPECT_THROW(stream_header("def a():\n  # lightpaint stream: segments=s.csv port=0 host=x\n",
                             dir / "a.script", seg, port, host),
               InputError);
}

}  // namespace
}  // namespace lightpaint
