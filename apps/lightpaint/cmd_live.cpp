// lightpaint live PLAN --robot HOST | --replay poses.csv | --clock: the display shows the
// contour of the plane it is in, driven by the pose stream (issue 15, docs/live.md).
#include <unistd.h>
#include <atomic>
#include <cmath>
#include <csignal>
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/qr.hpp"
#include "lightpaint/live/web_display.hpp"
#include "lightpaint/live/window_display.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/robot/pose_log.hpp"

namespace lightpaint::cli {
namespace {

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

nlohmann::json percentiles_json(const Percentiles& p) {
  return {{"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}, {"count", p.count}};
}

nlohmann::json summary_json(const LiveSummary& s) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  return {{"seconds", s.seconds},
          {"samples", s.samples},
          {"pose_hz", s.seconds > 0 ? static_cast<double>(s.samples) / s.seconds : 0},
          {"frames", s.frames},
          {"lit", s.lit},
          {"dark", s.dark},
          {"sent", s.sent},
          {"presented", s.presented},
          {"superseded", s.superseded},
          {"late", s.late},
          {"stale_lit", s.stale_lit},
          {"state_changes", s.state_changes},
          {"realtime_priority", s.realtime},
          {"late_wakes", s.late_wakes},
          {"max_late_wake_ms", s.max_late_wake_ms},
          {"ready_ms", percentiles_json(s.ready_ms)},
          {"photon_ms", percentiles_json(s.photon_ms)},
          {"bytes_per_lit_frame", percentiles_json(s.bytes)},
          {"display_latency_ms", s.display_latency_ms},
          {"hold_ms", s.hold_ms},
          {"mean_displacement_mm", num(s.mean_displacement_mm)},
          {"max_displacement_mm", num(s.max_displacement_mm)},
          {"mean_uncompensated_mm", num(s.mean_uncompensated_mm)}};
}

int run_live(const LiveArgs& a) {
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
  bool auto_latency = a.latency == "auto";
  double latency_ms = 25;
  if (!auto_latency) {
    latency_ms = parse_numbers(a.latency, 1, "--latency-ms", "auto or milliseconds")[0];
    if (!(latency_ms >= 0 && latency_ms <= 1000))
      throw InputError("--latency-ms must be auto or 0-1000 ms");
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

  const PlanFile plan = read_plan(a.plan);
  LoadedModel loaded = load_model(plan.model_file);
  Mesh& model = loaded.mesh;
  for (Vec3d& p : model.positions) p *= plan.scale;
  LiveScene scene;
  scene.model = &model;
  scene.display = display_model(plan.display.name);
  scene.display.spec = plan.display;
  scene.stations = plan.stations;
  scene.T_base_model = plan.T_base_model;
  scene.frame.color = parse_color_mode(a.color);
  scene.frame.mode = parse_frame_mode(a.mode);
  scene.frame.line_width_m = a.line_width_mm / 1000;
  if (a.uniform)
    scene.frame.uniform_spacing_m =
        uniform_reference(model, scene.display, plan.stations, scene.frame);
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
    }
  } else if (!a.camera_pose.empty()) {
    throw InputError("--camera-pose is for kinetic photography, with a camera-on-robot --handeye");
  }
  LiveLoop loop(scene);

  // The pose stream (made when the display is ready: a schedule starts when it is made).
  ScheduledStreamOptions so;
  so.delay_s = a.delay_ms / 1000;
  so.jitter_s = a.jitter_ms / 1000;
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
  auto scheduled = [&] {
    return std::make_unique<ScheduledStream>(
        !a.replay.empty() ? replay_source(replay, loop.path(), loop.lit_start(), loop.lit_end())
                          : plan_speed_source(loop.path(), plan.speed_m_s, loop.lit_start(),
                                              loop.lit_end(), a.rate_hz),
        so);
  };
  std::unique_ptr<PoseStream> stream;

  // The display.
  std::unique_ptr<FrameSink> sink;
  WebDisplay* web = nullptr;
  WindowDisplay* window = nullptr;
  if (a.display == "web") {
    WebDisplayOptions wo;
    wo.host = a.web_host;
    wo.port = static_cast<std::uint16_t>(a.web_port);
    auto w = std::make_unique<WebDisplay>(wo);
    web = w.get();
    sink = std::move(w);
  } else if (a.display == "window") {
    WindowDisplayOptions wo;
    wo.screen = a.screen;
    wo.fullscreen = !a.windowed;
    window = new WindowDisplay(wo);
    sink.reset(window);
  } else {
    sink = std::make_unique<SimulatedDisplay>(a.refresh_hz, 0.002);
  }
  if (web) {
    if (a.json) {
      // One line each, so that a script reads the URLs first and the summary last.
      const nlohmann::json urls{{"display_url", web->display_url()},
                                {"operator_url", web->operator_url()},
                                {"web_host", a.web_host},
                                {"web_port", web->port()}};
      std::puts(urls.dump().c_str());
      std::fflush(stdout);
    } else {
      std::printf("display page: %s\noperator page: %s\n", web->display_url().c_str(),
                  web->operator_url().c_str());
      std::fflush(stdout);
    }
    // On a terminal, the display page's URL as a QR code too: the tablet opens it by camera.
    if (isatty(fileno(stderr))) std::fprintf(stderr, "%s", terminal_qr(web->display_url()).c_str());
  }
  g_stop = false;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (web && a.wait_display_s > 0) {
    std::fprintf(stderr,
                 "live: waiting up to %.0f s for the display page to connect and be armed "
                 "(tap it)\n",
                 a.wait_display_s);
    const double until = host_now_s() + a.wait_display_s;
    while (!g_stop && !web->wait_for_display(0.1, true))
      if (host_now_s() > until)
        throw Error("no display page connected and armed within " +
                    std::to_string(static_cast<int>(a.wait_display_s)) + " s: open " +
                    web->display_url() + " on the display and tap it (or --wait-display 0)");
    if (g_stop) return 130;
    std::fprintf(stderr, "live: %s\n", web->describe().c_str());
  }
  if (!a.robot.empty()) {
    // A replay or the clock starts when the display is ready; the robot streams now.
    try {
      stream = std::make_unique<RtdeStream>(a.robot, static_cast<std::uint16_t>(a.rtde_port),
                                            a.frequency);
    } catch (const InputError& e) {
      if (a.frequency <= 125) throw;
      std::fprintf(stderr, "live: %s; asking for 125 Hz (a CB3)\n", e.what());
      stream = std::make_unique<RtdeStream>(a.robot, static_cast<std::uint16_t>(a.rtde_port), 125);
    }
  } else {
    stream = scheduled();
  }
  std::fprintf(stderr, "live: poses from %s\n", stream->describe().c_str());

  LiveOptions o;
  o.auto_latency = auto_latency;
  o.display_latency_s = latency_ms / 1000;
  o.predict = !a.no_predict;
  o.duration_s = a.duration_s;
  o.stop = &g_stop;
  o.expected_frames = static_cast<std::size_t>(
      std::min(1e7, (a.duration_s > 0 ? a.duration_s : 120) * std::max(a.rate_hz, a.frequency)));
  std::string state = "no_pose", reason;  // the gate's, for the operator page
  o.on_state = [&](double, GateState s, const std::string& why) {
    std::fprintf(stderr, "live: %s%s%s\n", s == GateState::lit ? "LIT" : "dark",
                 s == GateState::lit ? "" : ": ", s == GateState::lit ? "" : why.c_str());
    state = s == GateState::lit ? "lit" : "dark";
    reason = s == GateState::lit ? "" : why;
  };
  const std::string source = stream->describe();
  const PoseStream* stream_ptr = stream.get();
  o.on_progress = [&](const LiveSummary& s) {
    if (!web) return;
    nlohmann::json j = summary_json(s);
    nlohmann::json st{{"source", source},
                      {"robot_connected", stream_ptr->connected()},
                      {"display", web->describe()},
                      {"latency_mode", auto_latency ? "measured" : "given"},
                      {"pose_hz", j["pose_hz"]},
                      {"frames", s.frames},
                      {"lit", s.lit},
                      {"dark", s.dark},
                      {"late", s.late},
                      {"presented", s.presented},
                      {"superseded", s.superseded},
                      {"display_latency_ms", s.display_latency_ms},
                      {"state", state},
                      {"reason", reason},
                      {"ready_p50_ms", s.ready_ms.p50},
                      {"ready_p99_ms", s.ready_ms.p99},
                      {"photon_p50_ms", s.photon_ms.p50},
                      {"photon_p99_ms", s.photon_ms.p99},
                      {"bytes_p50", s.bytes.p50},
                      {"seconds", s.seconds}};
    web->set_status(st.dump());
  };
  const LiveSummary sum = loop.run(*stream, *sink, o);
  if (!a.log.empty()) write_frame_log(a.log, loop.records());

  nlohmann::json j = summary_json(sum);
  j["plan"] = a.plan;
  j["source"] = source;
  j["display"] = sink->describe();
  j["latency"] = auto_latency ? "auto" : a.latency;
  j["predict"] = !a.no_predict;
  j["mode"] = scene.kinetic ? "kinetic" : "light_painting";
  if (window) {
    const WindowFigures wf = window->figures();
    j["window"] = {{"presents", wf.presents},     {"missed_refreshes", wf.missed_refreshes},
                   {"refresh_hz", wf.refresh_hz}, {"vsync", wf.vsync},
                   {"width_px", wf.width},        {"height_px", wf.height},
                   {"driver", wf.driver}};
  }
  if (!a.log.empty()) j["frame_log"] = a.log;
  if (a.json) {
    std::puts(j.dump().c_str());
  } else {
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
  return 0;  // Ctrl-C is how a live run without --duration ends
}

}  // namespace

void add_live(CLI::App& app, Action& run) {
  auto a = std::make_shared<LiveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "live", "Show the display's contour live, driven by the robot's pose stream");
  cmd->add_option("PLAN", a->plan, "plan.json")->required();
  cmd->add_option("--robot", a->robot, "the controller's address (RTDE; or lightpaint sim-robot)");
  cmd->add_option("--replay", a->replay, "a pose log to replay in real time (robot record --out)");
  cmd->add_flag("--clock", a->clock, "no robot: the display along the plan at the plan's speed");
  cmd->add_option("--handeye", a->handeye,
                  "handeye.json: camera-on-robot means kinetic photography (the display fixed)");
  cmd->add_option("--camera-pose", a->camera_pose,
                  "kinetic: the equivalent light painting's camera, x,y,z mm, rx,ry,rz rad");
  cmd->add_option("--rtde-port", a->rtde_port)->capture_default_str();
  cmd->add_option("--frequency", a->frequency, "RTDE rate, Hz (e-Series 500, CB3 125)")
      ->capture_default_str();
  cmd->add_option("--rate-hz", a->rate_hz, "--clock's pose rate, Hz")->capture_default_str();
  cmd->add_option("--display", a->display,
                  "web (a browser page), window (a screen on this computer) or none (simulated)")
      ->capture_default_str();
  cmd->add_option("--screen", a->screen, "--display window: which screen (0, 1, ...)")
      ->capture_default_str();
  cmd->add_flag("--windowed", a->windowed, "--display window: a window, not full screen");
  cmd->add_option("--web-host", a->web_host,
                  "address to serve the pages on (0.0.0.0: every "
                  "network, for a tablet on the WiFi)")
      ->capture_default_str();
  cmd->add_option("--web-port", a->web_port, "port (0: any free one)")->capture_default_str();
  cmd->add_option("--wait-display", a->wait_display_s,
                  "seconds to wait for the display page to connect and be armed (0: do not wait)")
      ->capture_default_str();
  cmd->add_option("--latency-ms", a->latency,
                  "frame ready -> lit on the display, ms, or auto (measured from the page)")
      ->capture_default_str();
  cmd->add_flag("--no-predict", a->no_predict, "show the measured pose (no prediction)");
  cmd->add_option("--color", a->color, "solid, texture or normal")->capture_default_str();
  cmd->add_option("--mode", a->mode, "contour or slab")->capture_default_str();
  cmd->add_flag("--uniform", a->uniform, "uniform brightness: dim by the local sweep spacing");
  cmd->add_option("--line-width-mm", a->line_width_mm, "contour line width on the display, mm")
      ->capture_default_str();
  cmd->add_option("--log", a->log, "frame log to write (CSV, one row per frame)");
  cmd->add_option("--duration", a->duration_s, "seconds (0: until the stream ends or Ctrl-C)")
      ->capture_default_str();
  cmd->add_option("--refresh-hz", a->refresh_hz, "--display none: the simulated refresh rate")
      ->capture_default_str();
  cmd->add_option("--inject-delay-ms", a->delay_ms, "--replay/--clock: every pose arrives late")
      ->capture_default_str();
  cmd->add_option("--inject-jitter-ms", a->jitter_ms, "--replay/--clock: plus up to this")
      ->capture_default_str();
  cmd->add_option("--drop-rate", a->drop_rate, "--replay/--clock: poses lost")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print the URLs (first line) and the summary (last) as JSON");
  cmd->callback([a, &run] { run = [a] { return run_live(*a); }; });
}

}  // namespace lightpaint::cli
