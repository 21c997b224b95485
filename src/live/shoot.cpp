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
    case ShootEnd::stream_dry:
      return "stream_dry";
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

}  // namespace

std::optional<double> run_up_seconds(const std::string& script) {
  // The program's own header (lightpaint program writes it for every strategy but movep).
  const std::string key = "# lightpaint timing: run_up_s=";
  if (const std::size_t at = script.find(key); at != std::string::npos) {
    try {
      return std::stod(script.substr(at + key.size(), 20));
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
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

namespace {

// One shoot: the connection, the live loop's thread, the shutter commands and the record, with
// each stage a method (run_shoot below reads as the shoot's steps).
class ShootRun {
 public:
  ShootRun(LiveLoop& loop, FrameSink& sink, const ShootOptions& o)
      : loop_(loop),
        sink_(sink),
        o_(o),
        run_up_(run_up_seconds(o.script)),
        t0_(host_now_s()),
        start_hook_("lit-start", o.on_lit_start),
        end_hook_("lit-end", o.on_lit_end) {}
  ~ShootRun() { stop_loop(); }
  ShootRun(const ShootRun&) = delete;
  ShootRun& operator=(const ShootRun&) = delete;

  // Connects and checks that the arm is ready: powered, out of any safety stop, no program.
  void connect_and_check() {
    // Every sample kept for the pose log between drains (16k: half a minute at 500 Hz).
    stream_ = connect_rtde_stream(o_.host, o_.rtde_port, o_.frequency_hz, 1 << 14,
                                  [this](const std::string& l) { say(l); });
    r_.controller = stream_->client().version().text();
    rtde::RobotState state;
    for (int i = 0; i < 200 && !stream_->client().newest(state); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!stream_->client().newest(state))
      throw Error("the robot at " + o_.host + " sends no state over RTDE: check the controller");
    if (!safety_normal(state.safety_mode))
      throw Error("the arm is in a " + safety_text(state.safety_mode) +
                  ": clear it on the teach pendant, then shoot again");
    if (state.robot_mode != 7)
      throw Error("the arm is not running (robot mode " + std::to_string(state.robot_mode) +
                  "): power it on and release the brakes (lightpaint robot dashboard " + o_.host +
                  " power on, then brake release)");
    if (state.runtime_state == 2)
      throw Error(
          "a program is already running on the robot: stop it first (lightpaint robot "
          "dashboard " +
          o_.host + " stop)");
  }

  // The live loop on its own thread, stopped by stop_loop().
  void start_loop() {
    LiveOptions lo = o_.live;
    lo.stop = &stop_loop_;
    lo.on_state = [this, user = o_.live.on_state](double host_s, GateState s,
                                                  const std::string& why) {
      event(s == GateState::lit ? "display LIT" : "display dark: " + why);
      if (user) user(host_s, s, why);
    };
    lo.on_progress = o_.on_progress;
    loop_thread_ = std::thread([this, lo] {
      try {
        r_.live = loop_.run(*stream_, sink_, lo);
      } catch (...) {
        loop_error_ = std::current_exception();
      }
    });
  }

  void send_program() {
    if (o_.stream) o_.stream->start();
    send_script(o_.host, o_.script_port, o_.script);
    sent_at_ = last_sample_host_ = host_now_s();
    event("program sent");
  }

  // Follows the program until it ends or something stops the shoot.
  void follow() {
    std::vector<rtde::RobotState> fresh;
    while (!done_ && !end_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const double now = host_now_s();
      fresh.clear();
      stream_->drain(fresh);
      if (!fresh.empty()) last_sample_host_ = now;
      for (const rtde::RobotState& s : fresh) {
        on_sample(s, now);
        if (end_) break;
      }
      if (end_) break;
      if (!start_hook_.started() && !o_.on_lit_start.empty() && now >= start_hook_at_ &&
          r_.lit_end_host_s == 0) {
        event("running --on-lit-start");
        start_hook_.start();
      }
      end_hook_.poll();
      check_stops(now);
    }
    if (end_) {
      event(r_.reason);
      // A safety stop has stopped the program already; otherwise stop it (a robot that went
      // silent may still answer on the dashboard).
      if (*end_ != ShootEnd::protective_stop) stop_program();
    } else {
      event("program ended");
    }
    fire_end_hook();  // the shoot stopped, or a program that ended while lit
  }

  // The loop stopped (after the last dark frame had a moment to be shown and reported), the
  // shutter commands waited for, the record completed.
  ShootResult finish() {
    for (int i = 0; i < 30; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      start_hook_.poll();
      end_hook_.poll();
    }
    stop_loop();
    if (loop_error_) std::rethrow_exception(loop_error_);
    r_.frames = loop_.records();
    r_.end = end_.value_or(ShootEnd::finished);
    wait_for_hooks();
    stream_->drain(r_.states);
    order_by_timestamp(r_.states);
    return std::move(r_);
  }

 private:
  void say(const std::string& line) const {
    if (o_.say) o_.say(line);
  }
  void event(const std::string& what) {
    char stamp[32];
    std::snprintf(stamp, sizeof stamp, "%8.3f s  ", host_now_s() - t0_);
    {
      const std::lock_guard lock(events_mutex_);
      r_.events.push_back(stamp + what);
    }
    say(what);
  }

  // One controller sample: the program's progress through its register, and its safety.
  void on_sample(const rtde::RobotState& s, double now) {
    r_.states.push_back(s);
    if (!started_ && s.runtime_state == 2) {
      started_ = true;
      r_.program_started_host_s = now;
      event("program running");
    }
    const int reg = s.output_int_register[kSweepRegister];
    if (reg != last_register_) {
      if (reg == kDryRun) event("the program is a dry run: the display stays dark");
      if (reg == kRunUp && !runup_seen_) {
        runup_seen_ = true;
        // The shutter's command, its lead before the light (at once without a known run-up).
        start_hook_at_ = now + (run_up_ ? std::max(0.0, *run_up_ - o_.shutter_lead.count()) : 0.0);
        event(run_up_ ? "run-up begins" : "run-up begins (its length unknown)");
      }
      if (reg == kLit) start_hook_at_ = std::min(start_hook_at_, now);
      if (reg == kLit && !lit_seen_) {
        lit_seen_ = true;
        r_.lit_start_host_s = now;
        event("lit part begins");
        if (start_hook_.started() && !start_hook_.poll())
          event(
              "note: --on-lit-start is still running as the light begins (right for a command "
              "that exposes the whole shot, late for one that only opens the shutter)");
      }
      if (last_register_ == kLit && reg != kLit) {
        r_.lit_end_host_s = now;
        event("lit part ends");
        fire_end_hook();
      }
      last_register_ = reg;
    }
    if (!safety_normal(s.safety_mode))
      stop_because(ShootEnd::protective_stop,
                   "the arm went into a " + safety_text(s.safety_mode) +
                       " during the shoot: the display was dark from that moment; clear it on "
                       "the teach pendant, find what it hit or which limit it reached, and shoot "
                       "again");
    if (started_ && s.runtime_state == 1) done_ = true;
  }

  // What stops a shoot besides the arm itself.
  void check_stops(double now) {
    if (start_hook_.started() && start_hook_.poll() && start_hook_.run().exit_status != 0 &&
        r_.lit_end_host_s == 0)
      stop_because(ShootEnd::hook_failed,
                   "--on-lit-start failed (exit status " +
                       std::to_string(start_hook_.run().exit_status) +
                       "): the camera did not open its shutter, so the program was stopped; run "
                       "the command by hand to see why");
    else if (o_.stop != nullptr && o_.stop->load())
      stop_because(ShootEnd::interrupted,
                   "the operator interrupted the shoot (Ctrl-C): the program was stopped");
    else if (now - last_sample_host_ > o_.lost_after.count())
      stop_because(ShootEnd::robot_lost,
                   "the robot sent nothing for " + seconds_text(o_.lost_after.count()) +
                       ": the shoot was stopped; check the network and the controller");
    else if (!started_ && now - sent_at_ > o_.start_timeout.count())
      stop_because(ShootEnd::timeout,
                   "the program did not start within " + seconds_text(o_.start_timeout.count()) +
                       " of sending it: is the arm in remote control, and is the program "
                       "valid? (lightpaint robot send prints the controller's answer)");
    else if (now - sent_at_ > o_.timeout.count())
      stop_because(ShootEnd::timeout, "the program did not end within " +
                                          seconds_text(o_.timeout.count()) +
                                          " (--timeout): stopped it");
  }

  void stop_because(ShootEnd end, std::string reason) {
    if (end_) return;
    end_ = end;
    r_.reason = std::move(reason);
  }

  void fire_end_hook() {
    if (!o_.on_lit_end.empty() && !end_hook_.started() && (lit_seen_ || start_hook_.started())) {
      event("running --on-lit-end");
      end_hook_.start();
    }
  }

  void stop_program() {
    try {
      DashboardClient d(o_.host, o_.dashboard_port);
      d.command("stop");
      event("program stopped (dashboard stop)");
    } catch (const std::exception& e) {
      event(std::string("could not stop the program through the dashboard: ") + e.what() +
            ": stop it on the teach pendant");
    }
  }

  void stop_loop() {
    stop_loop_ = true;
    if (loop_thread_.joinable()) loop_thread_.join();
  }

  // The shutter commands may still be busy after the sweep (a camera downloading its picture).
  void wait_for_hooks() {
    const double until = host_now_s() + o_.hook_timeout.count();
    while (!(start_hook_.poll() && end_hook_.poll()) && host_now_s() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (Hook* h : {&start_hook_, &end_hook_}) {
      if (!h->started()) continue;
      if (!h->poll()) {
        h->kill_now();
        event("--on-" + h->run().event + " still ran " + seconds_text(o_.hook_timeout.count()) +
              " after the sweep (--hook-timeout): stopped it");
      } else if (h->run().exit_status != 0) {
        event("--on-" + h->run().event + " ended with exit status " +
              std::to_string(h->run().exit_status));
      }
      r_.hooks.push_back(h->run());
    }
  }

  LiveLoop& loop_;
  FrameSink& sink_;
  const ShootOptions& o_;
  const std::optional<double> run_up_;
  const double t0_;
  ShootResult r_;
  std::mutex events_mutex_;
  std::unique_ptr<RtdeStream> stream_;
  std::atomic<bool> stop_loop_{false};
  std::thread loop_thread_;
  std::exception_ptr loop_error_;
  Hook start_hook_, end_hook_;
  bool started_ = false, done_ = false, lit_seen_ = false, runup_seen_ = false;
  int last_register_ = -1;
  double start_hook_at_ = std::numeric_limits<double>::infinity();
  double sent_at_ = 0, last_sample_host_ = 0;
  std::optional<ShootEnd> end_;
};

}  // namespace

ShootResult run_shoot(LiveLoop& loop, FrameSink& sink, const ShootOptions& o) {
  require_urscript_program(o.script);
  if (!(o.timeout.count() > 0 && o.start_timeout.count() > 0 && o.hook_timeout.count() >= 0 &&
        o.lost_after.count() > 0))
    throw InputError("the shoot's timeouts must be positive");
  if (!(o.shutter_lead.count() >= 0 && o.shutter_lead.count() < 3600))
    throw InputError("the shutter's lead must be 0-3600 s");
  // Before anything moves or the shutter opens: an e-Series in Local control would ignore the
  // program.
  require_remote_control(o.host, o.dashboard_port);
  ShootRun shoot(loop, sink, o);
  shoot.connect_and_check();
  shoot.start_loop();
  shoot.send_program();
  shoot.follow();
  ShootResult r = shoot.finish();
  if (o.stream) {
    r.stream = o.stream->finish();
    if (r.stream->ended != "done" && r.end == ShootEnd::finished) {
      r.end = ShootEnd::stream_dry;
      r.reason = r.stream->message;
    }
  }
  return r;
}

void make_shoot_folder(const std::filesystem::path& dir) {
  for (const char* f : {"frames.csv", "poses.csv", "shoot.json", "shown.png"})
    if (std::filesystem::exists(dir / f))
      throw InputError(dir.string() + " has a shoot in it already (" + f +
                       "): give another --out, or move that one away");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("--out " + dir.string() + ": cannot create the folder (" + ec.message() + ")");
}

}  // namespace lightpaint
