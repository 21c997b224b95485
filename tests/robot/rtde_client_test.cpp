// The RTDE client against the simulated controller on loopback: the handshake, the rate rules,
// NOT_FOUND, text messages at any time, dropped connections, jitter and skipped packages.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "robot_test_util.hpp"

namespace lightpaint {
namespace {
using clock = std::chrono::steady_clock;

RtdeClientOptions client_for(const SimRobot& sim, double hz) {
  RtdeClientOptions o;
  o.port = sim.rtde_port();
  o.frequency = hz;
  return o;
}

std::vector<rtde::RobotState> collect(RtdeClient& c, double seconds) {
  std::vector<rtde::RobotState> out;
  const auto end = clock::now() + std::chrono::duration<double>(seconds);
  while (clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    c.drain(out);
  }
  c.drain(out);
  return out;
}

TEST(RtdeClient, cb3_rounds_the_rate_to_whole_controller_periods) {
  SimRobot sim(test::sim_options("ur10"));
  sim.start();
  RtdeClient c(client_for(sim, 60));
  c.start();
  EXPECT_EQ(c.version().major, 3u);
  EXPECT_DOUBLE_EQ(c.actual_frequency(), 62.5);  // floor(125 / 60) = 2 periods
  const auto s = collect(c, 0.5);
  ASSERT_GT(s.size(), 20u);
  std::size_t on_grid = 0;
  for (std::size_t i = 1; i < s.size(); ++i)
    on_grid += std::abs(s[i].timestamp - s[i - 1].timestamp - 0.016) < 1e-9;
  EXPECT_GT(on_grid, s.size() * 9 / 10);
  // The controller's clock, not arrival: every timestamp is a whole number of 8 ms periods.
  for (const auto& x : s) EXPECT_NEAR(std::remainder(x.timestamp, 0.008), 0, 1e-9);
  // The pose is the simulated arm's.
  EXPECT_NEAR(s.back().actual_q[1], -1.5708, 1e-12);
  EXPECT_EQ(s.back().robot_mode, 7);
}

TEST(RtdeClient, e_series_streams_at_500_hz_and_refuses_more) {
  SimRobot sim(test::sim_options("ur5e"));
  sim.start();
  RtdeClient c(client_for(sim, 500));
  c.start();
  EXPECT_EQ(c.version().major, 5u);
  EXPECT_DOUBLE_EQ(c.actual_frequency(), 500);
  const auto s = collect(c, 0.4);
  EXPECT_GT(s.size(), 150u);
  rtde::RobotState newest;
  std::uint64_t seq = 0;
  ASSERT_TRUE(c.newest(newest, &seq));
  EXPECT_GT(seq, 150u);
  c.stop();
  RtdeClient too_fast(client_for(sim, 501));
  EXPECT_THROW(too_fast.start(), InputError);
  SimRobot cb3(test::sim_options("ur10"));
  cb3.start();
  RtdeClient cb3_fast(client_for(cb3, 200));
  EXPECT_THROW(cb3_fast.start(), InputError);
}

TEST(RtdeClient, a_misspelt_output_and_one_the_controller_lacks_are_reported_by_name) {
  SimRobotOptions so = test::sim_options("ur10e");
  so.missing_outputs = {"speed_scaling"};
  SimRobot sim(so);
  sim.start();
  RtdeClientOptions o = client_for(sim, 125);
  o.outputs = {"timestamp", "actual_TCP_pos"};
  RtdeClient misspelt(o);
  try {
    misspelt.start();
    FAIL() << "a misspelt output was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("actual_TCP_pos"), std::string::npos) << e.what();
  }
  RtdeClient lacking(client_for(sim, 125));  // the default recipe has speed_scaling
  try {
    lacking.start();
    FAIL() << "a NOT_FOUND recipe was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("speed_scaling"), std::string::npos) << m;
    EXPECT_NE(m.find("NOT_FOUND"), std::string::npos) << m;
  }
}

TEST(RtdeClient, a_text_message_in_the_middle_of_the_handshake_is_kept_and_the_handshake_goes_on) {
  SimRobotOptions so = test::sim_options("ur10");
  so.text_in_handshake = true;
  SimRobot sim(so);
  sim.start();
  RtdeClient c(client_for(sim, 125));
  c.start();
  EXPECT_EQ(c.version().major, 3u);
  const auto m = c.messages();
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front().message, "SafetySetup has not been confirmed yet");
  EXPECT_EQ(m.front().level, 2);
  EXPECT_GT(collect(c, 0.2).size(), 10u);
}

TEST(RtdeClient, a_closed_connection_is_re_established_with_a_full_handshake) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  RtdeClient c(client_for(sim, 250));
  c.start();
  collect(c, 0.2);
  sim.close_rtde_connections();
  const auto s = collect(c, 0.5);
  const RtdeStats st = c.stats();
  EXPECT_GE(st.drops, 1u);
  EXPECT_GE(st.reconnects, 1u);
  EXPECT_TRUE(c.connected());
  ASSERT_GT(s.size(), 50u);
  EXPECT_GT(s.back().timestamp, s.front().timestamp + 0.3);  // the stream goes on
}

TEST(RtdeClient, a_silent_connection_is_noticed_within_two_periods_then_re_established) {
  SimRobot sim(test::sim_options("ur10"));
  sim.start();
  RtdeClient c(client_for(sim, 125));
  c.start();
  collect(c, 0.2);
  ASSERT_TRUE(c.connected());
  const RtdeStats before = c.stats();
  sim.stall_rtde(0.6);
  while (c.connected()) std::this_thread::sleep_for(std::chrono::microseconds(200));
  const RtdeStats stalled = c.stats();
  EXPECT_GE(stalled.stalls, before.stalls + 1);
  // Two periods (16 ms) plus this machine's scheduling slack.
  EXPECT_LT(stalled.last_stall_detect_s, 0.016 + 0.005);
  EXPECT_GE(stalled.last_stall_detect_s, 0.016 - 1e-3);
  // Past reconnect_after the connection is dropped and handshaken again; after the stall,
  // data flows on the new connection.
  const auto s = collect(c, 1.0);
  const RtdeStats after = c.stats();
  EXPECT_GE(after.drops, 1u);
  EXPECT_GE(after.reconnects, 1u);
  EXPECT_TRUE(c.connected());
  EXPECT_GT(s.size(), 20u);
}

TEST(RtdeClient,
     skipped_packages_are_counted_from_the_timestamps_and_jitter_does_not_reorder_time) {
  SimRobotOptions so = test::sim_options("ur10e");
  so.drop_rate = 0.2;
  so.jitter_ms = 1.5;
  SimRobot sim(so);
  sim.start();
  RtdeClient c(client_for(sim, 250));
  c.start();
  const auto s = collect(c, 0.6);
  ASSERT_GT(s.size(), 50u);
  const RtdeStats st = c.stats();
  // About a fifth of 150 packages are skipped by the controller; the client counts the gaps.
  EXPECT_GT(st.skipped, 10u);
  EXPECT_LT(st.skipped, 70u);
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_GT(s[i].timestamp, s[i - 1].timestamp);
    // on the controller's 4 ms output grid
    EXPECT_NEAR(std::remainder(s[i].timestamp - s[0].timestamp, 0.004), 0, 1e-9);
  }
}

TEST(RtdeClient, an_unreachable_robot_is_a_clear_error) {
  RtdeClientOptions o;
  o.port = 1;  // nothing listens there
  o.connect_timeout = std::chrono::milliseconds(300);
  RtdeClient c(o);
  try {
    c.start();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lightpaint
