#include "lightpaint/live/shoot.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "lightpaint/core/error.hpp"
#include "lightpaint/live/stream.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/urscript.hpp"

extern char** environ;

namespace lightpaint {

const char* shoot_end_name(ShootEnd end) {
  switch (end) {
    case ShootEnd::finished:
      return "finished";
    case ShootEnd::interrupted:
      return "interrupted";
    case ShootEnd::protective_stop:
      return "protective_stop";
    case ShootEnd::robot_lost:
      return "robot_lost";
    case ShootEnd::timeout:
      return "timeout";
    case ShootEnd::hook_failed:
      return "hook_failed";
  }
  return "?";
}

namespace {

// A shell command running beside the shoot (a camera's shutter): its output goes to stderr (stdout
// is the program's JSON), LIGHTPAINT_EVENT in its environment says which edge it is for.
class Hook {
 public:
  Hook(std::string event, std::string command) {
    run_.event = std::move(event);
    run_.command = std::move(command);
  }
  ~Hook() { kill_now(); }
  Hook(const Hook&) = delete;
  Hook& operator=(const Hook&) = delete;

  void start() {
    std::vector<std::string> env_text;
    for (char** e = environ; *e != nullptr; ++e)
      if (std::string_view(*e).rfind("LIGHTPAINT_EVENT=", 0) != 0) env_text.emplace_back(*e);
    env_text.push_back("LIGHTPAINT_EVENT=" + run_.event);
    std::vector<char*> env;
    for (std::string& s : env_text) env.push_back(s.data());
    env.push_back(nullptr);
    std::string sh = "/bin/sh", dash_c = "-c";
    char* argv[] = {sh.data(), dash_c.data(), run_.command.data(), nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
    run_.started_host_s = host_now_s();
    const int err = posix_spawn(&pid_, "/bin/sh", &actions, nullptr, argv, env.data());
    posix_spawn_file_actions_destroy(&actions);
    if (err != 0) {
      pid_ = -1;
      run_.ended_host_s = run_.started_host_s;
      run_.exit_status = 127;
    }
  }
  bool started() const { return run_.started_host_s > 0; }
  /// True once it has ended (or never started).
  bool poll() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
    pid_ = -1;
    run_.ended_host_s = host_now_s();
    run_.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return true;
  }
  void kill_now() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 100 && waitpid(pid_, &status, WNOHANG) != pid_; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (waitpid(pid_, &status, WNOHANG) == 0) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    pid_ = -1;
    run_.ended_host_s = host_now_s();
    run_.exit_status = -1;
  }
  const HookRun& run() const { return run_; }

 private:
  HookRun run_;
  pid_t pid_ = -1;
};

std::string seconds_text(double s) {
  char t[32];
  std::snprintf(t, sizeof t, "%g s", s);
  return t;
}

bool safety_normal(std::int32_t mode) {
  return mode == 1 || mode == 2;  // NORMAL, REDUCED
}

std::string safety_text(std::int32_t mode) {
  switch (mode) {
    case 3:
      return "protective stop";
    case 4:
      return "recovery";
    case 5:
      return "safeguard stop";
    case 6:
      return "system emergency stop";
    case 7:
      return "robot emergency stop";
    case 8:
      return "violation";
    case 9:
      return "fault";
    default:
      return "safety mode " + std::to_string(mode);
  }
}

std::unique_ptr<RtdeStream> connect(const ShootOptions& o,
                                    const std::function<void(const std::string&)>& say) {
  try {
    return std::make_unique<RtdeStream>(o.host, o.rtde_port, o.frequency_hz, 1 << 14);
  } catch (const InputError& e) {
    if (o.frequency_hz <= 125) throw;
    say(std::string(e.what()) + "; asking for 125 Hz (a CB3)");
    return std::make_unique<RtdeStream>(o.host, o.rtde_port, 125, 1 << 14);
  }
}

}  // namespace

std::optional<double> run_up_seconds(const std::string& script) {
  const std::string run_up = "write_output_integer_register(" + std::to_string(kSweepRegister) +
                             ", " + std::to_string(kRunUp) + ")";
  const std::string lit = "write_output_integer_register(" + std::to_string(kSweepRegister) + ", " +
                          std::to_string(kLit) + ")";
  const std::size_t a = script.find(run_up);
  if (a == std::string::npos) return std::nullopt;
  const std::size_t b = script.find(lit, a);
  if (b == std::string::npos) return std::nullopt;
  double seconds = 0;
  for (std::size_t at = script.find("servoj(", a); at != std::string::npos && at < b;
       at = script.find("servoj(", at + 1)) {
    const std::size_t t = script.find("t=", at);
    const std::size_t end = script.find('\n', at);
    if (t == std::string::npos || t > end) return std::nullopt;
    try {
      seconds += std::stod(script.substr(t + 2, 16));
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return seconds;
}

ShootResult run_shoot(LiveLoop& loop, FrameSink& sink, const ShootOptions& o) {
  require_urscript_program(o.script);
  if (!(o.timeout_s > 0 && o.start_timeout_s > 0 && o.hook_timeout_s >= 0 && o.lost_after_s > 0))
    throw InputError("the shoot's timeouts must be positive");
  if (!(o.shutter_lead_s >= 0 && o.shutter_lead_s < 3600))
    throw InputError("the shutter's lead must be 0-3600 s");
  const std::optional<double> run_up = run_up_seconds(o.script);
  const auto say = [&](const std::string& line) {
    if (o.say) o.say(line);
  };
  ShootResult r;
  std::mutex events_mutex;
  const double t0 = host_now_s();
  auto event = [&](const std::string& what) {
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%8.3f s  ", host_now_s() - t0);
    {
      const std::lock_guard lock(events_mutex);
      r.events.push_back(stamp + what);
    }
    say(what);
  };

  std::unique_ptr<RtdeStream> stream = connect(o, say);
  r.controller = stream->client().version().text();
  // The arm must be ready: powered, out of any safety stop, not running a program.
  rtde::RobotState state;
  for (int i = 0; i < 200 && !stream->client().newest(state); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!stream->client().newest(state))
    throw Error("the robot at " + o.host + " sends no state over RTDE: check the controller");
  if (!safety_normal(state.safety_mode))
    throw Error("the arm is in a " + safety_text(state.safety_mode) +
                ": clear it on the teach pendant, then shoot again");
  if (state.robot_mode != 7)
    throw Error("the arm is not running (robot mode " + std::to_string(state.robot_mode) +
                "): power it on and release the brakes (lightpaint robot dashboard " + o.host +
                " power on, then brake release)");
  if (state.runtime_state == 2)
    throw Error(
        "a program is already running on the robot: stop it first (lightpaint robot "
        "dashboard " +
        o.host + " stop)");

  // The live loop on its own thread, stopped by the shoot.
  std::atomic<bool> stop_loop{false};
  LiveOptions lo = o.live;
  lo.stop = &stop_loop;
  const auto user_state = o.live.on_state;
  lo.on_state = [&](double host_s, GateState s, const std::string& why) {
    event(s == GateState::lit ? "display LIT" : "display dark: " + why);
    if (user_state) user_state(host_s, s, why);
  };
  lo.on_progress = o.on_progress;
  std::exception_ptr loop_error;
  std::thread loop_thread([&] {
    try {
      r.live = loop.run(*stream, sink, lo);
    } catch (...) {
      loop_error = std::current_exception();
    }
  });
  auto finish_loop = [&] {
    stop_loop = true;
    if (loop_thread.joinable()) loop_thread.join();
  };

  bool started = false, done = false, lit_seen = false, runup_seen = false;
  double start_hook_at = std::numeric_limits<double>::infinity();
  Hook start_hook("lit-start", o.on_lit_start), end_hook("lit-end", o.on_lit_end);
  auto fire_end_hook = [&] {
    if (!o.on_lit_end.empty() && !end_hook.started() && (lit_seen || start_hook.started())) {
      event("running --on-lit-end");
      end_hook.start();
    }
  };
  auto stop_program = [&] {
    try {
      DashboardClient d(o.host, o.dashboard_port);
      d.command("stop");
      event("program stopped (dashboard stop)");
    } catch (const std::exception& e) {
      event(std::string("could not stop the program through the dashboard: ") + e.what() +
            ": stop it on the teach pendant");
    }
  };

  try {
    send_script(o.host, o.script_port, o.script);
  } catch (...) {
    finish_loop();
    throw;
  }
  event("program sent");

  int last_register = -1;
  std::optional<ShootEnd> end;
  double last_sample_host = host_now_s();
  const double sent_at = last_sample_host;
  std::vector<rtde::RobotState> fresh;
  while (!done && !end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const double now = host_now_s();
    fresh.clear();
    stream->drain(fresh);
    if (!fresh.empty()) last_sample_host = now;
    for (const rtde::RobotState& s : fresh) {
      r.states.push_back(s);
      if (!started && s.runtime_state == 2) {
        started = true;
        r.program_started_host_s = now;
        event("program running");
      }
      const int reg = s.output_int_register[kSweepRegister];
      if (reg != last_register) {
        if (reg == kDryRun) event("the program is a dry run: the display stays dark");
        if (reg == kRunUp && !runup_seen) {
          runup_seen = true;
          // The shutter's command, its lead before the light (at once without a known run-up).
          start_hook_at = now + (run_up ? std::max(0.0, *run_up - o.shutter_lead_s) : 0.0);
          char t[96];
          std::snprintf(t, sizeof t, "run-up begins%s", run_up ? "" : " (its length unknown)");
          event(t);
        }
        if (reg == kLit) start_hook_at = std::min(start_hook_at, now);
        if (reg == kLit && !lit_seen) {
          lit_seen = true;
          r.lit_start_host_s = now;
          event("lit part begins");
          if (start_hook.started() && !start_hook.poll())
            event(
                "note: --on-lit-start is still running as the light begins (right for a "
                "command that exposes the whole shot, late for one that only opens the shutter)");
        }
        if (last_register == kLit && reg != kLit) {
          r.lit_end_host_s = now;
          event("lit part ends");
          fire_end_hook();
        }
        last_register = reg;
      }
      if (!safety_normal(s.safety_mode)) {
        end = ShootEnd::protective_stop;
        r.reason = "the arm went into a " + safety_text(s.safety_mode) +
                   " during the shoot: the display was dark from that moment; clear it on the "
                   "teach pendant, find what it hit or which limit it reached, and shoot again";
        break;
      }
      if (started && s.runtime_state == 1) done = true;
    }
    if (end) break;
    if (!start_hook.started() && !o.on_lit_start.empty() && now >= start_hook_at &&
        r.lit_end_host_s == 0) {
      event("running --on-lit-start");
      start_hook.start();
    }
    end_hook.poll();
    if (start_hook.started() && start_hook.poll() && start_hook.run().exit_status != 0 &&
        r.lit_end_host_s == 0) {
      end = ShootEnd::hook_failed;
      r.reason = "--on-lit-start failed (exit status " +
                 std::to_string(start_hook.run().exit_status) +
                 "): the camera did not open its shutter, so the program was stopped; run the "
                 "command by hand to see why";
    } else if (o.stop != nullptr && o.stop->load()) {
      end = ShootEnd::interrupted;
      r.reason = "the operator interrupted the shoot (Ctrl-C): the program was stopped";
    } else if (now - last_sample_host > o.lost_after_s) {
      end = ShootEnd::robot_lost;
      r.reason = "the robot sent nothing for " + seconds_text(o.lost_after_s) +
                 ": the shoot was stopped; check the network and the controller";
    } else if (!started && now - sent_at > o.start_timeout_s) {
      end = ShootEnd::timeout;
      r.reason = "the program did not start within " + seconds_text(o.start_timeout_s) +
                 " of sending it: is the arm in remote control, and is the program valid? "
                 "(lightpaint robot send prints the controller's answer)";
    } else if (now - sent_at > o.timeout_s) {
      end = ShootEnd::timeout;
      r.reason = "the program did not end within " + seconds_text(o.timeout_s) +
                 " (--timeout): stopped it";
    }
  }
  if (end) {
    event(r.reason);
    // A protective stop has stopped the program already; otherwise stop it (a lost robot may
    // still answer on the dashboard).
    if (*end != ShootEnd::protective_stop) stop_program();
    fire_end_hook();
  } else {
    event("program ended");
    fire_end_hook();  // a program that ended while lit
  }
  // A moment for the last dark frame to reach the display and be reported.
  for (int i = 0; i < 30; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    start_hook.poll();
    end_hook.poll();
  }
  finish_loop();
  if (loop_error) std::rethrow_exception(loop_error);
  r.frames = loop.records();
  r.end = end.value_or(ShootEnd::finished);

  // The shutter commands may still be busy (a camera downloading its picture).
  const double wait_until = host_now_s() + o.hook_timeout_s;
  while (!(start_hook.poll() && end_hook.poll()) && host_now_s() < wait_until &&
         !(o.stop != nullptr && o.stop->load() && r.end != ShootEnd::interrupted))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (Hook* h : {&start_hook, &end_hook}) {
    if (!h->started()) continue;
    if (!h->poll()) {
      h->kill_now();
      event("--on-" + h->run().event + " still ran " + seconds_text(o.hook_timeout_s) +
            " after the sweep (--hook-timeout): stopped it");
    } else if (h->run().exit_status != 0) {
      event("--on-" + h->run().event + " ended with exit status " +
            std::to_string(h->run().exit_status));
    }
    r.hooks.push_back(h->run());
  }
  stream->drain(r.states);
  order_by_timestamp(r.states);
  return r;
}

}  // namespace lightpaint
