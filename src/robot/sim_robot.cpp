#include "lightpaint/robot/sim_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>

#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"
#include "sim_program.hpp"

namespace lightpaint {

namespace {
using clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
constexpr std::size_t kHistory = 4096;
constexpr double kBootTime =
    100.0;  ///< the controller "booted" this long ago (URCL waits for 40 s)
enum Kind { kRtde = 0, kScript = 1, kDashboard = 2 };

const char* robot_mode_name(int m) {
  switch (m) {
    case 3:
      return "POWER_OFF";
    case 4:
      return "POWER_ON";
    case 5:
      return "IDLE";
    case 7:
      return "RUNNING";
    default:
      return "UNKNOWN";
  }
}

}  // namespace

/// A running program: the interpreter on a thread of its own, in lockstep with the controller's
/// clock. Each period the clock's thread lets it run until it asks something of the arm for that
/// period (a move's next target, a sleep's period); the clock's thread waits meanwhile and holds
/// the controller's lock, so the program's thread reads and writes the controller's state alone.

SimRobot::SimRobot(SimRobotOptions options)
    : o_(std::move(options)), arm_(ur_arm(o_.arm)), dt_(1 / arm_.controller_hz), rng_(o_.seed) {
  if (!(o_.jitter_ms >= 0 && o_.jitter_ms <= 1000))
    throw InputError("--jitter-ms must be between 0 and 1000");
  if (!(o_.drop_rate >= 0 && o_.drop_rate < 1)) throw InputError("--drop-rate must be in [0, 1)");
  if (o_.local_control && !arm_.e_series)
    throw InputError("--local-control is an e-Series mode: a " + arm_.name +
                     " (CB3) has no local and remote control");
  if (!(o_.max_joint_accel_rad_s2 > 0)) throw InputError("--max-joint-accel must be positive");
  if (!(o_.compile_s >= 0 && o_.compile_s_per_line >= 0))
    throw InputError("the compile delays must not be negative");
  jitter_ms_ = o_.jitter_ms;
  drop_rate_ = o_.drop_rate;
  history_.resize(kHistory);
  q_ = q_prev_ = o_.home;
  state_.robot_mode = o_.powered ? 7 : 3;
  state_.runtime_state = 1;
  update_state_locked();
}

SimRobot::~SimRobot() {
  stop();
}

void SimRobot::event(const std::string& line) {
  {
    std::lock_guard lock(mutex_);
    events_.push_back(line);
  }
  if (o_.log) o_.log(line);
}

void SimRobot::start() {
  listeners_[kRtde] = std::make_unique<net::Listener>(o_.host, o_.rtde_port);
  listeners_[kScript] = std::make_unique<net::Listener>(o_.host, o_.script_port);
  listeners_[kDashboard] = std::make_unique<net::Listener>(o_.host, o_.dashboard_port);
  rtde_port_ = listeners_[kRtde]->port();
  script_port_ = listeners_[kScript]->port();
  dashboard_port_ = listeners_[kDashboard]->port();
  stop_ = false;
  threads_.emplace_back([this] { tick_loop(); });
  for (int k = 0; k < 3; ++k) threads_.emplace_back([this, k] { accept_loop(*listeners_[k], k); });
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "sim-robot: %s (%s, %.0f Hz) on %s: RTDE %u, script %u, dashboard %u",
                arm_.name.c_str(), arm_.e_series ? "e-Series" : "CB3", arm_.controller_hz,
                o_.host.c_str(), rtde_port_, script_port_, dashboard_port_);
  event(buf);
}

void SimRobot::stop() {
  stop_ = true;
  ticked_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
  std::lock_guard lock(mutex_);
  abort_run_locked();
}

void SimRobot::tick_loop() {
  const auto t0 = clock::now();
  const auto period = std::chrono::duration<double>(dt_);
  for (std::uint64_t k = 1; !stop_; ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::duration_cast<clock::duration>(period * k));
    {
      std::lock_guard lock(mutex_);
      step();
      ++tick_;
      update_state_locked();
      history_[tick_ % kHistory] = state_;
    }
    ticked_.notify_all();
  }
}

void SimRobot::update_state_locked() {
  rtde::RobotState& s = state_;
  s.timestamp = kBootTime + static_cast<double>(tick_) * dt_;
  const Pose flange = forward_kinematics(arm_, q_);
  const Pose tool = flange * tcp_;
  const URPose before = s.actual_TCP_pose;
  s.actual_q = s.target_q = q_;
  for (int i = 0; i < 6; ++i) s.actual_qd[i] = (q_[i] - q_prev_[i]) / dt_;
  s.actual_TCP_pose = s.target_TCP_pose = ur_from_pose(tool);
  for (int i = 0; i < 3; ++i) s.actual_TCP_speed[i] = (s.actual_TCP_pose[i] - before[i]) / dt_;
  const Vec3d w = vector_from_rotation(pose_from_ur(s.actual_TCP_pose).linear() *
                                       pose_from_ur(before).linear().transpose()) /
                  dt_;
  for (int i = 0; i < 3; ++i) s.actual_TCP_speed[3 + i] = tick_ == 0 ? 0 : w[i];
  s.tcp_offset = ur_from_pose(tcp_);
  s.runtime_state = running_ ? (paused_ ? 4u : 2u) : 1u;
  s.speed_scaling = 1;
}

void SimRobot::note_locked(const std::string& line) {
  events_.push_back(line);
  if (o_.log) o_.log(line);
}

void SimRobot::fault_locked(const std::string& why) {
  abort_run_locked();
  running_ = false;
  paused_ = false;
  mode_ = ArmCommand::none;
  qd_ = {};
  state_.safety_mode = state_.safety_status = 3;  // PROTECTIVE_STOP
  note_locked("protective stop: " + why);
}

// The arm over one period, from the program's command (docs/robot.md, "The simulated
// controller"):
// - position (movej, movel, movep): the joints are where the controller's own trajectory puts
//   them;
// - servoj: the target through a first-order filter of time constant lookahead_time, which the
//   joints follow at the rate `gain` (1/s): behind a ramp by lookahead + 1/gain - one period,
//   31 ms at lookahead 0.03 s and gain 300 on an e-Series (a user measured about 34 ms);
// - speedj and stopj: the joint speeds move toward the command by at most a·period on the
//   leading joint (the others in proportion), and the joints integrate them;
// - nothing (a sleep, a program's end): servoj's filter goes on toward its last target; a speed
//   command that is not renewed decelerates to rest at its acceleration.
void SimRobot::advance_arm_locked() {
  ArmCommand c = cmd_;
  if (c.kind == ArmCommand::none) {
    if (mode_ == ArmCommand::servo) {
      c = servo_;
    } else if (mode_ == ArmCommand::speed) {
      c.kind = ArmCommand::speed;
      c.q = {};
      c.accel = stop_accel_;
    } else {
      qd_ = {};
      return;
    }
  }
  Joints q = q_;
  if (c.kind == ArmCommand::position) {
    q = c.q;
    for (int i = 0; i < 6; ++i) qd_[i] = (q[i] - q_[i]) / dt_;
  } else if (c.kind == ArmCommand::servo) {
    if (mode_ != ArmCommand::servo) servo_smoothed_ = q_;
    servo_ = c;
    const double alpha = dt_ / (c.lookahead_s + dt_);
    const double beta = std::min(1.0, c.gain * dt_);
    for (int i = 0; i < 6; ++i) {
      servo_smoothed_[i] += alpha * (c.q[i] - servo_smoothed_[i]);
      q[i] += beta * (servo_smoothed_[i] - q[i]);
      qd_[i] = (q[i] - q_[i]) / dt_;
    }
  } else {
    stop_accel_ = c.accel;
    double lead = 0;
    for (int i = 0; i < 6; ++i) lead = std::max(lead, std::abs(c.q[i] - qd_[i]));
    const double scale = lead > c.accel * dt_ ? c.accel * dt_ / lead : 1;
    for (int i = 0; i < 6; ++i) {
      qd_[i] += (c.q[i] - qd_[i]) * scale;
      q[i] += qd_[i] * dt_;
    }
  }
  mode_ = c.kind;
  q_ = q;
}

void SimRobot::step() {
  q_prev_ = q_;
  const Joints qd_before = qd_;
  cmd_ = {};
  if (state_.safety_mode != 1 || paused_) {
    qd_ = {};
    return;  // the arm holds where it is
  }
  if (run_ && running_ && tick_ >= run_->start_tick) {
    // Each thread of the program in turn (one started in this period runs in it too), until it
    // has given the arm this period.
    bool failed = false;
    for (std::size_t i = 0; i < run_->fibers.size() && !failed; ++i) {
      Fiber& f = *run_->fibers[i];
      if (f.done) continue;
      resume_fiber_locked(*run_, f);
      if (!fault_pending_.empty()) {
        const std::string why = fault_pending_;
        fault_pending_.clear();
        fault_locked(why);
        return;
      }
      failed = f.done && f.error;
    }
    if (failed || run_->fibers.front()->done) finish_run_locked();
  }
  advance_arm_locked();
  const bool check_accel = !resumed_;
  resumed_ = false;
  for (int i = 0; i < 6; ++i) {
    const double speed = std::abs(qd_[i]),
                 accel = check_accel ? std::abs(qd_[i] - qd_before[i]) / dt_ : 0.0;
    const char* what = std::abs(q_[i]) > arm_.position_limit[i]    ? "position limit"
                       : speed > arm_.max_speed[i] * 1.001         ? "speed limit"
                       : accel > o_.max_joint_accel_rad_s2 * 1.001 ? "acceleration limit"
                                                                   : nullptr;
    if (!what) continue;
    char buf[200];
    std::snprintf(
        buf, sizeof buf, "joint %d %s (%.1f deg/s, %.0f deg/s², %.1f deg) at script line %u", i + 1,
        what, speed * 180 / kPi, accel * 180 / kPi, q_[i] * 180 / kPi, state_.script_control_line);
    q_ = q_prev_;  // the safety system stops it where it was
    fault_locked(buf);
    return;
  }
}

bool SimRobot::start_program_locked(const std::string& text, urscript::CompileError* error,
                                    std::uint64_t session) {
  urscript::Program p;
  urscript::CompileError e;
  auto refuse = [&](const urscript::CompileError& why, const std::string& kind) {
    if (error) *error = why;
    note_locked(kind + ", line " + std::to_string(why.line) + ": " + why.message);
    return false;
  };
  if (!urscript::parse_program(text, p, e)) return refuse(e, "compile error");
  if (o_.max_motion_commands > 0 && p.motion_commands > o_.max_motion_commands)
    return refuse(
        {1, 1,
         "the program is too large for the controller: " + std::to_string(p.motion_commands) +
             " motion commands in " + std::to_string(p.lines) +
             " lines (this controller runs at most " + std::to_string(o_.max_motion_commands) +
             "); play the motion from a small program (lightpaint program's default "
             "spline strategy, or --strategy stream)"},
        "program refused");
  if (state_.robot_mode != 7 || state_.safety_mode != 1)
    return refuse(
        {1, 1,
         state_.safety_mode != 1
             ? "the robot is in a protective stop: unlock it (dashboard: unlock "
               "protective stop)"
             : std::string("the robot is not ready (") + robot_mode_name(state_.robot_mode) +
                   "): power on and release the brakes (dashboard: power on, brake "
                   "release)"},
        "program refused");
  abort_run_locked();  // a new def program interrupts the running one
  const double compile_s = o_.compile_s + o_.compile_s_per_line * static_cast<double>(p.lines);
  run_ = std::make_unique<Run>();
  run_->program = std::move(p);
  run_->session = std::make_unique<urscript::Session>(run_->program);
  run_->start_tick = tick_ + static_cast<std::uint64_t>(std::ceil(compile_s / dt_));
  start_fiber_locked(*run_, "");
  program_name_ = run_->program.name;
  script_session_ = session;
  running_ = true;
  paused_ = false;
  char buf[200];
  std::snprintf(
      buf, sizeof buf, "program %s started (%zu lines, %zu motion commands, compiled in %.2f s)",
      program_name_.c_str(), run_->program.lines, run_->program.motion_commands, compile_s);
  note_locked(buf);
  return true;
}

bool SimRobot::run_program(const std::string& text, urscript::CompileError* error,
                           std::uint64_t script_session) {
  std::lock_guard lock(mutex_);
  return start_program_locked(text, error, script_session);
}

bool SimRobot::program_running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

bool SimRobot::wait_idle(double timeout_s) const {
  std::unique_lock lock(mutex_);
  return ticked_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                          [&] { return !running_; });
}

void SimRobot::close_rtde_connections() {
  ++close_generation_;
  std::lock_guard lock(mutex_);
  for (auto& s : rtde_sockets_) s->shutdown();
  events_.push_back("fault: RTDE connections closed");
}

void SimRobot::stall_rtde(double seconds) {
  std::lock_guard lock(mutex_);
  stall_until_ = state_.timestamp + seconds;
  events_.push_back("fault: RTDE silent for " + std::to_string(seconds) + " s");
}

void SimRobot::protective_stop(const std::string& why) {
  std::lock_guard lock(mutex_);
  // The program pauses (it can be resumed after the stop is unlocked).
  const bool was = running_;
  state_.safety_mode = state_.safety_status = 3;
  paused_ = was;
  events_.push_back("protective stop: " + why);
}

void SimRobot::set_jitter_ms(double ms) {
  std::lock_guard lock(mutex_);
  jitter_ms_ = ms;
}
void SimRobot::set_drop_rate(double p) {
  std::lock_guard lock(mutex_);
  drop_rate_ = p;
}

rtde::RobotState SimRobot::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

std::vector<std::string> SimRobot::events() const {
  std::lock_guard lock(mutex_);
  return events_;
}

void SimRobot::accept_loop(net::Listener& listener, int kind) {
  std::vector<std::thread> sessions;
  while (!stop_) {
    net::Socket s = listener.accept(50);
    if (!s.valid()) continue;
    if (kind == kRtde)
      sessions.emplace_back(
          [this, sock = std::move(s)]() mutable { rtde_session(std::move(sock)); });
    else if (kind == kScript)
      sessions.emplace_back(
          [this, sock = std::move(s)]() mutable { script_session(std::move(sock)); });
    else
      sessions.emplace_back(
          [this, sock = std::move(s)]() mutable { dashboard_session(std::move(sock)); });
  }
  for (std::thread& t : sessions) t.join();
}

// --- RTDE ---------------------------------------------------------------------------------------

struct SimRobot::RtdeSession {
  std::shared_ptr<net::Socket> socket;
  std::optional<rtde::Recipe> recipe;
  std::uint64_t period = 1, sent_tick = 0;
  bool streaming = false, negotiated = false;
  std::vector<rtde::RobotState> due;
  std::vector<std::uint8_t> out;
  bool send(const std::vector<std::uint8_t>& p) const { return socket->send_all(p); }
};

bool SimRobot::rtde_package(RtdeSession& ss, std::uint8_t type, std::span<const std::uint8_t> p) {
  rtde::Reader r(p);
  const double max_hz = arm_.controller_hz;
  switch (type) {
    case rtde::kRequestProtocolVersion: {
      const std::uint16_t v = r.u16();
      ss.negotiated = v == 2;
      return ss.send(rtde::accepted_reply(rtde::kRequestProtocolVersion, ss.negotiated));
    }
    case rtde::kGetUrcontrolVersion:
      if (o_.text_in_handshake)
        ss.send(rtde::text_message("SafetySetup has not been confirmed yet", "sim-robot", 2));
      return arm_.e_series ? ss.send(rtde::version_reply(5, 11, 1, 108318))
                           : ss.send(rtde::version_reply(3, 15, 7, 106331));
    case rtde::kSetupOutputs: {
      const double f = r.f64();
      const std::vector<std::string> names = rtde::split_list(r.rest());
      std::vector<std::string> types;
      bool ok = ss.negotiated;
      for (const std::string& nm : names) {
        auto fld = rtde::output_field(nm);
        if (std::find(o_.missing_outputs.begin(), o_.missing_outputs.end(), nm) !=
            o_.missing_outputs.end())
          fld.reset();
        types.emplace_back(fld ? rtde::type_name(fld->type) : "NOT_FOUND");
        ok = ok && fld.has_value();
      }
      if (!(f >= 1 && f <= max_hz)) {
        ss.send(rtde::text_message("output frequency " + std::to_string(f) +
                                       " Hz out of range 1.." + std::to_string(max_hz),
                                   "RTDE", 1));
        ok = false;
      }
      std::uint8_t id = 0;
      if (ok) {
        std::lock_guard lock(mutex_);
        id = static_cast<std::uint8_t>(1 + (recipes_++ % 255));
      }
      if (ok) {
        ss.recipe = rtde::Recipe(id, names);
        // The output rate is the controller's divided by a whole number of periods.
        ss.period = static_cast<std::uint64_t>(std::floor(max_hz / f));
      } else {
        ss.recipe.reset();
      }
      return ss.send(rtde::setup_outputs_reply(id, types));
    }
    case rtde::kSetupInputs: {
      // The simulator takes no inputs.
      const std::vector<std::string> types(rtde::split_list(r.rest()).size(), "NOT_FOUND");
      auto reply = rtde::setup_outputs_reply(0, types);
      reply[2] = rtde::kSetupInputs;  // the same layout: recipe id, then the types
      return ss.send(reply);
    }
    case rtde::kStart: {
      ss.streaming = ss.recipe.has_value();
      {
        std::lock_guard lock(mutex_);
        ss.sent_tick = tick_;
      }
      return ss.send(rtde::accepted_reply(rtde::kStart, ss.streaming));
    }
    case rtde::kPause:
      ss.streaming = false;
      return ss.send(rtde::accepted_reply(rtde::kPause, true));
    case rtde::kTextMessage: {
      const auto m = rtde::parse_text_message(p);
      std::lock_guard lock(mutex_);
      events_.push_back("RTDE client says: " + m.message);
      return true;
    }
    case rtde::kDataPackage:
      return true;  // inputs: the simulator has none
    default:
      return ss.send(rtde::text_message("unknown package type " + std::to_string(type), "RTDE", 1));
  }
}

bool SimRobot::rtde_stream(RtdeSession& ss) {
  ss.due.clear();
  double jitter = 0, drop = 0;
  bool stalled = false;
  {
    std::unique_lock lock(mutex_);
    ticked_.wait_for(lock, std::chrono::duration<double>(2 * dt_),
                     [&] { return tick_ > ss.sent_tick || stop_; });
    if (tick_ > ss.sent_tick + kHistory - 8)
      ss.sent_tick = tick_ - (kHistory - 8);  // fell behind: skip
    for (std::uint64_t t = ss.sent_tick + 1; t <= tick_; ++t)
      if (t % ss.period == 0) ss.due.push_back(history_[t % kHistory]);
    ss.sent_tick = tick_;
    jitter = jitter_ms_, drop = drop_rate_;
    stalled = state_.timestamp < stall_until_;
    std::uniform_real_distribution<double> U(0, 1);
    for (auto it = ss.due.begin(); it != ss.due.end();) {
      if (drop > 0 && U(rng_) < drop)
        it = ss.due.erase(it);
      else
        ++it;
    }
    if (jitter > 0) jitter *= U(rng_);
  }
  if (stalled) return true;
  for (const rtde::RobotState& s : ss.due) {
    if (jitter > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(jitter));
    ss.recipe->encode(s, ss.out);
    if (!ss.send(ss.out)) return false;
  }
  return true;
}

void SimRobot::rtde_session(net::Socket socket_in) {
  RtdeSession ss;
  ss.socket = std::make_shared<net::Socket>(std::move(socket_in));
  {
    std::lock_guard lock(mutex_);
    rtde_sockets_.push_back(ss.socket);
  }
  const std::uint64_t generation = close_generation_;
  rtde::PackageSplitter splitter;
  std::vector<std::uint8_t> buf(1 << 16);
  ss.out.reserve(4096);
  bool alive = true;
  while (alive && !stop_ && generation == close_generation_) {
    const long n = ss.socket->receive(buf.data(), buf.size(), ss.streaming ? 0 : 20);
    if (n == 0 || n == -2) break;
    if (n > 0) {
      splitter.feed(buf.data(), static_cast<std::size_t>(n));
      std::uint8_t type = 0;
      std::span<const std::uint8_t> p;
      try {
        while (alive && splitter.next(type, p)) alive = rtde_package(ss, type, p);
      } catch (const Error&) {
        ss.send(rtde::text_message("malformed package", "RTDE", 1));
        break;
      }
    }
    if (ss.streaming) alive = alive && rtde_stream(ss);
  }
  ss.socket->close();
  std::lock_guard lock(mutex_);
  std::erase(rtde_sockets_, ss.socket);
}

// --- secondary interface (script) ----------------------------------------------------------

void SimRobot::script_session(net::Socket socket) {
  const std::uint64_t id = ++script_sessions_;
  std::string text;
  std::size_t scanned = 0;
  std::uint8_t buf[8192];
  auto last_state = clock::now() - std::chrono::seconds(1);
  auto message = [&](int line, int column, const std::string& what) {
    // A runtime-exception robot message: int32 size, uint8 20, uint64 time, int8 source,
    // uint8 10, int32 line, int32 column, text.
    std::vector<std::uint8_t> m;
    rtde::Writer w(m);
    w.u32(0), w.u8(20), w.u64(static_cast<std::uint64_t>(state().timestamp * 1e6)), w.u8(0xFE),
        w.u8(10), w.i32(line), w.i32(column), w.bytes(what);
    const auto size = static_cast<std::uint32_t>(m.size());
    m[0] = static_cast<std::uint8_t>(size >> 24), m[1] = static_cast<std::uint8_t>(size >> 16);
    m[2] = static_cast<std::uint8_t>(size >> 8), m[3] = static_cast<std::uint8_t>(size);
    socket.send_all(m);
  };
  while (!stop_) {
    if (clock::now() - last_state > std::chrono::milliseconds(100)) {
      // 10 Hz state: a ROBOT_STATE package (type 16) with a robot-mode sub-package (type 0):
      // int32 size, uint8 type, uint64 time (us), uint8 mode, uint8 program running.
      const rtde::RobotState s = state();
      std::vector<std::uint8_t> m;
      rtde::Writer w(m);
      w.u32(5 + 15), w.u8(16), w.u32(15), w.u8(0),
          w.u64(static_cast<std::uint64_t>(s.timestamp * 1e6)),
          w.u8(static_cast<std::uint8_t>(s.robot_mode)), w.u8(s.runtime_state == 2 ? 1 : 0);
      if (!socket.send_all(m)) break;
      last_state = clock::now();
    }
    std::vector<urscript::CompileError> mine;
    {
      std::lock_guard lock(mutex_);
      for (auto it = reports_.begin(); it != reports_.end();) {
        if (it->first == id) {
          mine.push_back(it->second);
          it = reports_.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (const urscript::CompileError& e : mine) message(e.line, e.column, e.message);
    const long n = socket.receive(buf, sizeof buf, 20);
    if (n == 0 || n == -2) break;
    if (n < 0) continue;
    text.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
    // A program is complete at an "end" line in the first column (the lines already looked at
    // are not looked at again: a long program comes in many pieces).
    for (;;) {
      std::size_t pos = scanned, found = std::string::npos;
      while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) break;
        std::string line = text.substr(pos, nl - pos);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line == "end") {
          found = nl + 1;
          break;
        }
        pos = nl + 1;
      }
      if (found == std::string::npos) {
        scanned = pos;  // the start of the line not yet complete
        break;
      }
      const std::string program = text.substr(0, found);
      text.erase(0, found);
      scanned = 0;
      if (o_.local_control) {
        // An e-Series in Local control ignores programs on the script port, without a word.
        event("a program came on the script port and was ignored: the robot is in local control");
        continue;
      }
      urscript::CompileError e;
      bool ok;
      {
        std::lock_guard lock(mutex_);
        ok = start_program_locked(program, &e, id);
      }
      if (o_.log) o_.log(ok ? "script received and started" : "script refused: " + e.message);
      if (!ok) message(e.line, e.column, e.message);
    }
  }
}

// --- dashboard ------------------------------------------------------------------------------

std::string SimRobot::dashboard_reply(const std::string& cmd_in, bool& quit) {
  std::string cmd = cmd_in;
  while (!cmd.empty() && (cmd.back() == ' ' || cmd.back() == '\t')) cmd.pop_back();
  std::lock_guard lock(mutex_);
  const bool stopped_by_safety = state_.safety_mode != 1;
  if (o_.local_control) {
    // In Local control an e-Series answers only what reads its state (reference §2.2).
    static const char* reads[] = {"robotmode",         "programState",
                                  "running",           "safetystatus",
                                  "safetymode",        "is in remote control",
                                  "get robot model",   "get serial number",
                                  "version",           "quit",
                                  "close safety popup"};
    bool allowed = false;
    for (const char* r : reads) allowed = allowed || cmd == r;
    if (!allowed)
      return "Command is not allowed due to safety reasons, please switch robot to Remote "
             "Control mode and reconnect to port 29999";
  }
  if (cmd.rfind("load ", 0) == 0) {
    const std::string file = cmd.substr(5);
    std::ifstream in(o_.programs_dir / file);
    if (!in) return "File not found: " + file;
    std::stringstream ss;
    ss << in.rdbuf();
    loaded_text_ = ss.str();
    program_name_ = file;
    return "Loading program: " + file;
  }
  if (cmd == "play") {
    if (stopped_by_safety || state_.robot_mode != 7) return "Failed to execute: play";
    if (running_ && paused_) {
      paused_ = false;
      // The controller takes the arm back onto its trajectory from rest; the simulator jumps
      // to the trajectory's speed in one period, which is not checked as an acceleration.
      resumed_ = true;
      return "Starting program";
    }
    if (running_) return "Starting program";
    if (loaded_text_.empty()) return "Failed to execute: play";
    const std::string name = program_name_;
    if (!start_program_locked(loaded_text_, nullptr)) return "Failed to execute: play";
    program_name_ = name;
    return "Starting program";
  }
  if (cmd == "stop") {
    if (!running_) return "Failed to execute: stop";
    abort_run_locked();
    running_ = paused_ = false;
    events_.push_back("program stopped from the dashboard");
    return "Stopped";
  }
  if (cmd == "pause") {
    if (!running_ || paused_) return "Failed to execute: pause";
    paused_ = true;
    return "Pausing program";
  }
  if (cmd == "robotmode") return std::string("Robotmode: ") + robot_mode_name(state_.robot_mode);
  if (cmd == "programState")
    return std::string(running_ ? (paused_ ? "PAUSED " : "PLAYING ") : "STOPPED ") + program_name_;
  if (cmd == "running")
    return std::string("Program running: ") + (running_ && !paused_ ? "true" : "false");
  if (cmd == "power on") {
    if (state_.robot_mode == 3) state_.robot_mode = 5;
    return "Powering on";
  }
  if (cmd == "power off") {
    state_.robot_mode = 3;
    abort_run_locked();
    running_ = paused_ = false;
    return "Powering off";
  }
  if (cmd == "brake release") {
    if (state_.robot_mode == 3) return "Failed to execute: brake release";
    state_.robot_mode = 7;
    return "Brake releasing";
  }
  if (cmd == "unlock protective stop") {
    if (!stopped_by_safety)
      return "Cannot unlock protective stop, safety status is not protective stop";
    state_.safety_mode = state_.safety_status = 1;
    return "Protective stop releasing";
  }
  if (cmd == "close safety popup") return "closing safety popup";
  if (cmd == "safetystatus" || cmd == "safetymode")
    return std::string(cmd == "safetystatus" ? "Safetystatus: " : "Safetymode: ") +
           (stopped_by_safety ? "PROTECTIVE_STOP" : "NORMAL");
  if (cmd == "is in remote control") return o_.local_control ? "false" : "true";
  if (cmd == "get robot model") {
    std::string m = arm_.name;
    for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (m.back() == 'E') m.back() = 'e';
    return m.substr(0, m.size() - (arm_.e_series ? 1 : 0));
  }
  if (cmd == "get serial number") return "lightpaint-sim";
  if (cmd == "version")
    return arm_.e_series ? "URSoftware 5.11.1.108318" : "URSoftware 3.15.7.106331";
  if (cmd == "quit") {
    quit = true;
    return "Disconnected";
  }
  if (cmd == "shutdown") return "Shutting down";
  return "could not understand: '" + cmd + "'";
}

void SimRobot::dashboard_session(net::Socket socket) {
  if (!socket.send_all("Connected: Universal Robots Dashboard Server\n")) return;
  net::LineReader lines(socket);
  std::string line;
  while (!stop_) {
    if (!lines.read_line(line, 50)) {
      if (lines.closed()) break;
      continue;
    }
    bool quit = false;
    const std::string reply = dashboard_reply(line, quit);
    if (!socket.send_all(reply + "\n") || quit) break;
  }
}

void run_with_faults(SimRobot& sim, const SimFaults& f, Seconds duration,
                     const std::atomic<bool>& stop) {
  using Clock = std::chrono::steady_clock;
  if (!(f.stall_for_s > 0 && f.stall_for_s < 3600))
    throw InputError("--stall-for must be 0-3600 s");
  const auto t0 = Clock::now();
  bool stopped = false, closed = false, stalled = false;
  std::optional<Clock::time_point> lit_at;  // the faults' clock with after_lit
  while (!stop) {
    const auto now = Clock::now();
    const Seconds since_start = now - t0;
    if (duration.count() > 0 && since_start >= duration) break;
    if (f.after_lit && !lit_at && sim.state().output_int_register[24] == 2) lit_at = now;
    const double t = !f.after_lit ? since_start.count()
                     : lit_at     ? Seconds(now - *lit_at).count()
                                  : -1;
    if (t < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (!stopped && f.protective_stop_at_s >= 0 && t >= f.protective_stop_at_s) {
      sim.protective_stop("--protective-stop-at");
      stopped = true;
    }
    if (!stalled && f.stall_rtde_at_s >= 0 && t >= f.stall_rtde_at_s) {
      sim.stall_rtde(f.stall_for_s);
      stalled = true;
    }
    if (!closed && f.close_rtde_at_s >= 0 && t >= f.close_rtde_at_s) {
      sim.close_rtde_connections();
      closed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  sim.stop();
}

}  // namespace lightpaint
