// lightpaint robot ...: talk to a UR controller (or lightpaint sim-robot): record the pose
// stream, send a program, run a shoot while recording, dashboard commands.
// lightpaint sim-robot: the simulated controller.
#include <iostream>
#include <memory>

#include "cli.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/live/rig.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/recording.hpp"
#include "lightpaint/robot/segment_stream.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "lightpaint/robot/sweep_json.hpp"
#include "lightpaint/robot/urscript.hpp"
#include "lightpaint/robot/urscript_program.hpp"

namespace lightpaint::cli {
namespace {
namespace fs = std::filesystem;

/// Connects, handshakes and starts reading (throws what RtdeClient::start throws).
std::unique_ptr<RtdeClient> start_client(const std::string& host, std::uint16_t port,
                                         double frequency) {
  auto client = std::make_unique<RtdeClient>(
      RtdeClientOptions{.host = host, .port = port, .frequency = frequency});
  client->start();
  return client;
}

struct RecordArgs {
  std::string host, out;
  std::uint16_t port = 30004;
  double frequency = 125, duration_s = 0;
  bool sweep_only = false, json = false;
};

int run_record(const RecordArgs& a) {
  const auto client = start_client(a.host, a.port, a.frequency);
  const std::atomic<bool>& stop = catch_interrupt();
  Progress bar("recording", static_cast<std::size_t>(a.duration_s * 10));
  const auto samples =
      record_poses(*client, Seconds(a.duration_s), stop, a.sweep_only,
                   [&](double t) { bar.update(static_cast<std::size_t>(t * 10)); });
  write_text_file(a.out, pose_log_csv(samples));
  nlohmann::json j = rtde_stream_json(*client, samples);
  j["requested_hz"] = a.frequency;
  j["out"] = a.out;
  if (a.json) return print_json(j);
  std::printf("recorded %zu poses at %g Hz (controller %s) to %s\n", samples.size(),
              j["measured_hz"].get<double>(), client->version().text().c_str(), a.out.c_str());
  return 0;
}

struct RunArgs {
  std::string script, out, plan;
  std::uint16_t rtde_port = 30004;
  ProgramRunOptions run;
  double frequency = 125, timeout_s = 600, stream_buffer_s = 1.0;
  std::string stream_listen;
  bool json = false;
};

int run_run(RunArgs a) {
  const std::string text = read_urscript_file(a.script);
  if (const std::size_t n = urscript::count_motion_commands(text); n > kManyMotionCommands)
    std::cerr << many_motion_commands_warning(a.script, n) << "\n";
  // A stream program: its sender listens before anything is sent.
  const auto streamer = streamer_for_script(text, a.script, a.stream_buffer_s, a.stream_listen);
  a.run.stream = streamer.get();
  const auto client = start_client(a.run.host, a.rtde_port, a.frequency);
  a.run.stop = &catch_interrupt();
  a.run.timeout = Seconds(a.timeout_s);
  Progress bar("sweep", 0);
  std::vector<rtde::RobotState> samples;
  try {
    samples = run_program_recorded(*client, text, a.run);
  } catch (const Error& e) {
    if (!streamer) throw;
    const StreamReport r = streamer->finish();
    throw Error(std::string(e.what()) + (r.message.empty() ? "" : " (stream: " + r.message + ")"));
  }
  if (!a.out.empty()) write_text_file(a.out, pose_log_csv(samples));
  const std::size_t lit = lit_samples(samples);
  nlohmann::json j = rtde_stream_json(*client, samples);
  if (!a.plan.empty())  // how the arm followed the plan (the display's path) or kinetic file
    if (const auto f = follow_file(samples, a.plan)) j["follow"] = follow_json(*f);
  j["requested_hz"] = a.frequency;
  j["lit_samples"] = lit;
  j["lit_duration_s"] = static_cast<double>(lit) / std::max(1.0, client->actual_frequency());
  j["out"] = a.out;
  int status = 0;
  if (streamer) {
    const StreamReport r = streamer->finish();
    nlohmann::json log = nlohmann::json::array();
    for (const auto& [t, b] : r.buffer_log) log.push_back({t, b * 1000});
    j["stream"] = {{"segments", r.segments},
                   {"sent", r.sent},
                   {"ended", r.ended},
                   {"message", r.message},
                   {"min_buffer_ms", r.min_buffer_s * 1000},
                   {"buffer_ms_log", log}};
    if (r.ended != "done") status = 1;
    if (!a.json)
      std::fprintf(stderr, "stream: %s (the buffer held at least %.0f ms)\n", r.message.c_str(),
                   r.min_buffer_s * 1000);
  }
  if (a.json) {
    print_json(j);
    return status;
  }
  std::printf("sweep %s: %zu poses (%zu lit) at %g Hz%s\n", status ? "stopped" : "done",
              samples.size(), lit, j["measured_hz"].get<double>(),
              a.out.empty() ? "" : (" to " + a.out).c_str());
  return status;
}

struct SendArgs {
  std::string script, host;
  std::uint16_t port = 30002, dashboard_port = 29999;
};

struct DashArgs {
  std::string host;
  std::uint16_t port = 29999;
  std::vector<std::string> words;
};

int run_dashboard(const DashArgs& a) {
  std::string cmd;
  for (const auto& w : a.words) cmd += (cmd.empty() ? "" : " ") + w;
  DashboardClient d(a.host, a.port);
  std::cout << d.command(cmd) << "\n";
  return 0;
}

struct SimArgs {
  SimRobotOptions sim;
  SimFaults faults;
  double duration_s = 0;
  bool power_off = false, quiet = false;
};

int run_sim(SimArgs a) {
  a.sim.powered = !a.power_off;
  if (!a.quiet) a.sim.log = [](const std::string& l) { std::cerr << l << "\n"; };
  SimRobot sim(a.sim);
  sim.start();
  std::cout << "{\"rtde_port\": " << sim.rtde_port() << ", \"script_port\": " << sim.script_port()
            << ", \"dashboard_port\": " << sim.dashboard_port() << "}" << std::endl;
  run_with_faults(sim, a.faults, Seconds(a.duration_s), catch_interrupt());
  return 0;
}
}  // namespace

void add_robot(CLI::App& app, Action& run) {
  CLI::App* robot =
      app.add_subcommand("robot", "Talk to a UR controller (or lightpaint sim-robot)");
  robot->require_subcommand(1);

  auto r = std::make_shared<RecordArgs>();
  CLI::App* rec =
      robot->add_subcommand("record", "Record the pose stream (RTDE) to a CSV pose log");
  rec->add_option("--robot", r->host, "the controller's address")->required();
  rec->add_option("--port", r->port, "RTDE port")->check(port_number());
  rec->add_option("--frequency", r->frequency, "Hz (CB3: up to 125, e-Series: 500)");
  rec->add_option("--duration", r->duration_s, "seconds (0: until Ctrl-C)")
      ->check(in_range(0, 1e9));
  rec->add_flag("--sweep-only", r->sweep_only, "keep only samples while a lightpaint sweep runs");
  rec->add_option("--out", r->out, "pose log to write (t_s,x_mm,y_mm,z_mm,rx,ry,rz)")->required();
  rec->add_flag("--json", r->json, "print the figures as JSON");
  rec->callback([r, &run] { run = [r] { return run_record(*r); }; });

  auto u = std::make_shared<RunArgs>();
  CLI::App* rn =
      robot->add_subcommand("run", "Send a sweep program and record its poses until it ends");
  rn->add_option("SCRIPT", u->script, "URScript from lightpaint program")->required();
  rn->add_option("--robot", u->run.host, "the controller's address")->required();
  rn->add_option("--out", u->out, "pose log of the sweep to write");
  rn->add_option("--plan", u->plan,
                 "plan.json or kinetic.json: also report how closely the arm followed it");
  rn->add_option("--rtde-port", u->rtde_port)->check(port_number());
  rn->add_option("--script-port", u->run.script_port)->check(port_number());
  rn->add_option("--dashboard-port", u->run.dashboard_port)->check(port_number());
  rn->add_option("--frequency", u->frequency, "RTDE rate, Hz");
  rn->add_option("--timeout", u->timeout_s, "stop the program after this many seconds")
      ->check(in_range(0, 1e9, true));
  rn->add_option("--stream-buffer", u->stream_buffer_s,
                 "stream programs: how far ahead of the arm the sender keeps the controller, s");
  rn->add_option("--stream-listen", u->stream_listen,
                 "stream programs: the address the sender listens on (default: the program's "
                 "--stream-host, how the robot reaches it)");
  rn->add_flag("--json", u->json, "print the figures as JSON");
  rn->callback([u, &run] { run = [u] { return run_run(*u); }; });

  auto s = std::make_shared<SendArgs>();
  CLI::App* snd = robot->add_subcommand("send", "Send a URScript program (secondary interface)");
  snd->add_option("SCRIPT", s->script, "URScript file")->required();
  snd->add_option("--robot", s->host, "the controller's address")->required();
  snd->add_option("--port", s->port)->check(port_number());
  snd->add_option("--dashboard-port", s->dashboard_port, "to check for remote control first")
      ->check(port_number());
  snd->callback([s, &run] {
    run = [s] {
      const std::string text = read_urscript_file(s->script);
      if (const std::size_t n = urscript::count_motion_commands(text); n > kManyMotionCommands)
        std::cerr << many_motion_commands_warning(s->script, n) << "\n";
      require_remote_control(s->host, s->dashboard_port);
      send_script(s->host, s->port, text);
      std::printf("sent %s to %s:%d\n", s->script.c_str(), s->host.c_str(), s->port);
      return 0;
    };
  });

  auto d = std::make_shared<DashArgs>();
  CLI::App* dash = robot->add_subcommand(
      "dashboard",
      "One dashboard command: play, stop, pause, robotmode, programState, safetystatus ...");
  dash->add_option("COMMAND", d->words, "the command and its arguments")
      ->required()
      ->default_str("");
  dash->add_option("--robot", d->host, "the controller's address")->required();
  dash->add_option("--port", d->port)->check(port_number());
  dash->callback([d, &run] { run = [d] { return run_dashboard(*d); }; });
}

void add_sim_robot(CLI::App& app, Action& run) {
  auto a = std::make_shared<SimArgs>();
  SimRobotOptions& o = a->sim;
  SimFaults& f = a->faults;
  CLI::App* cmd = app.add_subcommand(
      "sim-robot", "A simulated UR controller on loopback: RTDE, script and dashboard ports");
  cmd->add_option("--robot", o.arm, "ur3, ur5, ur10, ur3e, ur5e, ur10e, ur16e");
  cmd->add_option("--host", o.host, "address to listen on");
  cmd->add_option("--rtde-port", o.rtde_port, "0: any free port")->check(port_number());
  cmd->add_option("--script-port", o.script_port)->check(port_number());
  cmd->add_option("--dashboard-port", o.dashboard_port)->check(port_number());
  cmd->add_option("--jitter-ms", o.jitter_ms, "send each data package up to this late");
  cmd->add_option("--drop-rate", o.drop_rate, "probability of skipping a data package");
  cmd->add_option("--seed", o.seed);
  cmd->add_option("--programs", o.programs_dir, "folder where dashboard load finds programs")
      ->default_str(".");
  cmd->add_flag("--power-off", a->power_off, "start powered off (power on, brake release first)");
  cmd->add_option("--duration", a->duration_s, "exit after this many seconds (0: until Ctrl-C)")
      ->check(in_range(0, 1e9));
  cmd->add_option("--protective-stop-at", f.protective_stop_at_s,
                  "fault: a protective stop after S seconds")
      ->default_str("");
  cmd->add_option("--close-rtde-at", f.close_rtde_at_s,
                  "fault: close every RTDE connection after S seconds")
      ->default_str("");
  cmd->add_option("--stall-rtde-at", f.stall_rtde_at_s,
                  "fault: the RTDE stream silent (connection open) after S seconds...")
      ->default_str("");
  cmd->add_option("--stall-for", f.stall_for_s, "...for this long");
  cmd->add_flag("--faults-after-lit", f.after_lit,
                "count the fault times from the moment the program first says lit");
  cmd->add_option("--max-motion-commands", o.max_motion_commands,
                  "refuse programs with more motion commands, as real controllers fail on them "
                  "(0: no limit)");
  cmd->add_option("--max-joint-accel", o.max_joint_accel_rad_s2,
                  "a protective stop when a joint accelerates more, rad/s²")
      ->check(in_range(0, 1000, true));
  cmd->add_option("--compile-per-line", o.compile_s_per_line,
                  "seconds of compiling per program line before it starts")
      ->check(in_range(0, 1));
  cmd->add_flag("--local-control", o.local_control,
                "e-Series: the pendant in Local control (script-port programs ignored)");
  cmd->add_flag("--quiet", a->quiet, "no event log on stderr");
  cmd->callback([a, &run] { run = [a] { return run_sim(*a); }; });
}

}  // namespace lightpaint::cli
