// lightpaint program, robot and sim-robot as a user runs them: the figures, the refusals and bad
// input (exit status 2, nothing written), and a shoot on loopback against the simulator.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_util.hpp"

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
  EXPECT_EQ(j["strategy"], "servoj");
  const std::string text = slurp(out);
  EXPECT_EQ(text.rfind("def lightpaint_sweep():", 0), 0u);
  EXPECT_EQ(
      j["waypoints"].get<std::size_t>() + 13,  // def, comments, set-up, register writes, stopj, end
      static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));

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
      {"program " + plan + " --handeye " + (dir / "kinetic.json").string(), "--camera-pose"},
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
  r = run("robot send /no/such.script --robot 127.0.0.1");
  EXPECT_EQ(r.code, 2);
}

/// lightpaint sim-robot in the background on free ports.
class Simulator {
 public:
  Simulator() {
    int fds[2];
    EXPECT_EQ(pipe(fds), 0);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], 1);
      close(fds[0]);
      execl(LIGHTPAINT_BINARY, LIGHTPAINT_BINARY, "sim-robot", "--robot", "ur10e", "--rtde-port",
            "0", "--script-port", "0", "--dashboard-port", "0", "--quiet", "--duration", "120",
            static_cast<char*>(nullptr));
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
          sim.port("script_port"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("fly"), std::string::npos) << r.err;
  // The recorded log drives the preview (docs/preview.md's pose-log format).
  r = run("preview " + plan_file().string() + " --pose-log " + poses.string() + " --out " +
          (dir / "photo.png").string() + " --image-size 320x240 --json");
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
