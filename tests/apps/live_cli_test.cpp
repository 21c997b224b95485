// lightpaint live as a user runs it: a rehearsal on the plan's clock with its figures and frame
// log, and each kind of bad input (status 2, or 1 for what is not the input's fault), with nothing
// written.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace {

const std::string kTriceratops = std::string(LIGHTPAINT_TEST_DATA) + "/triceratops.off";

const fs::path& plan_file() {
  static const fs::path p = [] {
    const fs::path dir = temp_dir("live-plan");
    const Result r = run("plan " + kTriceratops + " --size 120 --exposure 2 --out " +
                         (dir / "plan.json").string());
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / "plan.json";
  }();
  return p;
}

TEST(CliLive, a_rehearsal_on_the_plans_clock_reports_its_figures_and_writes_the_frame_log) {
  const fs::path dir = temp_dir("live-clock");
  const fs::path log = dir / "frames.csv";
  const Result r = run("live " + plan_file().string() + " --clock --display none --log " +
                       log.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  // One JSON object per line: the summary last.
  std::string out = r.out;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  const std::string last = out.substr(out.rfind('\n') + 1);
  const auto j = nlohmann::json::parse(last);
  EXPECT_GT(j["lit"].get<int>(), 500);  // 2 s lit at 500 Hz, the frames superseded or shown
  EXPECT_GT(j["presented"].get<int>(), 100);
  EXPECT_EQ(j["stale_lit"].get<int>(), 0);
  EXPECT_LT(j["ready_ms"]["p50"].get<double>(), 2.0);
  EXPECT_LT(j["mean_displacement_mm"].get<double>(), 0.05);
  EXPECT_NE(r.err.find("LIT"), std::string::npos) << r.err;
  const std::string csv = slurp(log);
  EXPECT_EQ(csv.rfind("sequence,pose_t_s,measured_s,", 0), 0u);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 1000);

  // The photo of what was shown: every refresh of the 2 s lit, the light where it belongs.
  const fs::path photo = dir / "shown.png";
  const Result p = run("preview " + plan_file().string() + " --frame-log " + log.string() +
                       " --image-size 480x270 --out " + photo.string() + " --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const auto f = nlohmann::json::parse(p.out);
  EXPECT_EQ(f["mode"], "contour");  // live's default, not preview's slab
  EXPECT_NEAR(f["frames"].get<double>(), 2.0 * 60, 4);
  EXPECT_NEAR(f["exposure_s"].get<double>(), 2.0, 0.1);
  EXPECT_LT(f["mean_displacement_mm"].get<double>(), 0.1);
  EXPECT_GT(f["coverage"].get<double>(), 0.5);
  EXPECT_EQ(f["shown"]["lit_frames_logged"], j["lit"]);
  EXPECT_TRUE(fs::exists(photo));
}

TEST(CliLive, preview_of_a_frame_log_refuses_each_kind_of_bad_input) {
  const fs::path dir = temp_dir("live-frame-log-bad");
  const fs::path photo = dir / "shown.png";
  const std::string plan = plan_file().string();
  std::ofstream(dir / "not-a-log.csv") << "t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,1,2,3,0,0,0\n";
  // A log of a run that stayed dark: the program never said lit.
  const fs::path dark = dir / "dark.csv";
  {
    const Result r = run("live " + plan + " --clock --display none --duration 0.3 --log " +
                         dark.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const fs::path good = dir / "good.csv";
  {
    const Result r = run("live " + plan + " --clock --display none --log " + good.string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  std::string truncated = slurp(good);
  truncated.resize(truncated.size() / 2);
  truncated = truncated.substr(0, truncated.rfind('\n') + 1) + "12,3,4\n";
  std::ofstream(dir / "truncated.csv") << truncated;
  struct Case {
    std::string args, says;
  };
  const std::string out = " --out " + photo.string();
  const std::vector<Case> cases = {
      {"--frame-log " + (dir / "missing.csv").string(), "missing.csv"},
      {"--frame-log " + (dir / "not-a-log.csv").string(), "not a lightpaint frame log"},
      {"--frame-log " + (dir / "truncated.csv").string(), "truncated.csv:"},
      {"--frame-log " + dark.string(), "no lit frame was shown"},
      {"--frame-log " + good.string() + " --latency-ms 20", "--frame-log is what happened"},
      {"--frame-log " + good.string() + " --pose-log " + good.string(),
       "--frame-log is what happened"},
  };
  for (const Case& c : cases) {
    const Result r = run("preview " + plan + " " + c.args + out);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(photo)) << c.args;
  }
}

TEST(CliLive, each_kind_of_bad_input_is_a_clear_error_and_writes_nothing) {
  const fs::path dir = temp_dir("live-bad");
  const fs::path log = dir / "frames.csv";
  const std::string plan = plan_file().string();
  const std::string tail = " --display none --log " + log.string();
  struct Case {
    std::string args, says;
    int code;
  };
  std::ofstream(dir / "broken.json") << "{\"model\": 3}";
  std::ofstream(dir / "poses.csv") << "t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,1,2\n";
  const std::vector<Case> cases = {
      {"live " + plan + tail, "exactly one of --robot", 2},
      {"live " + plan + " --clock --replay x.csv" + tail, "exactly one of --robot", 2},
      {"live " + plan + " --clock --latency-ms soon" + tail, "--latency-ms", 2},
      {"live " + plan + " --clock --latency-ms 5000" + tail, "--latency-ms", 2},
      {"live " + plan + " --clock --duration nan" + tail, "--duration", 2},
      {"live " + plan + " --clock --display hologram" + tail, "--display", 2},
      {"live " + plan + " --clock --color plaid" + tail, "colour mode", 2},
      {"live " + plan + " --clock --drop-rate 1" + tail, "--drop-rate", 2},
      {"live " + plan + " --robot 127.0.0.1 --inject-delay-ms 5" + tail, "--inject", 2},
      {"live " + plan + " --clock --camera-pose 0,0,500,0,0,0" + tail, "--camera-pose", 2},
      {"live " + plan + " --clock --handeye " + (dir / "nothing.json").string() + tail,
       "nothing.json", 2},
      {"live " + (dir / "broken.json").string() + " --clock" + tail, "broken.json", 2},
      {"live " + (dir / "missing.json").string() + " --clock" + tail, "missing.json", 2},
      {"live " + plan + " --replay " + (dir / "poses.csv").string() + tail, "poses.csv line 2", 2},
      {"live " + plan + " --clock --web-host nowhere --wait-display 0 --log " + log.string(),
       "--web-host", 2},
      // Nothing listens there: not the input's fault, status 1.
      {"live " + plan + " --robot 127.0.0.1 --rtde-port 1" + tail, "", 1},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(log)) << c.args;
  }
}

TEST(CliLive, a_port_in_use_or_a_page_that_never_connects_is_refused_with_what_to_do) {
  const fs::path dir = temp_dir("live-port");
  const fs::path log = dir / "frames.csv";
  // Hold a port.
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(listen(s, 1), 0);
  socklen_t len = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  Result r = run("live " + plan_file().string() + " --clock --web-port " + std::to_string(port) +
                 " --log " + log.string());
  close(s);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--web-port"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(log));
  // No page within the wait: status 1, the URL to open in the message.
  r = run("live " + plan_file().string() + " --clock --web-port 0 --wait-display 1 --log " +
          log.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("no display page connected"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/display?token="), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(log));
}

}  // namespace
