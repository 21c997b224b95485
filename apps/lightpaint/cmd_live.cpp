// lightpaint live PLAN --robot HOST | --replay poses.csv | --clock: the display shows the
// contour of the plane it is in, driven by the pose stream (issue 15, docs/live.md).
// lightpaint shoot PLAN SCRIPT --robot HOST: the live display, the program and the shutter.
#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/live/live_json.hpp"
#include "lightpaint/live/live_session.hpp"
#include "lightpaint/live/qr.hpp"
#include "lightpaint/live/shoot.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "preview.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;

struct LiveArgs {
  LiveSessionOptions session;
  std::string plan, robot, replay, display = "web", latency = "auto";
  FrameFlags frame;
  std::string log, handeye;
  std::size_t viewpoint = 1;
  bool clock = false, json = false, no_predict = false, windowed = false;
  std::uint16_t rtde_port = 30004;
  double frequency = 500, duration_s = 0, wait_display_s = 600;
  double delay_ms = 0, jitter_ms = 0, drop_rate = 0, rate_hz = 500;
};

// --latency-ms: auto, or the display's latency in ms (0-1000).
std::optional<Seconds> given_latency(const std::string& text) {
  if (text == "auto") return std::nullopt;
  const double ms = parse_numbers(text, 1, "--latency-ms", "auto or milliseconds")[0];
  if (!(ms >= 0 && ms <= 1000)) throw InputError("--latency-ms must be auto or 0-1000 ms");
  return Seconds(ms / 1000);
}

// The session's options from the flags, checked.
LiveSessionOptions session_options(const LiveArgs& a) {
  if (!a.robot.empty() + !a.replay.empty() + a.clock != 1)
    throw InputError(
        "say where the poses come from: exactly one of --robot HOST, --replay "
        "poses.csv or --clock");
  if ((a.delay_ms > 0 || a.jitter_ms > 0 || a.drop_rate > 0) && !a.robot.empty())
    throw InputError(
        "--inject-* and --drop-rate are for --replay and --clock (a robot's stream "
        "has its own; lightpaint sim-robot --jitter-ms, --drop-rate)");
  given_latency(a.latency);
  LiveSessionOptions o = a.session;
  o.plan = a.plan;
  o.viewpoint = a.viewpoint - 1;
  o.display = parse_live_display(a.display);
  o.window.fullscreen = !a.windowed;
  o.frame = a.frame.options();
  o.uniform_brightness = a.frame.uniform;
  o.view_compensation = a.frame.compensation();
  o.handeye = a.handeye;
  return o;
}

// The session open, its page's URLs printed; none when interrupted before the page was armed.
std::unique_ptr<LiveSession> open_session(const LiveArgs& a, const LiveSessionOptions& options,
                                          const std::atomic<bool>& stop, const char* who) {
  std::unique_ptr<LiveSession> su = open_live_session(options);
  if (WebDisplay* web = su->web) {
    if (a.json)  // one line each: a script reads the URLs first and the summary last
      std::puts(json_text({{"display_url", web->display_url()},
                           {"operator_url", web->operator_url()},
                           {"web_host", a.session.web.host},
                           {"web_port", web->port()}})
                    .c_str());
    else
      std::printf("display page: %s\noperator page: %s\n", web->display_url().c_str(),
                  web->operator_url().c_str());
    std::fflush(stdout);
    // On a terminal, the display page's URL as a QR code too: the tablet opens it by camera.
    if (isatty(fileno(stderr))) std::fprintf(stderr, "%s", terminal_qr(web->display_url()).c_str());
    if (a.wait_display_s > 0)
      std::fprintf(stderr,
                   "%s: waiting up to %.0f s for the display page to connect and be armed (tap "
                   "it)\n",
                   who, a.wait_display_s);
  }
  if (!su->wait_for_display(Seconds(a.wait_display_s), stop)) return nullptr;
  if (su->web) std::fprintf(stderr, "%s: %s\n", who, su->web->describe().c_str());
  return su;
}

// The loop's options from the flags; the operator page fed from the progress reports.
LiveOptions live_options(const LiveArgs& a, LiveSession& su, const std::string& source,
                         std::function<bool()> connected, const std::atomic<bool>& stop,
                         bool say_state) {
  LiveOptions o;
  const std::optional<Seconds> latency = given_latency(a.latency);
  o.auto_latency = !latency;
  o.display_latency = latency.value_or(Seconds(0.025));
  o.predict = !a.no_predict;
  o.duration = Seconds(a.duration_s);
  o.stop = &stop;
  o.expected_frames = static_cast<std::size_t>(
      std::min(1e7, (a.duration_s > 0 ? a.duration_s : 120) * std::max(a.rate_hz, a.frequency)));
  if (say_state)
    o.on_state = [](double, GateState s, const std::string& why) {
      const bool lit = s == GateState::lit;
      std::fprintf(stderr, "live: %s%s%s\n", lit ? "LIT" : "dark", lit ? "" : ": ",
                   lit ? "" : why.c_str());
    };
  su.feed_operator_page(o, source, std::move(connected));
  return o;
}

int run_live(const LiveArgs& a) {
  const LiveSessionOptions session = session_options(a);
  const std::vector<LoggedPose> replay =
      a.replay.empty() ? std::vector<LoggedPose>{} : read_pose_log(a.replay);
  const std::atomic<bool>& stop = catch_interrupt();
  std::unique_ptr<LiveSession> su = open_session(a, session, stop, "live");
  if (!su) return 130;
  std::unique_ptr<PoseStream> stream;
  if (!a.robot.empty()) {
    stream = connect_rtde_stream(
        a.robot, a.rtde_port, a.frequency, 1024,
        [](const std::string& line) { std::fprintf(stderr, "live: %s\n", line.c_str()); });
  } else {
    // A replay or the clock starts when it is made: once the display is ready.
    ScheduledStreamOptions so{std::chrono::duration<double, std::milli>(a.delay_ms),
                              std::chrono::duration<double, std::milli>(a.jitter_ms), a.drop_rate};
    if (!a.replay.empty()) so.description = "replay of " + a.replay;
    stream = rehearsal_stream(*su, replay, a.rate_hz, so);
  }
  std::fprintf(stderr, "live: poses from %s\n", stream->describe().c_str());

  const LiveOptions o = live_options(
      a, *su, stream->describe(), [s = stream.get()] { return s->connected(); }, stop, true);
  const LiveSummary sum = su->loop->run(*stream, *su->sink, o);
  if (!a.log.empty()) write_frame_log(a.log, su->loop->records());

  nlohmann::json j = live_summary_json(sum);
  j.update(su->describe_json());
  j["plan"] = a.plan;
  j["source"] = stream->describe();
  j["latency"] = a.latency;
  j["predict"] = !a.no_predict;
  if (!a.log.empty()) j["frame_log"] = a.log;
  if (a.json)
    std::puts(json_text(j).c_str());
  else
    std::fputs(live_summary_text(sum, o.auto_latency).c_str(), stdout);
  return 0;  // Ctrl-C is how a live run without --duration ends
}

// --- shoot --------------------------------------------------------------------------------------

struct ShootArgs {
  LiveArgs live;
  ShootOptions shoot;
  std::string script, out = "shoot", view, camera, image_size;
  double timeout_s = 600, hook_timeout_s = 120, shutter_lead_s = 1.0, stream_buffer_s = 1.0;
  bool no_preview = false;
};

// The photo of what was shown (preview --frame-log), or why there is none.
nlohmann::json preview_shown(const ShootArgs& s, const LiveSession& su, const ShootResult& r,
                             const fs::path& dir) {
  if (s.no_preview) return {{"skipped", "--no-preview"}};
  if (r.live.lit == 0) return {{"skipped", "no lit frame was shown"}};
  const LiveArgs& a = s.live;
  PreviewArgs pa;
  pa.plan = a.plan;
  pa.out = (dir / "shown.png").string();
  pa.frame_log = (dir / "frames.csv").string();
  pa.frame = a.frame;
  pa.frame.compensate = su.scene.frame.view.on() ? "on" : "off";  // as the frames were drawn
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

int run_shoot_command(const ShootArgs& s) {
  const LiveArgs& a = s.live;
  if (a.robot.empty()) throw InputError("give --robot HOST: the arm (or lightpaint sim-robot)");
  if (!s.view.empty()) parse_view(s.view);
  const LiveSessionOptions session = session_options(a);
  ShootOptions so = s.shoot;
  so.script = read_urscript_file(s.script);
  // A stream program: its sender listens before anything moves.
  const auto streamer = streamer_for_script(so.script, s.script, s.stream_buffer_s);
  so.stream = streamer.get();
  const fs::path dir = s.out;
  make_shoot_folder(dir);

  const std::atomic<bool>& stop = catch_interrupt();
  std::unique_ptr<LiveSession> su = open_session(a, session, stop, "shoot");
  if (!su) return 130;
  so.host = a.robot;
  so.rtde_port = a.rtde_port;
  so.frequency_hz = a.frequency;
  so.shutter_lead = Seconds(s.shutter_lead_s);
  so.timeout = Seconds(s.timeout_s);
  so.hook_timeout = Seconds(s.hook_timeout_s);
  so.live = live_options(a, *su, "RTDE from " + a.robot, {}, stop, false);
  so.stop = &stop;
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
  nlohmann::json j = shoot_result_json(r);
  j.update(su->describe_json());
  j["plan"] = a.plan;
  j["program"] = s.script;
  if (const std::optional<FollowFigures> f = su->follow(r.states)) j["follow"] = follow_json(*f);
  j["frame_log"] = (dir / "frames.csv").string();
  j["pose_log"] =
      r.states.empty() ? nlohmann::json() : nlohmann::json((dir / "poses.csv").string());
  j["preview"] = preview_shown(s, *su, r, dir);
  write_text_file((dir / "shoot.json").string(), json_text(j, 2) + "\n");
  if (a.json)
    std::puts(json_text(j).c_str());
  else
    std::fputs(shoot_summary_text(r, j, so.live.auto_latency, dir).c_str(), stdout);
  if (r.end == ShootEnd::interrupted) return 130;
  return r.end == ShootEnd::finished ? 0 : 1;
}

void add_live_options(CLI::App* cmd, LiveArgs& a, bool shoot) {
  if (!shoot) {
    cmd->add_option("--replay", a.replay, "a pose log to replay in real time (robot record --out)");
    cmd->add_flag("--clock", a.clock, "no robot: the display along the plan at the plan's speed");
  }
  cmd->add_option("--robot", a.robot, "the controller's address (RTDE; or lightpaint sim-robot)");
  cmd->add_option("--handeye", a.handeye, "handeye.json (display-on-robot: its camera)");
  cmd->add_option("--viewpoint", a.viewpoint, "a kinetic file's viewpoint, from 1")
      ->check(in_range(1, 12));
  cmd->add_option("--rtde-port", a.rtde_port)->check(port_number());
  cmd->add_option("--frequency", a.frequency, "RTDE rate, Hz (e-Series 500, CB3 125)")
      ->check(in_range(1, 500));
  if (!shoot)
    cmd->add_option("--rate-hz", a.rate_hz, "--clock's pose rate, Hz")->check(in_range(1, 10000));
  cmd->add_option("--display", a.display,
                  "web (a browser page), window (a screen on this computer) or none (simulated)");
  cmd->add_option("--screen", a.session.window.screen, "--display window: which screen (0, 1, ...)")
      ->check(in_range(0, 64));
  cmd->add_flag("--windowed", a.windowed, "--display window: a window, not full screen");
  cmd->add_option("--web-host", a.session.web.host,
                  "address to serve the pages on (0.0.0.0: every network, for a tablet on the "
                  "WiFi)");
  cmd->add_option("--web-port", a.session.web.port, "port (0: any free one)")->check(port_number());
  cmd->add_option("--wait-display", a.wait_display_s,
                  "seconds to wait for the display page to connect and be armed (0: do not wait)")
      ->check(in_range(0, 1e6));
  cmd->add_option("--latency-ms", a.latency,
                  "frame ready -> lit on the display, ms, or auto (measured from the page)");
  cmd->add_flag("--no-predict", a.no_predict, "show the measured pose (no prediction)");
  add_frame_flags(cmd, a.frame);
  if (shoot) return;
  cmd->add_option("--log", a.log, "frame log to write (CSV, one row per frame)");
  cmd->add_option("--duration", a.duration_s, "seconds (0: until the stream ends or Ctrl-C)")
      ->check(in_range(0, 1e6));
  cmd->add_option("--refresh-hz", a.session.simulated_refresh_hz,
                  "--display none: the simulated refresh rate")
      ->check(in_range(1, 1000));
  cmd->add_option("--inject-delay-ms", a.delay_ms, "--replay/--clock: every pose arrives late")
      ->check(in_range(0, 10000));
  cmd->add_option("--inject-jitter-ms", a.jitter_ms, "--replay/--clock: plus up to this")
      ->check(in_range(0, 10000));
  cmd->add_option("--drop-rate", a.drop_rate, "--replay/--clock: poses lost")
      ->check(in_range(0, 0.99));
}

}  // namespace

void add_live(CLI::App& app, Action& run) {
  auto a = std::make_shared<LiveArgs>();
  CLI::App* cmd = app.add_subcommand(
      "live", "Show the display's contour live, driven by the robot's pose stream");
  cmd->add_option("PLAN", a->plan, "plan.json or kinetic.json")->required();
  add_live_options(cmd, *a, false);
  cmd->add_flag("--json", a->json, "print the URLs (first line) and the summary (last) as JSON");
  cmd->callback([a, &run] { run = [a] { return run_live(*a); }; });

  auto s = std::make_shared<ShootArgs>();
  CLI::App* sh = app.add_subcommand(
      "shoot",
      "A shoot in one go: the live display, the robot's program, the camera's shutter "
      "commands, the pose and frame logs, and the photo of what was shown");
  sh->add_option("PLAN", s->live.plan, "plan.json or kinetic.json")->required();
  sh->add_option("SCRIPT", s->script, "the program (lightpaint program --out)")->required();
  add_live_options(sh, s->live, true);
  sh->add_option("--script-port", s->shoot.script_port, "the controller's secondary interface")
      ->check(port_number());
  sh->add_option("--dashboard-port", s->shoot.dashboard_port, "the dashboard server (to stop)")
      ->check(port_number());
  sh->add_option("--out", s->out, "folder for frames.csv, poses.csv, shoot.json, shown.png");
  sh->add_option("--on-lit-start", s->shoot.on_lit_start,
                 "shell command --shutter-lead before the light begins (open the shutter)");
  sh->add_option("--stream-buffer", s->stream_buffer_s,
                 "stream programs: how far ahead of the arm the sender keeps the controller, s");
  sh->add_option("--shutter-lead", s->shutter_lead_s,
                 "seconds before the light to run --on-lit-start (the shutter's lag; the "
                 "display is dark then, its black glow in the photo)")
      ->check(in_range(0, 3600));
  sh->add_option("--on-lit-end", s->shoot.on_lit_end,
                 "shell command when the light ends or the shoot stops (close the shutter)");
  sh->add_option("--timeout", s->timeout_s, "stop the program if it runs longer, s")
      ->check(in_range(0, 1e6, true));
  sh->add_option("--hook-timeout", s->hook_timeout_s,
                 "after the sweep, how long the shutter commands may run on, s")
      ->check(in_range(0, 1e6));
  sh->add_option("--view", s->view, "the preview's camera: front, three-quarter, side or top");
  sh->add_option("--camera", s->camera, "the preview's camera.json (intrinsics)");
  sh->add_option("--image-size", s->image_size, "the preview's WIDTHxHEIGHT without --camera");
  sh->add_flag("--no-preview", s->no_preview, "do not simulate the photo of what was shown");
  sh->add_flag("--json", s->live.json,
               "print the URLs (first line) and the shoot's summary (last) as JSON");
  sh->callback([s, &run] { run = [s] { return run_shoot_command(*s); }; });
}

}  // namespace lightpaint::cli
