// lightpaint live PLAN --robot HOST | --replay poses.csv | --clock: the display shows the
// contour of the plane it is in, driven by the pose stream (issue 15, docs/live.md).
#include <unistd.h>
#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/live_json.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/qr.hpp"
#include "lightpaint/live/shoot.hpp"
#include "lightpaint/live/web_display.hpp"
#include "lightpaint/live/window_display.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/sweep.hpp"
#include "lightpaint/robot/urscript.hpp"
#include "preview.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) {
  g_stop = true;
}

struct LiveArgs {
  std::string plan, robot, replay, display = "web", web_host = "127.0.0.1", latency = "auto";
  bool clock = false, uniform = false, json = false, no_predict = false;
  int rtde_port = 30004, web_port = 8765, screen = 0;
  bool windowed = false;
  double frequency = 500, duration_s = 0, wait_display_s = 600, line_width_mm = 0.3;
  double delay_ms = 0, jitter_ms = 0, drop_rate = 0, refresh_hz = 60, rate_hz = 500;
  std::string color = "solid", mode = "contour", log, handeye, camera_pose;
};

void check_live_args(const LiveArgs& a) {
  const int sources = !a.robot.empty() + !a.replay.empty() + a.clock;
  if (sources != 1)
    throw InputError(
        "say where the poses come from: exactly one of --robot HOST, --replay "
        "poses.csv or --clock");
  if (a.display != "web" && a.display != "window" && a.display != "none")
    throw InputError(
        "--display must be web (a browser page), window (a screen wired to this "
        "computer) or none (a simulated display, for rehearsals)");
  if (a.screen < 0 || a.screen > 64) throw InputError("--screen must be 0-64");
  if (a.latency != "auto") {
    const double ms = parse_numbers(a.latency, 1, "--latency-ms", "auto or milliseconds")[0];
    if (!(ms >= 0 && ms <= 1000)) throw InputError("--latency-ms must be auto or 0-1000 ms");
  }
  if (!(a.duration_s >= 0 && a.duration_s < 1e6)) throw InputError("--duration must be >= 0 s");
  if (!(a.wait_display_s >= 0 && a.wait_display_s < 1e6))
    throw InputError("--wait-display must be >= 0 s");
  if (!(a.delay_ms >= 0 && a.delay_ms <= 10000) || !(a.jitter_ms >= 0 && a.jitter_ms <= 10000))
    throw InputError("--inject-delay-ms and --inject-jitter-ms must be 0-10000");
  if (!(a.drop_rate >= 0 && a.drop_rate < 1)) throw InputError("--drop-rate must be in [0, 1)");
  if ((a.delay_ms > 0 || a.jitter_ms > 0 || a.drop_rate > 0) && !a.robot.empty())
    throw InputError(
        "--inject-* and --drop-rate are for --replay and --clock (a robot's stream "
        "has its own; lightpaint sim-robot --jitter-ms, --drop-rate)");
  if (a.rtde_port < 1 || a.rtde_port > 65535) throw InputError("--rtde-port must be 1-65535");
  if (a.web_port < 0 || a.web_port > 65535) throw InputError("--web-port must be 0-65535");
  if (!(a.refresh_hz >= 1 && a.refresh_hz <= 1000)) throw InputError("--refresh-hz must be 1-1000");
  if (!(a.line_width_mm > 0 && a.line_width_mm <= 50))
    throw InputError("--line-width-mm must be between 0 and 50");
  if (!(a.frequency >= 1 && a.frequency <= 500)) throw InputError("--frequency must be 1-500 Hz");
}

// The plan, its scene, the loop and the display, ready to run (shared by live and shoot).
struct LiveSetup {
  PlanFile plan;
  LoadedModel loaded;
  LiveScene scene;
  std::optional<LiveLoop> loop;
  std::unique_ptr<FrameSink> sink;
  WebDisplay* web = nullptr;
  WindowDisplay* window = nullptr;
  std::optional<Pose> T_base_camera;  ///< a camera-fixed calibration's camera (the real one)
};

std::unique_ptr<LiveSetup> set_up_live(const LiveArgs& a) {
  auto su = std::make_unique<LiveSetup>();
  su->plan = read_plan(a.plan);
  su->loaded = load_model(su->plan.model_file);
  Mesh& model = su->loaded.mesh;
  for (Vec3d& p : model.positions) p *= su->plan.scale;
  FrameOptions frame;
  frame.color = parse_color_mode(a.color);
  frame.mode = parse_frame_mode(a.mode);
  frame.line_width_m = a.line_width_mm / 1000;
  su->scene = plan_scene(su->plan, model, frame, a.uniform);
  LiveScene& scene = su->scene;
  // Kinetic photography: a camera-on-robot calibration and the equivalent light painting's camera.
  if (!a.handeye.empty()) {
    const HandEyeFile he = read_hand_eye_file(a.handeye);
    if (he.setup == Setup::camera_on_robot) {
      if (a.camera_pose.empty())
        throw InputError("kinetic photography (" + a.handeye +
                         " is camera-on-robot): give --camera-pose, where the camera of the "
                         "equivalent light painting would be, as for lightpaint program");
      scene.kinetic =
          LiveScene::Kinetic{he.T_base_fixed, parse_pose_mm(a.camera_pose, "--camera-pose")};
    } else {
      su->T_base_camera = he.T_base_fixed;
    }
  } else if (!a.camera_pose.empty()) {
    throw InputError("--camera-pose is for kinetic photography, with a camera-on-robot --handeye");
  }
  su->loop.emplace(scene);

  if (a.display == "web") {
    WebDisplayOptions wo;
    wo.host = a.web_host;
    wo.port = static_cast<std::uint16_t>(a.web_port);
    auto w = std::make_unique<WebDisplay>(wo);
    su->web = w.get();
    su->sink = std::move(w);
  } else if (a.display == "window") {
    WindowDisplayOptions wo;
    wo.screen = a.screen;
    wo.fullscreen = !a.windowed;
    auto w = std::make_unique<WindowDisplay>(wo);
    su->window = w.get();
    su->sink = std::move(w);
  } else {
    su->sink = std::make_unique<SimulatedDisplay>(a.refresh_hz, std::chrono::milliseconds(2));
  }
  if (WebDisplay* web = su->web) {
    if (a.json) {
      // One line each, so that a script reads the URLs first and the summary last.
      const nlohmann::json urls{{"display_url", web->display_url()},
                                {"operator_url", web->operator_url()},
                                {"web_host", a.web_host},
                                {"web_port", web->port()}};
      std::puts(json_text(urls).c_str());
      std::fflush(stdout);
    } else {
      std::printf("display page: %s\noperator page: %s\n", web->display_url().c_str(),
                  web->operator_url().c_str());
      std::fflush(stdout);
    }
    // On a terminal, the display page's URL as a QR code too: the tablet opens it by camera.
    if (isatty(fileno(stderr))) std::fprintf(stderr, "%s", terminal_qr(web->display_url()).c_str());
  }
  return su;
}

// Waits for the display page to connect and be armed; false when interrupted.
bool wait_for_display(const LiveSetup& su, const LiveArgs& a, const char* who) {
  if (su.web == nullptr || a.wait_display_s <= 0) return true;
  std::fprintf(stderr,
               "%s: waiting up to %.0f s for the display page to connect and be armed (tap it)\n",
               who, a.wait_display_s);
  const double until = host_now_s() + a.wait_display_s;
  while (!g_stop && !su.web->wait_for_display(std::chrono::milliseconds(100), true))
    if (host_now_s() > until)
      throw Error("no display page connected and armed within " +
                  std::to_string(static_cast<int>(a.wait_display_s)) + " s: open " +
                  su.web->display_url() + " on the display and tap it (or --wait-display 0)");
  if (g_stop) return false;
  std::fprintf(stderr, "%s: %s\n", who, su.web->describe().c_str());
  return true;
}

// The loop's options from the flags; the operator page fed from the progress reports.
struct LiveStatus {
  std::string state = "no_pose", reason, source;
  const PoseStream* stream = nullptr;
  std::function<bool()> connected;
};

LiveOptions live_options(const LiveArgs& a, LiveSetup& su, LiveStatus& status, const char* who) {
  LiveOptions o;
  o.auto_latency = a.latency == "auto";
  o.display_latency =
      Seconds(o.auto_latency
                  ? 0.025
                  : parse_numbers(a.latency, 1, "--latency-ms", "auto or milliseconds")[0] / 1000);
  o.predict = !a.no_predict;
  o.duration = Seconds(a.duration_s);
  o.stop = &g_stop;
  o.expected_frames = static_cast<std::size_t>(
      std::min(1e7, (a.duration_s > 0 ? a.duration_s : 120) * std::max(a.rate_hz, a.frequency)));
  o.on_state = [&status, who](double, GateState s, const std::string& why) {
    if (std::string_view(who) == "live")
      std::fprintf(stderr, "live: %s%s%s\n", s == GateState::lit ? "LIT" : "dark",
                   s == GateState::lit ? "" : ": ", s == GateState::lit ? "" : why.c_str());
    status.state = s == GateState::lit ? "lit" : "dark";
    status.reason = s == GateState::lit ? "" : why;
  };
  WebDisplay* web = su.web;
  const bool auto_latency = o.auto_latency;
  o.on_progress = [web, &status, auto_latency](const LiveSummary& s) {
    if (!web) return;
    OperatorStatus st;
    st.state = status.state;
    st.reason = status.reason;
    st.source = status.source;
    st.display = web->describe();
    st.robot_connected = status.connected ? status.connected() : true;
    st.latency_measured = auto_latency;
    web->set_status(json_text(operator_status_json(s, st)));
  };
  return o;
}

nlohmann::json window_figures(const LiveSetup& su) {
  return su.window ? window_json(su.window->figures()) : nlohmann::json();
}

void print_live_summary(const LiveSummary& sum, bool auto_latency) {
  std::printf(
      "live: %.1f s, %zu poses, %zu frames (%zu lit, %zu dark), %zu presented, %zu late\n"
      "  pose -> frame ready: %.2f ms p50, %.2f ms p99, %.2f ms max\n"
      "  pose -> photon: %.1f ms p50, %.1f ms p99 (display latency %.1f ms, %s)\n"
      "  bytes per lit frame: %.0f median, %.0f max\n",
      sum.seconds, sum.samples, sum.frames, sum.lit, sum.dark, sum.presented, sum.late,
      sum.ready_ms.p50, sum.ready_ms.p99, sum.ready_ms.max, sum.photon_ms.p50, sum.photon_ms.p99,
      sum.display_latency_ms, auto_latency ? "measured" : "given", sum.bytes.p50, sum.bytes.max);
  if (!std::isnan(sum.mean_displacement_mm))
    std::printf(
        "  light displaced along the path: %.3f mm mean, %.3f mm max (%.3f mm without "
        "prediction)\n",
        sum.mean_displacement_mm, sum.max_displacement_mm, sum.mean_uncompensated_mm);
}

int run_live(const LiveArgs& a) {
  check_live_args(a);
  g_stop = false;
  std::unique_ptr<LiveSetup> su = set_up_live(a);
  const PlanFile& plan = su->plan;
  LiveLoop& loop = *su->loop;

  // The pose stream (made when the display is ready: a schedule starts when it is made).
  ScheduledStreamOptions so;
  so.delay = std::chrono::duration<double, std::milli>(a.delay_ms);
  so.jitter = std::chrono::duration<double, std::milli>(a.jitter_ms);
  so.drop_rate = a.drop_rate;
  std::vector<LoggedPose> replay;
  if (!a.replay.empty()) {
    replay = read_pose_log(a.replay);
    so.description = "replay of " + a.replay;
  } else if (a.clock) {
    if (!(plan.speed_m_s > 0)) throw InputError(a.plan + " has no speed: plan it again");
    if (!(a.rate_hz >= 1 && a.rate_hz <= 10000)) throw InputError("--rate-hz must be 1-10000");
    char d[96];
    std::snprintf(d, sizeof d, "the plan's clock at %.0f Hz (%.1f mm/s)", a.rate_hz,
                  plan.speed_m_s * 1e3);
    so.description = d;
  }
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (!wait_for_display(*su, a, "live")) return 130;
  std::unique_ptr<PoseStream> stream;
  if (!a.robot.empty()) {
    // A replay or the clock starts when the display is ready; the robot streams now.
    stream = connect_rtde_stream(
        a.robot, static_cast<std::uint16_t>(a.rtde_port), a.frequency, 1024,
        [](const std::string& line) { std::fprintf(stderr, "live: %s\n", line.c_str()); });
  } else {
    stream = std::make_unique<ScheduledStream>(
        !a.replay.empty() ? replay_source(replay, loop.path(), loop.lit_start(), loop.lit_end())
                          : plan_speed_source(loop.path(), plan.speed_m_s, loop.lit_start(),
                                              loop.lit_end(), a.rate_hz),
        so);
  }
  std::fprintf(stderr, "live: poses from %s\n", stream->describe().c_str());

  LiveStatus status;
  status.source = stream->describe();
  const PoseStream* stream_ptr = stream.get();
  status.connected = [stream_ptr] { return stream_ptr->connected(); };
  const LiveOptions o = live_options(a, *su, status, "live");
  const LiveSummary sum = loop.run(*stream, *su->sink, o);
  if (!a.log.empty()) write_frame_log(a.log, loop.records());

  nlohmann::json j = live_summary_json(sum);
  j["plan"] = a.plan;
  j["source"] = status.source;
  j["display"] = su->sink->describe();
  j["latency"] = a.latency;
  j["predict"] = !a.no_predict;
  j["mode"] = su->scene.kinetic ? "kinetic" : "light_painting";
  if (su->window) j["window"] = window_figures(*su);
  if (!a.log.empty()) j["frame_log"] = a.log;
  if (a.json)
    std::puts(json_text(j).c_str());
  else
    print_live_summary(sum, o.auto_latency);
  return 0;  // Ctrl-C is how a live run without --duration ends
}

// --- shoot
// ----------------------------------------------------------------------------------------

struct ShootArgs {
  LiveArgs live;
  std::string script, out = "shoot", on_lit_start, on_lit_end, view, camera, image_size;
  int script_port = 30002, dashboard_port = 29999;
  double timeout_s = 600, hook_timeout_s = 120, shutter_lead_s = 1.0;
  bool no_preview = false;
};

void check_shoot_args(const ShootArgs& s) {
  const LiveArgs& a = s.live;
  if (a.robot.empty()) throw InputError("give --robot HOST: the arm (or lightpaint sim-robot)");
  if (!a.replay.empty() || a.clock)
    throw InputError("shoot runs the robot: for --replay or --clock use lightpaint live");
  if (a.duration_s != 0)
    throw InputError("--duration: a shoot lasts as long as the program (--timeout limits it)");
  check_live_args(a);
  if (s.script_port < 1 || s.script_port > 65535 || s.dashboard_port < 1 ||
      s.dashboard_port > 65535)
    throw InputError("--script-port and --dashboard-port must be 1-65535");
  if (!(s.timeout_s > 0 && s.timeout_s < 1e6)) throw InputError("--timeout must be > 0 s");
  if (!(s.shutter_lead_s >= 0 && s.shutter_lead_s < 3600))
    throw InputError("--shutter-lead must be 0-3600 s");
  if (!(s.hook_timeout_s >= 0 && s.hook_timeout_s < 1e6))
    throw InputError("--hook-timeout must be >= 0 s");
  if (!s.view.empty()) parse_view(s.view);
}

std::string read_program(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the program " + path + ": check the path");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    require_urscript_program(ss.str());
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what() + " (lightpaint program writes one)");
  }
  return ss.str();
}

// The shoot's folder: made before the robot moves; a previous shoot's files are kept.
fs::path make_shoot_folder(const std::string& out) {
  const fs::path dir = out;
  for (const char* f : {"frames.csv", "poses.csv", "shoot.json", "shown.png"})
    if (fs::exists(dir / f))
      throw InputError(out + " has a shoot in it already (" + f +
                       "): give another --out, or move that one away");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError("--out " + out + ": cannot create the folder (" + ec.message() + ")");
  return dir;
}

nlohmann::json shoot_json(const ShootArgs& s, const LiveSetup& su, const ShootResult& r) {
  nlohmann::json j = shoot_result_json(r);
  j["plan"] = s.live.plan;
  j["program"] = s.script;
  j["display"] = su.sink->describe();
  j["mode"] = su.scene.kinetic ? "kinetic" : "light_painting";
  if (su.window) j["window"] = window_figures(su);
  // How the arm followed the plan (the recorded TCP is the display), over the lit part.
  if (!su.scene.kinetic)
    if (const std::optional<FollowFigures> f = follow_figures(
            r.states, su.loop->path(), su.loop->lit_start(), su.loop->lit_end(), su.plan.speed_m_s))
      j["follow"] = follow_json(*f);
  return j;
}

// The photo of what was shown (preview --frame-log), or why there is none.
nlohmann::json preview_shown(const ShootArgs& s, const LiveSetup& su, const ShootResult& r,
                             const fs::path& dir) {
  if (s.no_preview) return {{"skipped", "--no-preview"}};
  if (su.scene.kinetic) return {{"skipped", "a kinetic shoot's frame log cannot be previewed yet"}};
  if (r.live.lit == 0) return {{"skipped", "no lit frame was shown"}};
  const LiveArgs& a = s.live;
  PreviewArgs pa;
  pa.plan = a.plan;
  pa.out = (dir / "shown.png").string();
  pa.frame_log = (dir / "frames.csv").string();
  pa.mode = a.mode;
  pa.color = a.color;
  pa.uniform = a.uniform;
  pa.line_width_mm = a.line_width_mm;
  pa.camera = s.camera;
  pa.image_size = s.image_size;
  if (su.T_base_camera && s.view.empty())
    pa.camera_pose = pose_mm_text(*su.T_base_camera);  // the calibrated camera
  else
    pa.view = s.view;
  try {
    return preview_json(pa, run_preview(pa));
  } catch (const InputError& e) {
    return {{"skipped", e.what()}};
  }
}

void print_shoot(const nlohmann::json& j, const ShootResult& r, bool auto_latency,
                 const fs::path& dir) {
  std::printf("shoot %s%s%s\n", shoot_end_name(r.end), r.reason.empty() ? "" : ": ",
              r.reason.c_str());
  print_live_summary(r.live, auto_latency);
  if (j.contains("follow"))
    std::printf("  the arm followed the plan within %.3f mm (mean %.3f mm)\n",
                j["follow"]["max_mm"].get<double>(), j["follow"]["mean_mm"].get<double>());
  for (const HookRun& h : r.hooks)
    std::printf("  --on-%s: exit status %d after %.2f s\n", h.event.c_str(), h.exit_status,
                h.ended_host_s - h.started_host_s);
  const nlohmann::json& pv = j["preview"];
  std::printf("  wrote %s/frames.csv, poses.csv, shoot.json%s\n", dir.c_str(),
              pv.contains("skipped") ? "" : ", shown.png");
  if (pv.contains("skipped"))
    std::printf("  no photo of what was shown: %s\n", pv["skipped"].get<std::string>().c_str());
  if (!pv.contains("shown")) return;
  std::printf(
      "  the photo of what was shown: %zu frames, light %.3f mm from its place, coverage %.3f\n",
      pv["frames"].get<std::size_t>(), pv["mean_displacement_mm"].get<double>(),
      pv["coverage"].get<double>());
  if (pv["shown"]["long_holds"].get<std::size_t>() > 0)
    std::printf(
        "  warning: %zu lit frames stayed up longer than 1.5 refreshes (up to %.0f ms): the "
        "display stalled; look at %s for bright lines and gaps\n",
        pv["shown"]["long_holds"].get<std::size_t>(), pv["shown"]["longest_hold_ms"].get<double>(),
        (dir / "shown.png").c_str());
}

int run_shoot_command(const ShootArgs& s) {
  const LiveArgs& a = s.live;
  check_shoot_args(s);
  const std::string script = read_program(s.script);
  const fs::path dir = make_shoot_folder(s.out);

  g_stop = false;
  std::unique_ptr<LiveSetup> su = set_up_live(a);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (!wait_for_display(*su, a, "shoot")) return 130;

  LiveStatus status;
  status.source = "RTDE from " + a.robot;
  ShootOptions so;
  so.host = a.robot;
  so.rtde_port = static_cast<std::uint16_t>(a.rtde_port);
  so.script_port = static_cast<std::uint16_t>(s.script_port);
  so.dashboard_port = static_cast<std::uint16_t>(s.dashboard_port);
  so.frequency_hz = a.frequency;
  so.script = script;
  so.on_lit_start = s.on_lit_start;
  so.on_lit_end = s.on_lit_end;
  so.shutter_lead = Seconds(s.shutter_lead_s);
  so.timeout = Seconds(s.timeout_s);
  so.hook_timeout = Seconds(s.hook_timeout_s);
  so.live = live_options(a, *su, status, "shoot");
  so.stop = &g_stop;
  so.say = [](const std::string& line) { std::fprintf(stderr, "shoot: %s\n", line.c_str()); };
  std::size_t lit_stations = 0;
  for (const Station& st : su->plan.stations) lit_stations += st.lit;
  Progress bar("lit frames shown", lit_stations);
  so.on_progress = [&bar, page = so.live.on_progress](const LiveSummary& sum) {
    if (page) page(sum);
    bar.update(sum.presented);
  };
  const ShootResult r = run_shoot(*su->loop, *su->sink, so);

  // Everything recorded, whatever ended the shoot.
  write_frame_log((dir / "frames.csv").string(), r.frames);
  if (!r.states.empty()) write_text_file((dir / "poses.csv").string(), pose_log_csv(r.states));
  nlohmann::json j = shoot_json(s, *su, r);
  j["frame_log"] = (dir / "frames.csv").string();
  j["pose_log"] =
      r.states.empty() ? nlohmann::json() : nlohmann::json((dir / "poses.csv").string());
  j["preview"] = preview_shown(s, *su, r, dir);
  write_text_file((dir / "shoot.json").string(), json_text(j, 2) + "\n");
  if (a.json)
    std::puts(json_text(j).c_str());
  else
    print_shoot(j, r, so.live.auto_latency, dir);
  if (r.end == ShootEnd::interrupted) return 130;
  return r.end == ShootEnd::finished ? 0 : 1;
}

void add_live_options(CLI::App* cmd, LiveArgs& a, bool shoot) {
  if (!shoot) {
    cmd->add_option("--replay", a.replay, "a pose log to replay in real time (robot record --out)");
    cmd->add_flag("--clock", a.clock, "no robot: the display along the plan at the plan's speed");
  }
  cmd->add_option("--robot", a.robot, "the controller's address (RTDE; or lightpaint sim-robot)");
  cmd->add_option("--handeye", a.handeye,
                  "handeye.json: camera-on-robot means kinetic photography (the display fixed)");
  cmd->add_option("--camera-pose", a.camera_pose,
                  "kinetic: the equivalent light painting's camera, x,y,z mm, rx,ry,rz rad");
  cmd->add_option("--rtde-port", a.rtde_port);
  cmd->add_option("--frequency", a.frequency, "RTDE rate, Hz (e-Series 500, CB3 125)");
  if (!shoot) cmd->add_option("--rate-hz", a.rate_hz, "--clock's pose rate, Hz");
  cmd->add_option("--display", a.display,
                  "web (a browser page), window (a screen on this computer) or none (simulated)");
  cmd->add_option("--screen", a.screen, "--display window: which screen (0, 1, ...)");
  cmd->add_flag("--windowed", a.windowed, "--display window: a window, not full screen");
  cmd->add_option("--web-host", a.web_host,
                  "address to serve the pages on (0.0.0.0: every "
                  "network, for a tablet on the WiFi)");
  cmd->add_option("--web-port", a.web_port, "port (0: any free one)");
  cmd->add_option("--wait-display", a.wait_display_s,
                  "seconds to wait for the display page to connect and be armed (0: do not wait)");
  cmd->add_option("--latency-ms", a.latency,
                  "frame ready -> lit on the display, ms, or auto (measured from the page)");
  cmd->add_flag("--no-predict", a.no_predict, "show the measured pose (no prediction)");
  cmd->add_option("--color", a.color, "solid, texture or normal");
  cmd->add_option("--mode", a.mode, "contour or slab");
  cmd->add_flag("--uniform", a.uniform, "uniform brightness: dim by the local sweep spacing");
  cmd->add_option("--line-width-mm", a.line_width_mm, "contour line width on the display, mm");
  if (!shoot) {
    cmd->add_option("--log", a.log, "frame log to write (CSV, one row per frame)");
    cmd->add_option("--duration", a.duration_s, "seconds (0: until the stream ends or Ctrl-C)");
    cmd->add_option("--refresh-hz", a.refresh_hz, "--display none: the simulated refresh rate");
    cmd->add_option("--inject-delay-ms", a.delay_ms, "--replay/--clock: every pose arrives late");
    cmd->add_option("--inject-jitter-ms", a.jitter_ms, "--replay/--clock: plus up to this");
    cmd->add_option("--drop-rate", a.drop_rate, "--replay/--clock: poses lost");
  }
}

}  // namespace

void add_live(CLI::App& app, Action& run) {
  auto a = std::make_shared<LiveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "live", "Show the display's contour live, driven by the robot's pose stream");
  cmd->add_option("PLAN", a->plan, "plan.json")->required();
  add_live_options(cmd, *a, false);
  cmd->add_flag("--json", a->json, "print the URLs (first line) and the summary (last) as JSON");
  cmd->callback([a, &run] { run = [a] { return run_live(*a); }; });

  auto s = std::make_shared<ShootArgs>();
  CLI::App* sh = app.add_subcommand(
      "shoot",
      "A shoot in one go: the live display, the robot's program, the camera's shutter "
      "commands, the pose and frame logs, and the photo of what was shown");
  sh->add_option("PLAN", s->live.plan, "plan.json")->required();
  sh->add_option("SCRIPT", s->script, "the program (lightpaint program --out)")->required();
  add_live_options(sh, s->live, true);
  sh->add_option("--script-port", s->script_port, "the controller's secondary interface");
  sh->add_option("--dashboard-port", s->dashboard_port, "the dashboard server (to stop)");
  sh->add_option("--out", s->out, "folder for frames.csv, poses.csv, shoot.json, shown.png");
  sh->add_option("--on-lit-start", s->on_lit_start,
                 "shell command --shutter-lead before the light begins (open the shutter)");
  sh->add_option("--shutter-lead", s->shutter_lead_s,
                 "seconds before the light to run --on-lit-start (the shutter's lag; the "
                 "display is dark then, its black glow in the photo)");
  sh->add_option("--on-lit-end", s->on_lit_end,
                 "shell command when the light ends or the shoot stops (close the shutter)");
  sh->add_option("--timeout", s->timeout_s, "stop the program if it runs longer, s");
  sh->add_option("--hook-timeout", s->hook_timeout_s,
                 "after the sweep, how long the shutter commands may run on, s");
  sh->add_option("--view", s->view, "the preview's camera: front, three-quarter, side or top");
  sh->add_option("--camera", s->camera, "the preview's camera.json (intrinsics)");
  sh->add_option("--image-size", s->image_size, "the preview's WIDTHxHEIGHT without --camera");
  sh->add_flag("--no-preview", s->no_preview, "do not simulate the photo of what was shown");
  sh->add_flag("--json", s->live.json,
               "print the URLs (first line) and the shoot's summary (last) as JSON");
  sh->callback([s, &run] { run = [s] { return run_shoot_command(*s); }; });
}

}  // namespace lightpaint::cli
