// lightpaint robot ...: talk to a UR controller (or lightpaint sim-robot): record the pose
// stream, send a program, run a shoot while recording, dashboard commands.
// lightpaint sim-robot: the simulated controller.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/sim_robot.hpp"
#include "lightpaint/robot/urscript.hpp"

namespace lightpaint::cli {
namespace {
using clock = std::chrono::steady_clock;

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) {
  g_interrupted = true;
}
void catch_interrupt() {
  g_interrupted = false;
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
}

std::uint16_t port_of(int p, const char* flag) {
  if (p < 0 || p > 65535) throw InputError(std::string(flag) + " must be a port number 0..65535");
  return static_cast<std::uint16_t>(p);
}

double measured_rate(const std::vector<rtde::RobotState>& s) {
  if (s.size() < 2) return 0;
  return static_cast<double>(s.size() - 1) / (s.back().timestamp - s.front().timestamp);
}

struct RecordArgs {
  std::string host;
  int port = 30004;
  double frequency = 125, duration_s = 0;
  std::string out;
  bool sweep_only = false, json = false;
};

nlohmann::json stream_json(const RtdeClient& c, const std::vector<rtde::RobotState>& s) {
  const RtdeStats st = c.stats();
  return {{"controller_version", c.version().text()},
          {"requested_hz", 0},
          {"controller_rate_hz", c.actual_frequency()},
          {"samples", s.size()},
          {"measured_hz", measured_rate(s)},
          {"duration_s", s.size() > 1 ? s.back().timestamp - s.front().timestamp : 0.0},
          {"skipped", st.skipped},
          {"stalls", st.stalls},
          {"longest_silence_ms", st.longest_silence_s * 1000},
          {"drops", st.drops},
          {"reconnects", st.reconnects}};
}

/// Connects, handshakes and starts reading (throws what RtdeClient::start throws).
std::unique_ptr<RtdeClient> start_client(const std::string& host, int port, const char* flag,
                                         double frequency) {
  RtdeClientOptions o;
  o.host = host;
  o.port = port_of(port, flag);
  o.frequency = frequency;
  auto client = std::make_unique<RtdeClient>(o);
  client->start();
  return client;
}

int run_record(const RecordArgs& a) {
  if (a.out.empty()) throw InputError("give --out poses.csv");
  if (!(a.duration_s >= 0 && a.duration_s < 1e9))
    throw InputError("--duration must be a number of seconds >= 0 (0: until Ctrl-C)");
  const auto client_ptr = start_client(a.host, a.port, "--port", a.frequency);
  RtdeClient& client = *client_ptr;
  catch_interrupt();
  std::vector<rtde::RobotState> samples;
  samples.reserve(static_cast<std::size_t>(std::max(1.0, a.duration_s) * 510));
  const auto t0 = clock::now();
  Progress bar("recording", a.duration_s > 0 ? static_cast<std::size_t>(a.duration_s * 10) : 0);
  while (!g_interrupted) {
    const double elapsed = std::chrono::duration<double>(clock::now() - t0).count();
    if (a.duration_s > 0 && elapsed >= a.duration_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    client.drain(samples);
    bar.update(static_cast<std::size_t>(elapsed * 10));
  }
  client.stop();
  client.drain(samples);
  order_by_timestamp(samples);
  if (a.sweep_only)
    std::erase_if(samples,
                  [](const auto& s) { return s.output_int_register[kSweepRegister] == kIdle; });
  if (samples.empty())
    throw Error("no pose samples were received" +
                std::string(a.sweep_only ? " while a sweep ran (register 24 stayed 0)" : ""));
  write_text_file(a.out, pose_log_csv(samples));
  nlohmann::json j = stream_json(client, samples);
  j["requested_hz"] = a.frequency;
  j["out"] = a.out;
  if (a.json)
    print_json(j);
  else
    std::cout << "recorded " << samples.size() << " poses at " << measured_rate(samples)
              << " Hz (controller " << client.version().text() << ") to " << a.out << "\n";
  return 0;
}

struct RunArgs {
  std::string script, host, out, plan;
  int rtde_port = 30004, script_port = 30002, dashboard_port = 29999;
  double frequency = 125, timeout_s = 600;
  bool json = false;
};

std::string read_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open " + path + ": check the path");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run_run(const RunArgs& a) {
  const std::string text = read_script(a.script);
  const auto client_ptr = start_client(a.host, a.rtde_port, "--rtde-port", a.frequency);
  RtdeClient& client = *client_ptr;
  send_script(a.host, port_of(a.script_port, "--script-port"), text);
  catch_interrupt();
  std::vector<rtde::RobotState> samples;
  samples.reserve(1 << 16);
  bool started = false, finished = false;
  const auto t0 = clock::now();
  Progress bar("sweep", 0);
  while (!finished) {
    if (g_interrupted) {
      DashboardClient d(a.host, port_of(a.dashboard_port, "--dashboard-port"));
      d.command("stop");
      client.stop();
      throw Error("interrupted: the program was stopped (dashboard stop); nothing was written");
    }
    if (std::chrono::duration<double>(clock::now() - t0).count() > a.timeout_s) {
      DashboardClient d(a.host, port_of(a.dashboard_port, "--dashboard-port"));
      d.command("stop");
      throw Error("the program did not finish within --timeout " + std::to_string(a.timeout_s) +
                  " s: stopped it");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::size_t before = samples.size();
    client.drain(samples);
    for (std::size_t i = before; i < samples.size(); ++i) {
      if (samples[i].runtime_state == 2) started = true;
      if (started && samples[i].runtime_state == 1) finished = true;
      if (samples[i].safety_mode != 1 && samples[i].safety_mode != 2) {
        client.stop();
        throw Error("the robot went into a protective stop during the sweep: nothing was written");
      }
    }
    bar.update(0);
  }
  client.stop();
  order_by_timestamp(samples);
  std::erase_if(samples,
                [](const auto& s) { return s.output_int_register[kSweepRegister] == kIdle; });
  if (samples.empty()) throw Error("the program ran but never reported a sweep (register 24)");
  if (!a.out.empty()) write_text_file(a.out, pose_log_csv(samples));
  std::size_t lit = 0;
  for (const auto& s : samples) lit += s.output_int_register[kSweepRegister] == kLit;
  nlohmann::json j = stream_json(client, samples);
  if (!a.plan.empty()) {
    // How the arm followed the plan (light painting: the recorded TCP is the display).
    const PlanFile plan = read_plan(a.plan);
    double lit_start = 0, lit_end = 0;
    lit_range(plan.stations, lit_start, lit_end);
    if (const auto f = follow_figures(samples, display_path(plan.stations, plan.T_base_model),
                                      lit_start, lit_end, plan.speed_m_s))
      j["follow"] = {{"max_mm", f->max_mm},
                     {"mean_mm", f->mean_mm},
                     {"max_deg", f->max_deg},
                     {"mean_deg", f->mean_deg},
                     {"lit_speed_mm_s", f->lit_speed_m_s * 1000},
                     {"worst_window_speed_mm_s", f->worst_window_speed_m_s * 1000},
                     {"lit_duration_s", f->lit_duration_s}};
  }
  j["lit_samples"] = lit;
  j["lit_duration_s"] = static_cast<double>(lit) / std::max(1.0, client.actual_frequency());
  j["out"] = a.out;
  if (a.json)
    print_json(j);
  else
    std::cout << "sweep done: " << samples.size() << " poses (" << lit << " lit) at "
              << measured_rate(samples) << " Hz" << (a.out.empty() ? "" : " to " + a.out) << "\n";
  return 0;
}

struct SendArgs {
  std::string script, host;
  int port = 30002;
};

int run_send(const SendArgs& a) {
  send_script(a.host, port_of(a.port, "--port"), read_script(a.script));
  std::cout << "sent " << a.script << " to " << a.host << ":" << a.port << "\n";
  return 0;
}

struct DashArgs {
  std::string host;
  int port = 29999;
  std::vector<std::string> words;
};

int run_dashboard(const DashArgs& a) {
  std::string cmd;
  for (const auto& w : a.words) cmd += (cmd.empty() ? "" : " ") + w;
  DashboardClient d(a.host, port_of(a.port, "--port"));
  std::cout << d.command(cmd) << "\n";
  return 0;
}

struct SimArgs {
  std::string robot = "ur10", host = "127.0.0.1", programs = ".";
  int rtde_port = 30004, script_port = 30002, dashboard_port = 29999;
  double jitter_ms = 0, drop_rate = 0, duration_s = 0, stop_at_s = -1, close_at_s = -1;
  double stall_at_s = -1, stall_for_s = 0.5;
  unsigned seed = 1;
  bool power_off = false, quiet = false, faults_after_lit = false;
};

int run_sim(const SimArgs& a) {
  SimRobotOptions o;
  o.arm = a.robot;
  o.host = a.host;
  o.rtde_port = port_of(a.rtde_port, "--rtde-port");
  o.script_port = port_of(a.script_port, "--script-port");
  o.dashboard_port = port_of(a.dashboard_port, "--dashboard-port");
  o.jitter_ms = a.jitter_ms;
  o.drop_rate = a.drop_rate;
  o.seed = a.seed;
  o.powered = !a.power_off;
  o.programs_dir = a.programs;
  if (!a.quiet) o.log = [](const std::string& l) { std::cerr << l << "\n"; };
  if (!(a.duration_s >= 0 && a.duration_s < 1e9))
    throw InputError("--duration must be a number of seconds >= 0 (0: until Ctrl-C)");
  SimRobot sim(o);
  sim.start();
  std::cout << "{\"rtde_port\": " << sim.rtde_port() << ", \"script_port\": " << sim.script_port()
            << ", \"dashboard_port\": " << sim.dashboard_port() << "}" << std::endl;
  catch_interrupt();
  const auto t0 = clock::now();
  if (!(a.stall_for_s > 0 && a.stall_for_s < 3600))
    throw InputError("--stall-for must be 0-3600 s");
  bool stopped = false, closed = false, stalled = false;
  // The faults' clock: from the start, or from the moment a program first says lit.
  std::optional<clock::time_point> lit_at;
  while (!g_interrupted) {
    const auto now = clock::now();
    const double since_start = std::chrono::duration<double>(now - t0).count();
    if (a.duration_s > 0 && since_start >= a.duration_s) break;
    if (a.faults_after_lit && !lit_at && sim.state().output_int_register[24] == 2) lit_at = now;
    const double t = !a.faults_after_lit ? since_start
                     : lit_at            ? std::chrono::duration<double>(now - *lit_at).count()
                                         : -1;
    if (t < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (!stopped && a.stop_at_s >= 0 && t >= a.stop_at_s) {
      sim.protective_stop("--protective-stop-at");
      stopped = true;
    }
    if (!stalled && a.stall_at_s >= 0 && t >= a.stall_at_s) {
      sim.stall_rtde(a.stall_for_s);
      stalled = true;
    }
    if (!closed && a.close_at_s >= 0 && t >= a.close_at_s) {
      sim.close_rtde_connections();
      closed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  sim.stop();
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
  rec->add_option("--port", r->port, "RTDE port");
  rec->add_option("--frequency", r->frequency, "Hz (CB3: up to 125, e-Series: 500)");
  rec->add_option("--duration", r->duration_s, "seconds (0: until Ctrl-C)");
  rec->add_flag("--sweep-only", r->sweep_only, "keep only samples while a lightpaint sweep runs");
  rec->add_option("--out", r->out, "pose log to write (t_s,x_mm,y_mm,z_mm,rx,ry,rz)")->required();
  rec->add_flag("--json", r->json, "print the figures as JSON");
  rec->callback([r, &run] { run = [r] { return run_record(*r); }; });

  auto u = std::make_shared<RunArgs>();
  CLI::App* rn =
      robot->add_subcommand("run", "Send a sweep program and record its poses until it ends");
  rn->add_option("SCRIPT", u->script, "URScript from lightpaint program")->required();
  rn->add_option("--robot", u->host, "the controller's address")->required();
  rn->add_option("--out", u->out, "pose log of the sweep to write");
  rn->add_option("--plan", u->plan, "plan.json: also report how closely the arm followed it");
  rn->add_option("--rtde-port", u->rtde_port);
  rn->add_option("--script-port", u->script_port);
  rn->add_option("--dashboard-port", u->dashboard_port);
  rn->add_option("--frequency", u->frequency, "RTDE rate, Hz");
  rn->add_option("--timeout", u->timeout_s, "stop the program after this many seconds");
  rn->add_flag("--json", u->json, "print the figures as JSON");
  rn->callback([u, &run] { run = [u] { return run_run(*u); }; });

  auto s = std::make_shared<SendArgs>();
  CLI::App* snd = robot->add_subcommand("send", "Send a URScript program (secondary interface)");
  snd->add_option("SCRIPT", s->script, "URScript file")->required();
  snd->add_option("--robot", s->host, "the controller's address")->required();
  snd->add_option("--port", s->port);
  snd->callback([s, &run] { run = [s] { return run_send(*s); }; });

  auto d = std::make_shared<DashArgs>();
  CLI::App* dash = robot->add_subcommand(
      "dashboard",
      "One dashboard command: play, stop, pause, robotmode, programState, safetystatus ...");
  dash->add_option("COMMAND", d->words, "the command and its arguments")
      ->required()
      ->default_str("");
  dash->add_option("--robot", d->host, "the controller's address")->required();
  dash->add_option("--port", d->port);
  dash->callback([d, &run] { run = [d] { return run_dashboard(*d); }; });
}

void add_sim_robot(CLI::App& app, Action& run) {
  auto a = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim-robot", "A simulated UR controller on loopback: RTDE, script and dashboard ports");
  cmd->add_option("--robot", a->robot, "ur3, ur5, ur10, ur3e, ur5e, ur10e, ur16e");
  cmd->add_option("--host", a->host, "address to listen on");
  cmd->add_option("--rtde-port", a->rtde_port, "0: any free port");
  cmd->add_option("--script-port", a->script_port);
  cmd->add_option("--dashboard-port", a->dashboard_port);
  cmd->add_option("--jitter-ms", a->jitter_ms, "send each data package up to this late");
  cmd->add_option("--drop-rate", a->drop_rate, "probability of skipping a data package");
  cmd->add_option("--seed", a->seed);
  cmd->add_option("--programs", a->programs, "folder where dashboard load finds programs");
  cmd->add_flag("--power-off", a->power_off, "start powered off (power on, brake release first)");
  cmd->add_option("--duration", a->duration_s, "exit after this many seconds (0: until Ctrl-C)");
  cmd->add_option("--protective-stop-at", a->stop_at_s, "fault: a protective stop after S seconds")
      ->default_str("");
  cmd->add_option("--close-rtde-at", a->close_at_s,
                  "fault: close every RTDE connection after S seconds")
      ->default_str("");
  cmd->add_option("--stall-rtde-at", a->stall_at_s,
                  "fault: the RTDE stream silent (connection open) after S seconds...")
      ->default_str("");
  cmd->add_option("--stall-for", a->stall_for_s, "...for this long");
  cmd->add_flag("--faults-after-lit", a->faults_after_lit,
                "count the fault times from the moment the program first says lit");
  cmd->add_flag("--quiet", a->quiet, "no event log on stderr");
  cmd->callback([a, &run] { run = [a] { return run_sim(*a); }; });
}

}  // namespace lightpaint::cli
