// lightpaint program, robot and sim-robot as a user runs them: the figures, the refusals and bad
// input (exit status 2, nothing written), and a shoot on loopback against the simulator.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "cli_util.hpp"
#include "lightpaint/robot/socket.hpp"

namespace {

const std::string kTriceratops = std::string(LIGHTPAINT_TEST_DATA) + "/triceratops.off";
const std::string kMount = "--mount 0,0,40,3.14159265,0,0";

/// One plan for every test here (planning takes a second).
const fs::path& plan_file() {
  static const fs::path p = [] {
    const fs::path dir = temp_dir("robot-plan");
    const Result r = run("plan " + kTriceratops + " --size 120 --exposure 4 --out " +
                         (dir / "plan.json").string());
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / "plan.json";
  }();
  return p;
}

TEST(CliProgram, writes_a_checked_program_and_reports_its_figures) {
  const fs::path dir = temp_dir("program");
  const fs::path out = dir / "sweep.script";
  Result r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
                 " --exposure 12 --out " + out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"duration_s", "lit_duration_s", "max_tcp_speed_mm_s", "max_joint_speed_deg_s",
        "min_singularity_margin", "reachable", "waypoints"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["reachable"], true);
  EXPECT_NEAR(j["lit_duration_s"].get<double>(), 12, 0.05);
  EXPECT_GT(j["duration_s"].get<double>(), 12);
  EXPECT_EQ(j["strategy"], "spline");
  const std::string text = slurp(out);
  EXPECT_EQ(text.rfind("def lightpaint_sweep():", 0), 0u);
  EXPECT_EQ(j["script_lines"].get<std::size_t>(),
            static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
  EXPECT_EQ(j["script_bytes"].get<std::size_t>(), text.size());
  // One line per segment and a fixed player: small whatever the controller's rate.
  EXPECT_LT(j["script_lines"].get<std::size_t>(), j["segments"].get<std::size_t>() + 60);
  EXPECT_EQ(j["motion_commands"], 2);  // movej and the player's speedj
  EXPECT_LE(j["spline_error_mm"].get<double>(), 0.05);
  EXPECT_LE(j["spline_error_deg"].get<double>(), 0.02);
  EXPECT_NEAR(j["payload_kg"].get<double>(), 0.682 + 0.3, 1e-9);  // the iPad and the mount
  EXPECT_NE(text.find("set_payload(0.9820"), std::string::npos);

  r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
          " --exposure 12 --strategy movep --dry-run --out " + (dir / "p.script").string() +
          " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = nlohmann::json::parse(r.out);
  EXPECT_EQ(m["strategy"], "movep");
  EXPECT_GT(m["waypoints"].get<int>(), 2);
  EXPECT_NE(slurp(dir / "p.script").find("movep(p["), std::string::npos);
  EXPECT_NE(slurp(dir / "p.script").find("write_output_integer_register(24, 3)"),
            std::string::npos);
}

TEST(CliProgram, an_impossible_sweep_is_refused_and_nothing_is_written) {
  const fs::path dir = temp_dir("refuse");
  const fs::path out = dir / "sweep.script";
  Result r = run("program " + plan_file().string() + " --robot ur10 " + kMount +
                 " --exposure 0.2 --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot do this sweep"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--exposure"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // With --json the figures and the problems still come out, and the status is still 2.
  r = run("program " + plan_file().string() + " --robot ur3 " + kMount + " --out " + out.string() +
          " --json");
  EXPECT_EQ(r.code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["feasible"], false);
  EXPECT_FALSE(j["problems"].empty());
  EXPECT_FALSE(fs::exists(out));
}

TEST(CliPlan, robot_places_the_model_where_the_arm_passes_every_check) {
  // plan --robot searches the place and heading (position_searched), and the program written
  // from that plan passes every check; with --position only the heading is searched.
  const fs::path dir = temp_dir("plan-robot");
  const std::string plan = (dir / "placed.json").string();
  Result r = run("plan " + kTriceratops + " --size 120 --exposure 3 --robot ur5e " + kMount +
                 " --out " + plan + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& pl = j["placement"];
  EXPECT_EQ(pl["robot"], "ur5e");
  EXPECT_TRUE(pl["position_searched"].get<bool>());
  EXPECT_TRUE(pl["feasible"].get<bool>());
  EXPECT_EQ(pl["tried"].get<int>(), 31 * 24);
  EXPECT_GT(pl["coarse_feasible"].get<int>(), 0);
  r = run("program " + plan + " --robot ur5e " + kMount + " --out " +
          (dir / "placed.script").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["feasible"].get<bool>());

  r = run("plan " + kTriceratops + " --size 120 --exposure 3 --robot ur5e " + kMount +
          " --position 450,0,350 --out " + (dir / "fixed.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json fixed = nlohmann::json::parse(r.out)["placement"];
  EXPECT_FALSE(fixed["position_searched"].get<bool>());
  EXPECT_EQ(fixed["tried"].get<int>(), 24);
  EXPECT_NEAR(fixed["position_mm"][0].get<double>(), 450, 1e-9);
  EXPECT_NEAR(fixed["position_mm"][2].get<double>(), 350, 1e-9);

  // Bad input: --robot without --mount, and --robot with --heading.
  r = run("plan " + kTriceratops + " --robot ur5e --out " + (dir / "bad.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--robot and --mount go together"), std::string::npos) << r.err;
  r = run("plan " + kTriceratops + " --robot ur5e " + kMount + " --heading 30 --out " +
          (dir / "bad.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("leave --heading out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

TEST(CliProgram, each_kind_of_bad_input_is_a_clear_error) {
  const fs::path dir = temp_dir("program-bad");
  const std::string plan = plan_file().string(), out = " --out " + (dir / "s.script").string();
  std::ofstream(dir / "bad.json") << "{\"setup\": \"display-on-robot\", \"T_ee_display\": [1, 2]}";
  std::ofstream(dir / "kinetic.json")
      << "{\"setup\": \"camera-on-robot\", \"T_ee_camera\": [1,0,0,0, 0,1,0,0, 0,0,1,0.05, "
         "0,0,0,1],"
         " \"T_base_display\": [1,0,0,0.5, 0,1,0,0, 0,0,1,0.3, 0,0,0,1]}";
  std::ofstream(dir / "notjson.json") << "{boxes: ";
  std::ofstream(dir / "noboxes.json") << "{\"box\": []}";
  std::ofstream(dir / "nocenter.json") << "{\"boxes\": [{\"size_mm\": [1, 2, 3]}]}";
  std::ofstream(dir / "flat.json")
      << "{\"boxes\": [{\"center_mm\": [0, 0, 0], \"size_mm\": [100, 0, 100]}]}";
  // A 2 m wall through the whole workspace in front of the robot.
  std::ofstream(dir / "wall.json") << "{\"boxes\": [{\"name\": \"wall\", \"center_mm\": [500, 0, "
                                      "500], \"size_mm\": [20, 4000, 2000]}]}";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"program /no/such/plan.json " + kMount, "no/such"},
      {"program " + plan + " --robot ur11 " + kMount, "ur11"},
      {"program " + plan, "--handeye"},
      {"program " + plan + " --handeye x.json " + kMount, "--handeye"},
      {"program " + plan + " " + kMount + " --strategy movel", "movel"},
      {"program " + plan + " --mount 1,2,3", "--mount"},
      {"program " + plan + " " + kMount + " --slow 2", "--slow"},
      {"program " + plan + " " + kMount + " --exposure -1", "--exposure"},
      {"program " + plan + " --handeye " + (dir / "bad.json").string(), "T_ee_display"},
      {"program " + plan + " --handeye " + (dir / "kinetic.json").string(), "lightpaint kinetic"},
      {"program " + plan + " --robot ur10 " + kMount + " --servo-hz 500", "--servo-hz"},
      {"program " + plan + " " + kMount + " --clearance -5", "--clearance"},
      {"program " + plan + " " + kMount + " --floor nan", "--floor"},
      {"program " + plan + " " + kMount + " --obstacles /no/such/obstacles.json", "obstacles"},
      {"program " + plan + " " + kMount + " --obstacles " + (dir / "notjson.json").string(),
       "not valid JSON"},
      {"program " + plan + " " + kMount + " --obstacles " + (dir / "noboxes.json").string(),
       "\"boxes\""},
      {"program " + plan + " " + kMount + " --obstacles " + (dir / "nocenter.json").string(),
       "center_mm"},
      {"program " + plan + " " + kMount + " --obstacles " + (dir / "flat.json").string(),
       "positive"},
      // An obstacle where the display passes: refused, saying which part meets it.
      {"program " + plan + " " + kMount + " --obstacles " + (dir / "wall.json").string(), "wall"},
  };
  for (const auto& [args, word] : cases) {
    const Result r = run(args + out);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(word), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "s.script"));
}

TEST(CliRobot, bad_robot_and_simulator_flags_are_clear_errors) {
  Result r = run("robot record --robot 127.0.0.1 --port 1 --duration 1 --out x.csv");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot connect to 127.0.0.1:1"), std::string::npos) << r.err;
  r = run("robot record --robot 127.0.0.1 --port 70000 --out x.csv");
  EXPECT_EQ(r.code, 2);
  r = run("sim-robot --drop-rate 2 --duration 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--drop-rate"), std::string::npos) << r.err;
  r = run("sim-robot --robot ur11 --duration 1");
  EXPECT_EQ(r.code, 2);
  r = run("sim-robot --duration nan");  // used to run forever
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--duration"), std::string::npos) << r.err;
  r = run("robot send /no/such.script --robot 127.0.0.1");
  EXPECT_EQ(r.code, 2);
}

/// lightpaint sim-robot in the background on free ports.
class Simulator {
 public:
  explicit Simulator(std::vector<std::string> extra = {}) {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], 1);
      close(fds[0]);
      std::vector<std::string> args = {LIGHTPAINT_BINARY,
                                       "sim-robot",
                                       "--robot",
                                       "ur10e",
                                       "--rtde-port",
                                       "0",
                                       "--script-port",
                                       "0",
                                       "--dashboard-port",
                                       "0",
                                       "--quiet",
                                       "--duration",
                                       "120"};
      args.insert(args.end(), extra.begin(), extra.end());
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(LIGHTPAINT_BINARY, argv.data());
      _exit(127);
    }
    close(fds[1]);
    std::string line;
    char c;
    while (read(fds[0], &c, 1) == 1 && c != '\n') line += c;
    close(fds[0]);
    ports_ = nlohmann::json::parse(line);
  }
  ~Simulator() {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  std::string port(const char* name) const { return std::to_string(ports_[name].get<int>()); }
  /// The flags that point a lightpaint command at it.
  std::string where() const {
    return " --robot 127.0.0.1 --rtde-port " + port("rtde_port") + " --script-port " +
           port("script_port") + " --dashboard-port " + port("dashboard_port");
  }

 private:
  pid_t pid_ = -1;
  nlohmann::json ports_;
};

TEST(CliRobot, a_shoot_on_loopback_records_a_pose_log_the_preview_reads) {
  const fs::path dir = temp_dir("shoot");
  const fs::path script = dir / "sweep.script", poses = dir / "poses.csv";
  Result r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
                 " --exposure 3 --max-joint-accel 40 --out " + script.string());
  ASSERT_EQ(r.code, 0) << r.err;
  Simulator sim;
  const std::string where = " --robot 127.0.0.1";
  r = run("robot dashboard robotmode" + where + " --port " + sim.port("dashboard_port"));
  EXPECT_EQ(r.out, "Robotmode: RUNNING\n") << r.err;
  r = run("robot run " + script.string() + where + " --rtde-port " + sim.port("rtde_port") +
          " --script-port " + sim.port("script_port") + " --dashboard-port " +
          sim.port("dashboard_port") + " --frequency 500 --out " + poses.string() + " --plan " +
          plan_file().string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["controller_rate_hz"].get<double>(), 500, 1e-9);
  EXPECT_NEAR(j["lit_duration_s"].get<double>(), 3, 0.05);
  EXPECT_LT(j["follow"]["max_mm"].get<double>(), 0.1);
  EXPECT_LT(j["follow"]["max_deg"].get<double>(), 0.05);
  const double lit_mm = nlohmann::json::parse(slurp(plan_file()))["path"]["lit_length_mm"];
  EXPECT_NEAR(j["follow"]["lit_speed_mm_s"].get<double>(), lit_mm / 3, 0.01 * lit_mm / 3);
  const std::string csv = slurp(poses);
  EXPECT_EQ(csv.rfind("t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 1500);
  r = run("robot dashboard programState" + where + " --port " + sim.port("dashboard_port"));
  EXPECT_EQ(r.out.rfind("STOPPED", 0), 0u) << r.out;
  // A program the controller rejects: the robot's reason, exit status 1.
  std::ofstream(dir / "bad.script") << "def bad():\n  fly()\nend\n";
  r = run("robot send " + (dir / "bad.script").string() + where + " --port " +
          sim.port("script_port") + " --dashboard-port " + sim.port("dashboard_port"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("fly"), std::string::npos) << r.err;
  // The recorded log drives the preview (docs/preview.md's pose-log format).
  r = run("preview " + plan_file().string() + " --pose-log " + poses.string() + " --out " +
          (dir / "photo.png").string() + " --image-size 320x240 --json");
  EXPECT_EQ(r.code, 0) << r.err;
}

const fs::path& shoot_script() {
  static const fs::path p = [] {
    const fs::path script = temp_dir("shoot-program") / "sweep.script";
    const Result r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
                         " --exposure 3 --max-joint-accel 40 --out " + script.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return script;
  }();
  return p;
}

// The last line of a command's stdout as JSON (the shoot's summary).
nlohmann::json last_json(const std::string& out) {
  std::string t = out;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return nlohmann::json::parse(
      t.substr(t.rfind('\n') == std::string::npos ? 0 : t.rfind('\n') + 1));
}

TEST(CliRobot, the_real_controllers_refusals_are_met_before_anything_moves) {
  const fs::path dir = temp_dir("controller");
  // The old servoj program of a 3 s sweep at 500 Hz: over a controller's limit. robot run warns
  // before sending, and the simulator refuses it as a controller would.
  const fs::path servo = dir / "servo.script";
  Result r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
                 " --exposure 3 --strategy servoj --out " + servo.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("motion commands"), std::string::npos) << r.err;
  {
    Simulator sim;
    r = run("robot run " + servo.string() + sim.where() + " --frequency 500");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("too large for the controller"), std::string::npos) << r.err;
  }
  // An e-Series in local control: refused before anything is sent, saying how to switch.
  const fs::path spline = dir / "spline.script";
  r = run("program " + plan_file().string() + " --robot ur10e " + kMount + " --exposure 3 --out " +
          spline.string());
  ASSERT_EQ(r.code, 0) << r.err;
  {
    Simulator local({"--local-control"});
    r = run("robot run " + spline.string() + local.where());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("Local control"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("Remote Control"), std::string::npos) << r.err;
    r = run("shoot " + plan_file().string() + " " + spline.string() + local.where() +
            " --display none --out " + (dir / "shot").string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(fs::exists(dir / "shot" / "poses.csv"));
  }
  // A stream program: its control script and segments; its port taken is refused before
  // anything is sent.
  const fs::path stream = dir / "stream.script";
  r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
          " --exposure 3 --strategy stream --stream-port 0 --out " + stream.string());
  EXPECT_EQ(r.code, 2) << r.err;  // port 0: not a port the script can connect back to
  lightpaint::net::Listener taken("127.0.0.1", 0);
  r = run("program " + plan_file().string() + " --robot ur10e " + kMount +
          " --exposure 3 --strategy stream --stream-port " + std::to_string(taken.port()) +
          " --out " + stream.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(nlohmann::json::parse(r.out)["script_lines"].get<int>(), 200);
  EXPECT_TRUE(fs::exists(dir / "stream.script.segments.csv"));
  {
    Simulator sim;
    r = run("robot run " + stream.string() + sim.where());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--stream-port"), std::string::npos) << r.err;
    r = run("robot dashboard programState --robot 127.0.0.1 --port " + sim.port("dashboard_port"));
    EXPECT_EQ(r.out.rfind("STOPPED <unnamed>", 0), 0u) << r.out;  // nothing was sent
  }
  // The export: a moving scene is glTF.
  r = run("program " + plan_file().string() + " --robot ur10e " + kMount + " --exposure 3 --out " +
          spline.string() + " --export " + (dir / "cell.obj").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(".glb"), std::string::npos) << r.err;
  r = run("program " + plan_file().string() + " --robot ur10e " + kMount + " --exposure 3 --out " +
          spline.string() + " --export " + (dir / "cell.glb").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(r.out)["export"]["keyframes"].get<int>(), 100);
  EXPECT_GT(fs::file_size(dir / "cell.glb"), 100000u);
}

TEST(CliShoot, runs_the_program_with_the_display_and_the_shutter_and_keeps_the_record) {
  const fs::path dir = temp_dir("shoot-ok");
  const fs::path shutter = dir / "shutter.txt", out = dir / "shot";
  Simulator sim;
  const std::string hook = "echo $LIGHTPAINT_EVENT >> " + shutter.string();
  const Result r =
      run("shoot " + plan_file().string() + " " + shoot_script().string() + sim.where() +
          " --display none --out " + out.string() + " --image-size 480x270 --on-lit-start '" +
          hook + "' --on-lit-end '" + hook + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = last_json(r.out);
  EXPECT_EQ(j["end"], "finished");
  // The shutter opened before the light (1 s, in the run-up) and closed after it, once each.
  EXPECT_EQ(slurp(shutter), "lit-start\nlit-end\n");
  ASSERT_EQ(j["hooks"].size(), 2u);
  EXPECT_EQ(j["hooks"][0]["exit_status"], 0);
  EXPECT_NEAR(j["hooks"][0]["lead_s"].get<double>(), 1.0, 0.1);  // --shutter-lead's default
  EXPECT_GT(j["hooks"][1]["started_s"].get<double>(), j["lit_end_s"].get<double>() - 0.05);
  EXPECT_NEAR(j["lit_duration_s"].get<double>(), 3, 0.1);
  EXPECT_LT(j["follow"]["max_mm"].get<double>(), 0.1);
  EXPECT_EQ(j["live"]["stale_lit"], 0);
  EXPECT_GT(j["samples"].get<int>(), 3 * 400);  // 500 Hz
  // The photo of what was shown: a frame a refresh through the 3 s, the light where it belongs.
  EXPECT_NEAR(j["preview"]["frames"].get<double>(), 3 * 60, 6);
  EXPECT_LT(j["preview"]["mean_displacement_mm"].get<double>(), 0.1);
  for (const char* f : {"frames.csv", "poses.csv", "shoot.json", "shown.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "shoot.json"))["end"], "finished");
  EXPECT_EQ(slurp(out / "poses.csv").rfind("t_s,x_mm,y_mm,z_mm,rx,ry,rz\n", 0), 0u);
  // A second shoot into the same folder would lose the first: refused.
  const Result again = run("shoot " + plan_file().string() + " " + shoot_script().string() +
                           sim.where() + " --display none --out " + out.string());
  EXPECT_EQ(again.code, 2) << again.err;
  EXPECT_NE(again.err.find("has a shoot in it already"), std::string::npos) << again.err;
}

TEST(CliShoot, a_protective_stop_or_an_interrupt_stops_it_dark_with_the_shutter_closed) {
  const fs::path dir = temp_dir("shoot-stop");
  {
    // The arm stops 1 s into the light.
    Simulator sim({"--faults-after-lit", "--protective-stop-at", "1"});
    const fs::path shutter = dir / "a.txt";
    const Result r =
        run("shoot " + plan_file().string() + " " + shoot_script().string() + sim.where() +
            " --display none --no-preview --out " + (dir / "a").string() +
            " --on-lit-end 'echo closed > " + shutter.string() + "' --json");
    EXPECT_EQ(r.code, 1) << r.err;
    const auto j = last_json(r.out);
    EXPECT_EQ(j["end"], "protective_stop");
    EXPECT_NE(j["reason"].get<std::string>().find("protective stop"), std::string::npos);
    EXPECT_EQ(slurp(shutter), "closed\n");
    EXPECT_TRUE(fs::exists(dir / "a" / "frames.csv"));
    // About a second of light, not three.
    EXPECT_NEAR(j["live"]["lit"].get<double>() / 500, 1, 0.3);
  }
  {
    // The operator's Ctrl-C, 1.5 s after the run-up began (sent by the shutter command itself).
    Simulator sim;
    const fs::path shutter = dir / "b.txt";
    const Result r = run("shoot " + plan_file().string() + " " + shoot_script().string() +
                         sim.where() + " --display none --no-preview --out " +
                         (dir / "b").string() + " --on-lit-start 'sleep 1.5; kill -INT $PPID' " +
                         "--on-lit-end 'echo closed > " + shutter.string() + "' --json");
    EXPECT_EQ(r.code, 130) << r.err;
    const auto j = last_json(r.out);
    EXPECT_EQ(j["end"], "interrupted");
    EXPECT_EQ(slurp(shutter), "closed\n");
    const Result state =
        run("robot dashboard programState --robot 127.0.0.1 --port " + sim.port("dashboard_port"));
    EXPECT_EQ(state.out.rfind("STOPPED", 0), 0u) << state.out;
  }
  {
    // A shutter command that fails: the shot would be lost, so the program is stopped.
    Simulator sim;
    const Result r = run("shoot " + plan_file().string() + " " + shoot_script().string() +
                         sim.where() + " --display none --no-preview --out " +
                         (dir / "c").string() + " --on-lit-start 'exit 3' --json");
    EXPECT_EQ(r.code, 1) << r.err;
    const auto j = last_json(r.out);
    EXPECT_EQ(j["end"], "hook_failed");
    EXPECT_NE(j["reason"].get<std::string>().find("exit status 3"), std::string::npos);
    EXPECT_EQ(j["live"]["lit"], 0);  // stopped in the run-up, before any light
  }
}

TEST(CliRobot, run_notices_a_protective_stop_at_once) {
  const std::string script = shoot_script().string();  // made first: not part of the time
  Simulator sim({"--faults-after-lit", "--protective-stop-at", "0.5"});
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = run("robot run " + script + sim.where() + " --timeout 60");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("protective stop"), std::string::npos) << r.err;
  EXPECT_LT(s, 30);  // not the --timeout
}

TEST(CliShoot, each_kind_of_bad_input_is_a_clear_error_and_the_robot_does_not_move) {
  const fs::path dir = temp_dir("shoot-bad");
  const std::string plan = plan_file().string(), script = shoot_script().string();
  std::ofstream(dir / "not.script") << "movej([0,0,0,0,0,0])\n";
  fs::create_directories(dir / "used");
  std::ofstream(dir / "used" / "frames.csv") << "x\n";
  std::ofstream(dir / "file") << "x\n";
  Simulator sim;
  const std::string tail = " --display none --out " + (dir / "out").string();
  struct Case {
    std::string args, says;
    int code;
  };
  const std::vector<Case> cases = {
      {"shoot " + plan + " " + script + " --display none", "--robot", 2},
      {"shoot " + plan + " " + script + sim.where() + " --clock" + tail, "", 2},
      {"shoot " + plan + " " + script + sim.where() + " --duration 5" + tail, "--duration", 2},
      {"shoot " + plan + " " + (dir / "missing.script").string() + sim.where() + tail,
       "missing.script", 2},
      {"shoot " + plan + " " + (dir / "not.script").string() + sim.where() + tail, "def", 2},
      {"shoot " + plan + " " + script + sim.where() + " --display none --out " +
           (dir / "used").string(),
       "has a shoot in it already", 2},
      {"shoot " + plan + " " + script + sim.where() + " --display none --out " +
           (dir / "file" / "x").string(),
       "cannot create", 2},
      {"shoot " + plan + " " + script + sim.where() + " --view sideways" + tail, "sideways", 2},
      {"shoot " + (dir / "missing.json").string() + " " + script + sim.where() + tail,
       "missing.json", 2},
      // Not the input's fault: status 1.
      {"shoot " + plan + " " + script + " --robot 127.0.0.1 --rtde-port 1" + tail, "", 1},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "frames.csv")) << c.args;
  }
  // The robot never moved.
  const Result state =
      run("robot dashboard programState --robot 127.0.0.1 --port " + sim.port("dashboard_port"));
  EXPECT_EQ(state.out.rfind("STOPPED", 0), 0u) << state.out;
  // An arm that is not powered: what to do, status 1, nothing sent.
  Simulator off({"--power-off"});
  const Result r = run("shoot " + plan + " " + script + off.where() + tail);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("power it on"), std::string::npos) << r.err;
}

}  // namespace

// --- kinetic photography
// --------------------------------------------------------------------------

const std::string kTv = "2400,0,1000,-1.2092,1.2092,-1.2092";  // the 50" TV facing the arm

/// The triceratops at 600 mm planned for the TV, for kinetic photography (5 s).
const fs::path& kinetic_plan() {
  static const fs::path p = [] {
    const fs::path dir = temp_dir("kinetic-plan");
    const Result r = run("plan " + kTriceratops + " --display tv-50 --size 600 --exposure 5 " +
                         "--kinetic --out " + (dir / "plan.json").string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("kinetic: the shortest straight sweep"), std::string::npos) << r.out;
    return dir / "plan.json";
  }();
  return p;
}

TEST(CliKinetic, studio_calibration_to_the_photo_of_the_recorded_camera_on_loopback) {
  const fs::path dir = temp_dir("kinetic-chain");
  const std::string st = (dir / "studio").string();
  // Photographs of the fixed TV's chessboard from robot-held camera poses, then the calibration.
  Result r = run("calibrate studio --setup camera-on-robot --display tv-50 --poses 10 --fixed " +
                 kTv + " --mount 0,0,250,0,0,0 --out " + st);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("calibrate hand-eye --samples " + st + "/samples.json --camera " + st +
          "/camera.json --out " + st + "/handeye.json --json");
  ASSERT_EQ(r.code, 0) << r.err;
  // The viewpoint, chosen without a pose given.
  const std::string kinetic = (dir / "kinetic.json").string();
  r = run("kinetic " + kinetic_plan().string() + " --handeye " + st + "/handeye.json --camera " +
          st + "/camera.json --robot ur10e --out " + kinetic + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto k = nlohmann::json::parse(r.out);
  ASSERT_EQ(k["viewpoints"].size(), 1u);
  const auto& v = k["viewpoints"][0];
  EXPECT_GE(v["min_fov_margin_percent"].get<double>(), 3);
  EXPECT_GE(v["min_display_distance_mm"].get<double>(), 300);
  EXPECT_TRUE(v["sweep"]["problems"].empty());
  // The program (the camera's path, checked), run on the simulated controller and recorded.
  const std::string script = (dir / "sweep.script").string(), poses = (dir / "poses.csv").string();
  r = run("program " + kinetic + " --out " + script + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["mode"], "kinetic");
  Simulator sim;
  r = run("robot run " + script + " --robot 127.0.0.1 --rtde-port " + sim.port("rtde_port") +
          " --script-port " + sim.port("script_port") + " --dashboard-port " +
          sim.port("dashboard_port") + " --frequency 500 --out " + poses + " --plan " + kinetic +
          " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto follow = nlohmann::json::parse(r.out)["follow"];
  EXPECT_LT(follow["max_mm"].get<double>(), 0.1);  // the recorded camera on its planned path
  EXPECT_NEAR(follow["lit_duration_s"].get<double>(), 5, 0.05);
  // The photo of what the recorded camera saw, against the plan's own.
  r = run("preview " + kinetic + " --pose-log " + poses + " --out " +
          (dir / "recorded.png").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto recorded = nlohmann::json::parse(r.out);
  r = run("preview " + kinetic + " --out " + (dir / "planned.png").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto planned = nlohmann::json::parse(r.out);
  EXPECT_GE(recorded["silhouette_iou"].get<double>(), 0.95);
  EXPECT_NEAR(recorded["silhouette_iou"].get<double>(), planned["silhouette_iou"].get<double>(),
              0.01);
  EXPECT_NEAR(recorded["mean_error_mm"].get<double>(), planned["mean_error_mm"].get<double>(), 0.1);
  // The shoot: the live display in kinetic mode on the arm's stream, the program, and the photo
  // of what the fixed display showed where the recorded camera was.
  const fs::path shot = dir / "shot";
  r = run("shoot " + kinetic + " " + script + sim.where() + " --display none --out " +
          shot.string() + " --image-size 480x270 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = last_json(r.out);
  EXPECT_EQ(j["end"], "finished");
  EXPECT_EQ(j["mode"], "kinetic");
  EXPECT_LT(j["follow"]["max_mm"].get<double>(), 0.1);  // the camera on its path
  EXPECT_NEAR(j["preview"]["frames"].get<double>(), 5 * 60, 10);
  EXPECT_GE(j["preview"]["silhouette_iou"].get<double>(), 0.9);
  EXPECT_LT(j["preview"]["mean_displacement_mm"].get<double>(), 0.5);
  EXPECT_TRUE(fs::exists(shot / "shown.png"));
}

TEST(CliKinetic, each_kind_of_bad_input_is_a_clear_error_and_nothing_is_written) {
  const fs::path dir = temp_dir("kinetic-bad");
  const std::string plan = kinetic_plan().string(), out = (dir / "k.json").string();
  std::ofstream(dir / "lp.json")  // a display-on-robot calibration
      << "{\"setup\": \"display-on-robot\", \"T_ee_display\": [1,0,0,0, 0,1,0,0, 0,0,1,0.05, "
         "0,0,0,1], \"T_base_camera\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]}";
  const std::string tv = " --display-pose " + kTv;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"kinetic " + plan, "where the display stands"},
      {"kinetic " + plan + tv + " --handeye " + (dir / "lp.json").string(), "not both"},
      {"kinetic " + plan + " --handeye " + (dir / "lp.json").string(), "display-on-robot"},
      {"kinetic " + plan + tv + " --view sideways", "sideways"},
      {"kinetic " + plan + tv + " --viewpoints 0", "--viewpoints"},
      {"kinetic " + plan + tv + " --focal-mm 0", "--focal-mm"},
      {"kinetic " + plan + tv + " --image-size 10x10", "16"},
      {"kinetic " + plan + tv + " --distance-factor 0.5", "--distance-factor"},
      {"kinetic " + plan + tv + " --view top,front --virtual-camera-pose 0,0,0,0,0,0",
       "cannot be taken"},
      {"kinetic " + plan + " --display-pose 9000,0,1000,-1.2092,1.2092,-1.2092",
       "no viewpoint lets the ur10"},
      {"kinetic /no/plan.json" + tv, "/no/plan.json"},
      {"kinetic " + plan + tv + " --out /no/such/folder/k.json", "does not exist"},
      {"kinetic " + plan + tv + " --robot ur11", "ur11"}};
  for (const auto& [args, what] : cases) {
    const Result r = run(args + (args.find("--out") == std::string::npos ? " --out " + out : ""));
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // A good kinetic file, then what program, preview and live refuse with it.
  Result r = run("kinetic " + plan + tv + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string script = (dir / "s.script").string();
  const std::vector<std::pair<std::string, std::string>> with_file = {
      {"program " + out + " --mount 0,0,40,0,0,0 --out " + script, "holds the rig"},
      {"program " + out + " --viewpoint 2 --out " + script, "1 viewpoint"},
      {"preview " + out + " --view front --out " + (dir / "p.png").string(), "kinetic file"},
      {"preview " + out + " --viewpoint 3 --out " + (dir / "p.png").string(), "1 viewpoint"},
      {"live " + out + " --clock --display none --duration 1 --handeye " +
           (dir / "lp.json").string(),
       "kinetic file"}};
  for (const auto& [args, what] : with_file) {
    const Result x = run(args);
    EXPECT_EQ(x.code, 2) << args;
    EXPECT_NE(x.err.find(what), std::string::npos) << args << ": " << x.err;
  }
  EXPECT_FALSE(fs::exists(script));
  // The live display takes it: the poses are the camera's (here the plan's clock along its path).
  r = run("live " + out + " --clock --display none --duration 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto live = last_json(r.out);
  EXPECT_EQ(live["mode"], "kinetic");
  EXPECT_GT(live["lit"].get<int>(), 0);
  // A light-painting plan whose display turns (the dino's curved path) swings the camera out of
  // the arm's reach: refused, with the advice to plan for kinetic photography.
  const std::string curved = (dir / "curved.json").string();
  r = run("plan " + std::string(LIGHTPAINT_TEST_DATA) +
          "/dino.off --display tv-50 --size 1000 --exposure 30 --out " + curved);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("kinetic " + curved + tv + " --out " + out + "2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("plan --kinetic"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "2"));
}

namespace capture {

// The cell of the rehearsal: a camera 1.5 m in front of a UR10e, 0.7 m up, looking at the arm
// and 15 degrees down; the iPad on the flange 30 mm out, its screen facing away from the flange.
const std::string kCamera = "1500,0,700,-1.0142,-1.0142,1.3217";
const std::string kDisplay = "0,0,30,3.14159,0,0";
// What the user measures roughly for calibrate poses.
const std::string kRough = " --fixed 1480,20,690,-1.0,-1.0,1.3 --mount 0,0,40,3.14,0,0";

// Rotation (degrees) and translation (mm) between two row-major 4x4 transforms.
std::pair<double, double> pose_error(const nlohmann::json& a, const nlohmann::json& b) {
  Eigen::Matrix4d A, B;
  for (int i = 0; i < 16; ++i) A(i / 4, i % 4) = a[i].get<double>(), B(i / 4, i % 4) = b[i];
  const Eigen::Matrix3d R = A.topLeftCorner<3, 3>().transpose() * B.topLeftCorner<3, 3>();
  return {Eigen::AngleAxisd(R).angle() * 180 / 3.14159265358979323846,
          (A.topRightCorner<3, 1>() - B.topRightCorner<3, 1>()).norm() * 1000};
}

// Runs lightpaint with `args` (no shell) and sends it SIGINT once `file` exists.
int run_interrupted(const std::vector<std::string>& args, const fs::path& file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<std::string> a = {LIGHTPAINT_BINARY};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    execv(LIGHTPAINT_BINARY, argv.data());
    _exit(127);
  }
  for (int i = 0; i < 1200 && !fs::exists(file); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace capture

TEST(CliCapture, from_nothing_to_handeye_in_three_commands_on_loopback_interrupted_and_resumed) {
  using namespace capture;
  const fs::path dir = temp_dir("capture");
  const std::string st = (dir / "studio").string(), out = (dir / "run").string();
  // The studio: where its camera stands and the display sits (truth.json), the camera's
  // intrinsics (camera.json); its own poses are not used.
  Result r = run("calibrate studio --setup display-on-robot --fixed " + kCamera + " --mount " +
                 kDisplay + " --no-images --poses 3 --out " + st);
  ASSERT_EQ(r.code, 0) << r.err;
  // 1. Poses the arm can hold, from rough guesses.
  const std::string poses = (dir / "poses.json").string();
  r = run("calibrate poses --camera " + st + "/camera.json" + kRough +
          " --count 12 --near-mm 500 --far-mm 900 --arm ur10e --out " + poses + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["count"], 12);
  // 2. The capture, interrupted after the fourth photograph (Ctrl-C), then resumed.
  Simulator sim;
  const std::vector<std::string> args = {"calibrate",
                                         "capture",
                                         "--robot",
                                         "127.0.0.1",
                                         "--rtde-port",
                                         sim.port("rtde_port"),
                                         "--script-port",
                                         sim.port("script_port"),
                                         "--dashboard-port",
                                         sim.port("dashboard_port"),
                                         "--arm",
                                         "ur10e",
                                         "--speed",
                                         "0.8",
                                         "--settle-s",
                                         "0.2",
                                         "--poses",
                                         poses,
                                         "--camera-source",
                                         "virtual:" + st + "/truth.json",
                                         "--out",
                                         out};
  EXPECT_NE(run_interrupted(args, dir / "run" / "view04.png"), 0);
  const auto part = nlohmann::json::parse(slurp(dir / "run" / "samples.json"));
  EXPECT_GE(part["samples"].size(), 4u);
  EXPECT_LT(part["samples"].size(), 12u);
  std::string cmd;
  for (std::size_t i = 0; i < args.size(); ++i) cmd += (i ? " " : "") + args[i];
  r = run(cmd + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto c = nlohmann::json::parse(r.out);
  // Every pose accounted for; the arm was stopped mid-move, and from there one way may not be
  // clear (a pose skipped with its reason is the capture doing its job).
  EXPECT_EQ(c["captured"].get<std::size_t>() + c["skipped"].size(), 12u) << r.out;
  EXPECT_GE(c["captured"].get<int>(), 11) << r.out;
  EXPECT_GE(c["resumed"].get<int>(), 4);
  // 3. The calibration: the studio's truth within the calibration bench's errors at 0.3 px
  // (medians at n = 20: 0.034 deg / 0.15 mm for the mount; a few times that at n = 12).
  r = run("calibrate hand-eye --samples " + out + "/samples.json --camera " + st +
          "/camera.json --out " + out + "/handeye.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto he = nlohmann::json::parse(slurp(dir / "run" / "handeye.json"));
  const auto truth = nlohmann::json::parse(slurp(dir / "studio" / "truth.json"));
  for (const char* key : {"T_ee_display", "T_base_camera"}) {
    const auto [deg, mm] = pose_error(he[key], truth[key]);
    EXPECT_LT(deg, 0.1) << key;
    EXPECT_LT(mm, 0.6) << key;
  }
  // A run in the same folder of other poses is refused, and so is a poses file in millimetres.
  const std::string other = (dir / "other.json").string();
  r = run("calibrate poses --camera " + st + "/camera.json" + kRough + " --count 5 --out " + other);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("calibrate capture" + sim.where() + " --poses " + other +
          " --camera-source virtual:" + st + "/truth.json --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("holds a run of other poses"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(CliCapture, each_kind_of_bad_input_is_a_clear_error) {
  using namespace capture;
  const fs::path dir = temp_dir("capture-bad");
  const std::string st = (dir / "studio").string();
  Result r = run("calibrate studio --fixed " + kCamera + " --mount " + kDisplay +
                 " --no-images --poses 3 --out " + st);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string poses = (dir / "poses.json").string();
  r = run("calibrate poses --camera " + st + "/camera.json" + kRough + " --count 4 --out " + poses);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ofstream(dir / "mm.json")
      << R"({"setup":"display-on-robot","robot_poses_m":[[600,0,500,0,0,0]]})";
  std::ofstream(dir / "broken.json") << "{";
  const std::string base =
      "calibrate capture --robot 127.0.0.1 --rtde-port 1 --out " + (dir / "run").string();
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {base + " --poses " + poses + " --camera-source webcam", "unknown camera source"},
      {base + " --poses " + poses + " --camera-source virtual:/no/truth.json", "truth.json"},
      {base + " --poses " + poses + " --camera-source v4l2:/dev/video99", "cannot open the camera"},
      {base + " --poses " + poses + " --camera-source gphoto2:usb:999,999", "gphoto2"},
      {base + " --poses " + poses + " --camera-source command:true", "{out}"},
      {base + " --poses /no/poses.json --camera-source virtual:" + st + "/truth.json",
       "no/poses.json"},
      {base + " --poses " + (dir / "mm.json").string() + " --camera-source virtual:" + st +
           "/truth.json",
       "metres"},
      {base + " --poses " + (dir / "broken.json").string() + " --camera-source virtual:" + st +
           "/truth.json",
       "not valid JSON"},
      {"calibrate capture --robot 127.0.0.1 --rtde-port 70000 --poses " + poses +
           " --camera-source virtual:" + st + "/truth.json",
       "--rtde-port"},
  };
  for (const Case& c : cases) {
    r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
  }
  // A run folder whose record is not JSON (cut off by hand): refused with the way out.
  fs::create_directories(dir / "broken-run");
  std::ofstream(dir / "broken-run" / "capture.json") << "{";
  r = run("calibrate capture --robot 127.0.0.1 --rtde-port 1 --poses " + poses +
          " --camera-source virtual:" + st + "/truth.json --out " + (dir / "broken-run").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--restart"), std::string::npos) << r.err;
  // No robot there: a clear error, not a hang.
  r = run(base + " --poses " + poses + " --camera-source virtual:" + st + "/truth.json");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("127.0.0.1"), std::string::npos) << r.err;
  fs::remove_all(dir);
}
