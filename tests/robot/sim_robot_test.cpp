// The simulated controller: the dashboard's answers, programs it refuses (and why), motion with
// the arm's timing, a protective stop, and its own joint limits.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "lightpaint/robot/urscript_program.hpp"
#include "robot_test_util.hpp"

namespace lightpaint {
namespace {

TEST(SimRobot, dashboard_answers_like_the_controller) {
  const auto dir = std::filesystem::temp_directory_path() / "lightpaint_sim_dashboard";
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "wave.script")
        << "def wave():\n  movej([0,-1.5708,1.5708,-1.5708,-1.5708,0.05], a=2, v=1)\nend\n";
  }
  SimRobotOptions so = test::sim_options("ur10e");
  so.powered = false;
  so.programs_dir = dir;
  SimRobot sim(so);
  sim.start();
  DashboardClient d("127.0.0.1", sim.dashboard_port());
  EXPECT_EQ(d.banner(), "Connected: Universal Robots Dashboard Server");
  EXPECT_EQ(d.command("robotmode"), "Robotmode: POWER_OFF");
  EXPECT_EQ(d.command("programState"), "STOPPED <unnamed>");
  EXPECT_EQ(d.command("get robot model"), "UR10");
  EXPECT_EQ(d.command("safetystatus"), "Safetystatus: NORMAL");
  EXPECT_EQ(d.command("load missing.urp"), "File not found: missing.urp");
  EXPECT_EQ(d.command("load wave.script"), "Loading program: wave.script");
  EXPECT_EQ(d.command("play"), "Failed to execute: play");  // powered off
  // A program sent while the arm is off is refused, saying what to do.
  try {
    send_script("127.0.0.1", sim.script_port(), "def a():\n  sleep(0.1)\nend\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("power on"), std::string::npos) << e.what();
  }
  EXPECT_EQ(d.command("power on"), "Powering on");
  EXPECT_EQ(d.command("robotmode"), "Robotmode: IDLE");
  EXPECT_EQ(d.command("brake release"), "Brake releasing");
  EXPECT_EQ(d.command("robotmode"), "Robotmode: RUNNING");
  EXPECT_EQ(d.command("play"), "Starting program");
  EXPECT_EQ(d.command("running"), "Program running: true");
  EXPECT_EQ(d.command("pause"), "Pausing program");
  EXPECT_EQ(d.command("programState"), "PAUSED wave.script");
  EXPECT_EQ(d.command("play"), "Starting program");
  EXPECT_TRUE(sim.wait_idle(5));
  EXPECT_EQ(d.command("programState"), "STOPPED wave.script");
  EXPECT_NEAR(sim.state().actual_q[5], 0.05, 1e-12);
  EXPECT_EQ(d.command("stop"), "Failed to execute: stop");
  EXPECT_EQ(d.command("fly"), "could not understand: 'fly'");
  EXPECT_EQ(d.command("quit"), "Disconnected");
}

TEST(SimRobot, programs_it_cannot_run_are_refused_with_line_and_reason) {
  SimRobot sim(test::sim_options("ur5e"));
  sim.start();
  auto refused = [&](const std::string& text, const std::string& expect) {
    try {
      send_script("127.0.0.1", sim.script_port(), text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  refused("def a():\n  popup(\"hi\")\nend\n", "does not understand \"popup\"");
  refused("def a():\n  movel(p[0.1,0.2], a=1, v=0.1)\nend\n", "line 2");
  refused("def a():\n  servoj([0,0,0,0,0,0], t=0.002, lookahead_time=0.5, gain=300)\nend\n",
          "lookahead_time");
  refused("def a():\n  sleep(1\nend\n", "line 2");
  // Not a def/end program: refused by the client before sending.
  EXPECT_THROW(send_script("127.0.0.1", sim.script_port(), "movej([0,0,0,0,0,0])\n"), InputError);
  urscript::Program p;
  urscript::CompileError e;
  EXPECT_FALSE(urscript::parse_program("def a():\nmovej([0,0,0,0,0,0])\nend\n", p, e));
  EXPECT_EQ(e.line, 2);  // not indented
  EXPECT_TRUE(
      urscript::parse_program("def a():\n  # comment\n  set_tcp(p[0,0,0.1,0,3.14,0])\n  "
                              "movej([0,-1.5,1.5,-1.5,-1.5,0], a=1.4, v=1.05)\n"
                              "  movep(p[0.3,0.1,0.4,0,3.14,0], a=0.5, v=0.1, r=0.001)\n  "
                              "write_output_integer_register(24, 2)\n"
                              "  textmsg(\"done\")\nend\n",
                              p, e))
      << e.message;
  EXPECT_EQ(p.name, "a");
  EXPECT_EQ(p.statements, 5u);
  EXPECT_EQ(p.motion_commands, 2u);
}

TEST(SimRobot, movej_takes_the_trapezoid_time_of_the_leading_joint) {
  SimRobot sim(test::sim_options("ur10"));
  sim.start();
  const rtde::RobotState before = sim.state();
  // 0.2 rad at a = 2 rad/s2 never reaches v = 1 rad/s: triangular, 2 sqrt(0.2 / 2) = 0.632 s.
  ASSERT_TRUE(sim.run_program(
      "def m():\n  movej([0.2,-1.5708,1.5708,-1.5708,-1.5708,0], a=2, v=1)\nend\n"));
  ASSERT_TRUE(sim.wait_idle(5));
  const rtde::RobotState after = sim.state();
  EXPECT_NEAR(after.actual_q[0], 0.2, 1e-12);
  // The program ends on the first period at rest: within two periods of the profile's end.
  EXPECT_NEAR(after.timestamp - before.timestamp, 0.632, 0.2);  // (the start waits for a tick)
}

TEST(SimRobot, a_protective_stop_halts_the_arm_until_unlocked) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  ASSERT_TRUE(sim.run_program(
      "def m():\n  movej([1.0,-1.5708,1.5708,-1.5708,-1.5708,0], a=0.5, v=0.5)\nend\n"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sim.protective_stop();
  const double q_stop = sim.state().actual_q[0];
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(sim.state().actual_q[0], q_stop);
  EXPECT_EQ(sim.state().safety_status, 3);
  DashboardClient d("127.0.0.1", sim.dashboard_port());
  EXPECT_EQ(d.command("safetystatus"), "Safetystatus: PROTECTIVE_STOP");
  EXPECT_EQ(d.command("play"), "Failed to execute: play");
  EXPECT_EQ(d.command("unlock protective stop"), "Protective stop releasing");
  EXPECT_EQ(d.command("play"), "Starting program");
  ASSERT_TRUE(sim.wait_idle(10));
  EXPECT_NEAR(sim.state().actual_q[0], 1.0, 1e-12);
}

TEST(SimRobot, commanding_a_joint_beyond_its_speed_is_a_protective_stop) {
  SimRobot sim(test::sim_options("ur10"));
  sim.start();
  // 1 rad in one 8 ms servoj step: through the smallest lookahead's filter the base moves 0.21
  // rad in the first period, 26 rad/s, far beyond its 120 deg/s.
  ASSERT_TRUE(
      sim.run_program("def m():\n  servoj([1.0,-1.5708,1.5708,-1.5708,-1.5708,0], t=0.008, "
                      "lookahead_time=0.03, gain=2000)\nend\n"));
  ASSERT_TRUE(sim.wait_idle(2));
  EXPECT_EQ(sim.state().safety_status, 3);
  EXPECT_NEAR(sim.state().actual_q[0], 0, 1e-12);  // it did not move
  bool reported = false;
  for (const std::string& e : sim.events())
    reported = reported || e.find("joint 1 speed limit") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(SimRobot, bad_options_are_refused) {
  SimRobotOptions o = test::sim_options("ur10");
  o.drop_rate = 1.5;
  EXPECT_THROW(SimRobot{o}, InputError);
  o = test::sim_options("ur11");
  EXPECT_THROW(SimRobot{o}, InputError);
  o = test::sim_options("ur10");
  o.host = "not-an-address";
  SimRobot sim(o);
  EXPECT_THROW(sim.start(), InputError);
}

/// Runs a program on the simulator and returns register `reg` when it has finished.
int run_for_register(SimRobot& sim, const std::string& text, int reg, double timeout_s = 10) {
  urscript::CompileError e;
  EXPECT_TRUE(sim.run_program(text, &e)) << e.message;
  EXPECT_TRUE(sim.wait_idle(timeout_s));
  return sim.state().output_int_register[static_cast<std::size_t>(reg)];
}

std::string ramp_program(double lookahead, double gain) {
  // The base ramps at 0.2 rad/s for 1 s through servoj; right after the last target the
  // program writes where the base is, in microradians.
  char buf[700];
  std::snprintf(buf, sizeof buf,
                "def ramp():\n  movej([0, -1.5708, 1.5708, -1.5708, -1.5708, 0], a=1, v=1)\n"
                "  local t = 0\n  while t < 0.999:\n    t = t + 0.002\n"
                "    servoj([0.2 * t, -1.5708, 1.5708, -1.5708, -1.5708, 0], t=0.002, "
                "lookahead_time=%g, gain=%g)\n  end\n  local q = get_actual_joint_positions()\n"
                "  write_output_integer_register(25, floor(q[0] * 1000000))\n  sleep(0.5)\nend\n",
                lookahead, gain);
  return buf;
}

TEST(SimRobot, servoj_runs_behind_its_targets_by_lookahead_and_gain) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  // A user measured about 34 ms (17 periods) at lookahead 0.03 s on an e-Series
  // (Universal_Robots_Client_Library#86); the model: lookahead + 1/gain - one period.
  const double lag_small = (0.2 - run_for_register(sim, ramp_program(0.03, 300), 25) * 1e-6) / 0.2;
  EXPECT_NEAR(lag_small, 0.03 + 1.0 / 300 - 0.002, 0.001);
  EXPECT_NEAR(lag_small, 0.034, 0.004);
  const double lag_default = (0.2 - run_for_register(sim, ramp_program(0.1, 300), 25) * 1e-6) / 0.2;
  EXPECT_NEAR(lag_default, 0.1 + 1.0 / 300 - 0.002, 0.002);
  const double lag_stiff = (0.2 - run_for_register(sim, ramp_program(0.03, 2000), 25) * 1e-6) / 0.2;
  EXPECT_LT(lag_stiff, lag_small);
  EXPECT_EQ(sim.state().safety_status, 1);
}

TEST(SimRobot, speedj_accelerates_at_its_a_and_past_the_arms_limit_is_a_protective_stop) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  // a = 1 rad/s² for 0.25 s toward 0.5 rad/s: 0.25 rad/s.
  const int speed = run_for_register(
      sim,
      "def s():\n  speedj([0.5, 0, 0, 0, 0, 0], 1.0, 0.25)\n"
      "  local v = get_actual_joint_speeds()\n"
      "  write_output_integer_register(26, floor(v[0] * 1000000 + 0.5))\n  stopj(1.0)\nend\n",
      26);
  EXPECT_NEAR(speed * 1e-6, 0.25, 0.002);
  EXPECT_NEAR(sim.state().actual_qd[0], 0, 1e-9);  // stopj brought it to rest
  EXPECT_EQ(sim.state().safety_status, 1);
  // 1 rad/s in one period is 500 rad/s²: the arm stops.
  ASSERT_TRUE(sim.run_program("def s():\n  speedj([1, 0, 0, 0, 0, 0], 1000, 0.1)\nend\n"));
  ASSERT_TRUE(sim.wait_idle(2));
  EXPECT_EQ(sim.state().safety_status, 3);
  bool reported = false;
  for (const std::string& e : sim.events())
    reported = reported || e.find("joint 1 acceleration limit") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(SimRobot, a_program_with_too_many_motion_commands_is_refused_like_a_controller_refuses_it) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  std::string text = "def long_one():\n";
  for (int k = 0; k < 2600; ++k)
    text +=
        "  servoj([0,-1.5708,1.5708,-1.5708,-1.5708,0], t=0.002, lookahead_time=0.1, "
        "gain=300)\n";
  text += "end\n";
  try {
    send_script("127.0.0.1", sim.script_port(), text);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too large for the controller: 2600 motion commands"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(sim.program_running());
  // With the limit lifted it runs (and compiling 2,602 lines takes its time first).
  SimRobotOptions o = test::sim_options("ur10e");
  o.max_motion_commands = 0;
  SimRobot free(o);
  free.start();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(free.run_program(text));
  ASSERT_TRUE(free.wait_idle(20));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(took, o.compile_s + 2602 * o.compile_s_per_line + 2600 * 0.002 - 0.05);
}

TEST(SimRobot, in_local_control_the_script_port_ignores_programs_and_the_dashboard_refuses) {
  SimRobotOptions o = test::sim_options("ur5e");
  o.local_control = true;
  SimRobot sim(o);
  sim.start();
  send_script("127.0.0.1", sim.script_port(),
              "def a():\n  movej([0.2,-1.5708,1.5708,-1.5708,-1.5708,0], a=1, v=1)\nend\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_FALSE(sim.program_running());
  EXPECT_NEAR(sim.state().actual_q[0], 0, 1e-12);
  DashboardClient d("127.0.0.1", sim.dashboard_port());
  EXPECT_EQ(d.command("is in remote control"), "false");
  EXPECT_EQ(d.command("robotmode"), "Robotmode: RUNNING");
  EXPECT_EQ(d.command("play").rfind("Command is not allowed due to safety reasons", 0), 0u);
  try {
    require_remote_control("127.0.0.1", sim.dashboard_port());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Remote Control"), std::string::npos) << e.what();
  }
  // Remote control passes; a CB3 has no such mode.
  SimRobot remote(test::sim_options("ur5e"));
  remote.start();
  EXPECT_NO_THROW(require_remote_control("127.0.0.1", remote.dashboard_port()));
  SimRobotOptions cb3 = test::sim_options("ur5");
  cb3.local_control = true;
  EXPECT_THROW(SimRobot{cb3}, InputError);
}

TEST(SimRobot, a_program_talks_over_a_socket_from_a_thread_of_its_own) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  net::Listener peer("127.0.0.1", 0);
  const std::string text =
      "def talk():\n"
      "  global got = 0\n"
      "  thread rx():\n"
      "    local m = socket_read_ascii_float(3, \"s\", 2)\n"
      "    got = m[0] * 100 + m[1] + m[2] + m[3]\n"
      "  end\n"
      "  if not socket_open(\"127.0.0.1\", " +
      std::to_string(peer.port()) +
      ", \"s\"):\n"
      "    halt\n"
      "  end\n"
      "  socket_send_line(\"hello\", \"s\")\n"
      "  h = run rx()\n"
      "  join h\n"
      "  write_output_integer_register(27, got)\n"
      "  socket_close(\"s\")\n"
      "end\n";
  ASSERT_TRUE(sim.run_program(text));
  net::Socket s = peer.accept(2000);
  ASSERT_TRUE(s.valid());
  net::LineReader lines(s);
  std::string line;
  ASSERT_TRUE(lines.read_line(line, 2000));
  EXPECT_EQ(line, "hello");
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the thread waits, periods pass
  ASSERT_TRUE(s.send_all("(1.5, 2, 3.5)\n"));
  ASSERT_TRUE(sim.wait_idle(5));
  EXPECT_EQ(sim.state().output_int_register[27], 307);
  // A port nobody listens on: socket_open says False.
  std::uint16_t closed_port = 0;
  {
    net::Listener gone("127.0.0.1", 0);
    closed_port = gone.port();
  }
  ASSERT_TRUE(sim.run_program("def c():\n  if not socket_open(\"127.0.0.1\", " +
                              std::to_string(closed_port) +
                              ", \"s\"):\n    write_output_integer_register(28, 1)\n  end\nend\n"));
  ASSERT_TRUE(sim.wait_idle(5));
  EXPECT_EQ(sim.state().output_int_register[28], 1);
}

TEST(SimRobot, a_runtime_error_stops_the_program_and_the_sender_hears_its_line) {
  SimRobot sim(test::sim_options("ur10e"));
  sim.start();
  try {
    send_script("127.0.0.1", sim.script_port(),
                "def a():\n  local l = [1, 2]\n  sleep(0.01)\n  x = l[5]\nend\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(sim.program_running());
  // A program that computes forever without giving the arm a period is stopped, and the
  // controller's clock goes on.
  const double before = sim.state().timestamp;
  ASSERT_TRUE(sim.run_program("def spin():\n  x = 0\n  while True:\n    x = x + 1\n  end\nend\n"));
  ASSERT_TRUE(sim.wait_idle(20));
  bool reported = false;
  for (const std::string& e : sim.events())
    reported = reported || e.find("too much behind") != std::string::npos;
  EXPECT_TRUE(reported);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_GT(sim.state().timestamp, before);
}

}  // namespace
}  // namespace lightpaint

namespace lightpaint {
namespace {

TEST(SimRobot, garbage_on_every_port_does_not_break_it) {
  SimRobot sim(test::sim_options("ur10"));
  sim.start();
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    std::vector<std::uint8_t> junk(1 + rng() % 300);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    if (k % 3 == 0) junk[0] = 0, junk[1] = 2;  // a size under the header's
    for (std::uint16_t port : {sim.rtde_port(), sim.script_port(), sim.dashboard_port()}) {
      net::Socket s = net::connect_tcp("127.0.0.1", port, 1000);
      s.send_all(junk);
    }
  }
  // Random text to the URScript parser: refused or accepted, never a crash.
  const std::string alphabet = "def end():[],p=.0123456789 movejservoj\n\t#\"abc-+e";
  for (int k = 0; k < 2000; ++k) {
    std::string text = k % 2 ? "def a():\n  " : "";
    for (int i = 0; i < 60; ++i) text += alphabet[rng() % alphabet.size()];
    urscript::Program p;
    urscript::CompileError e;
    if (!urscript::parse_program(text, p, e)) {
      EXPECT_FALSE(e.message.empty());
    }
  }
  // Still a controller.
  RtdeClientOptions o;
  o.port = sim.rtde_port();
  RtdeClient c(o);
  c.start();
  EXPECT_GT(c.wait_newer(0, std::chrono::milliseconds(500)), 0u);
  DashboardClient d("127.0.0.1", sim.dashboard_port());
  EXPECT_EQ(d.command("robotmode"), "Robotmode: RUNNING");
}

}  // namespace
}  // namespace lightpaint
