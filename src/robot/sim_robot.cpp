#include "lightpaint/robot/sim_robot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"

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

/// Fraction of a trapezoidal (or triangular) profile covered at time t, for a move of length L
/// at speed v and acceleration a; T is its duration.
struct Trapezoid {
  double L = 0, v = 1, a = 1, ta = 0, T = 0;
  Trapezoid(double length, double speed, double accel) : L(length), v(speed), a(accel) {
    if (L <= 0) return;
    if (L < v * v / a) {  // never reaches v
      ta = std::sqrt(L / a);
      v = a * ta;
      T = 2 * ta;
    } else {
      ta = v / a;
      T = L / v + ta;
    }
  }
  double s(double t) const {
    if (L <= 0 || t >= T) return L;
    if (t <= 0) return 0;
    if (t < ta) return 0.5 * a * t * t;
    if (t <= T - ta) return 0.5 * a * ta * ta + v * (t - ta);
    const double u = T - t;
    return L - 0.5 * a * u * u;
  }
};

/// A piecewise-linear (positions) and piecewise-slerp (rotations) path by arc length.
struct PosePath {
  std::vector<double> s;
  std::vector<Pose> T;
  void add(const Pose& P) {
    if (T.empty()) {
      s.push_back(0);
    } else {
      // Tool speed is the speed of the TCP's position (movep: "constant tool speed"); only a
      // turn in place is timed by its angle (as 0.05 m per radian).
      const double d = (P.translation() - T.back().translation()).norm();
      const double ang = rotation_angle_between(T.back().linear(), P.linear());
      s.push_back(s.back() + (d > 1e-7 ? d : 0.05 * ang));
    }
    T.push_back(P);
  }
  double length() const { return s.empty() ? 0 : s.back(); }
  Pose at(double x) const {
    if (x <= 0) return T.front();
    if (x >= s.back()) return T.back();
    const auto it = std::upper_bound(s.begin(), s.end(), x);
    const std::size_t i = static_cast<std::size_t>(it - s.begin()) - 1;
    const double len = s[i + 1] - s[i];
    return interpolate(T[i], T[i + 1], len > 0 ? (x - s[i]) / len : 1);
  }
};
// A movej's joint targets per period: a trapezoid in the largest joint's travel, stretched to
// the given time when there is one.
std::vector<Joints> movej_targets(const Joints& from, const urscript::MoveJ& mj, double dt) {
  double L = 0;
  for (int i = 0; i < 6; ++i) L = std::max(L, std::abs(mj.q[i] - from[i]));
  double T = 0;
  Trapezoid tr(L, mj.v, mj.a);
  T = mj.t > 0 ? std::max(mj.t, tr.T) : tr.T;
  const double stretch = T > 0 && tr.T > 0 ? tr.T / T : 1;
  const auto n = static_cast<std::size_t>(std::ceil(T / dt - 1e-9));
  std::vector<Joints> out;
  for (std::size_t k = 1; k <= n; ++k) {
    const double u = L > 0 ? tr.s(static_cast<double>(k) * dt * stretch) / L : 1;
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = from[i] + (mj.q[i] - from[i]) * u;
    out.push_back(q);
  }
  return out;
}

// A chain of movel/movep from statement `pc` (with the register writes between them), blended
// where r > 0: the TCP's targets per period, when each write and each move's line is reached,
// and the statement after the chain.
struct MoveChain {
  std::vector<Pose> poses;
  std::vector<std::pair<std::size_t, urscript::WriteRegister>> writes;
  std::vector<std::pair<std::size_t, int>> lines;
  std::size_t end_pc = 0;
};

MoveChain movel_chain(const urscript::Program& program, std::size_t pc, const Pose& start,
                      double dt) {
  std::vector<const urscript::MoveL*> moves;
  MoveChain out;
  std::vector<std::pair<std::size_t, urscript::WriteRegister>> writes;  // (after move k)
  std::size_t j = pc;
  for (; j < program.statements.size(); ++j) {
    const auto& c = program.statements[j].command;
    if (auto* mv = std::get_if<urscript::MoveL>(&c)) {
      moves.push_back(mv);
      if (mv->r <= 0) {
        ++j;
        break;  // a stop point ends the chain
      }
    } else if (auto* wr = std::get_if<urscript::WriteRegister>(&c)) {
      writes.emplace_back(moves.size(), *wr);
    } else {
      break;
    }
  }
  std::vector<Pose> W{start};
  for (const auto* mv : moves) W.push_back(pose_from_ur(mv->pose));
  PosePath path;
  path.add(W[0]);
  std::vector<double> at_waypoint(W.size(), 0);
  for (std::size_t k = 1; k < W.size(); ++k) {
    const double r = moves[k - 1]->r;
    const bool blend = k + 1 < W.size() && r > 0;
    if (!blend) {
      path.add(W[k]);
      at_waypoint[k] = path.length();
      continue;
    }
    const Vec3d a = W[k - 1].translation(), b = W[k].translation(), c = W[k + 1].translation();
    const double la = (b - a).norm(), lb = (c - b).norm();
    const double rr = std::min({r, 0.5 * la, 0.5 * lb});
    if (rr <= 1e-9) {
      path.add(W[k]);
      at_waypoint[k] = path.length();
      continue;
    }
    const Pose E = interpolate(W[k - 1], W[k], 1 - rr / la);
    const Pose X = interpolate(W[k], W[k + 1], rr / lb);
    path.add(E);
    at_waypoint[k] = path.length();
    for (int q = 1; q <= 8; ++q) {  // quadratic Bezier E -> (b) -> X, rotation slerped
      const double u = q / 8.0;
      Pose P = interpolate(E, X, u);
      P.translation() =
          (1 - u) * (1 - u) * E.translation() + 2 * (1 - u) * u * b + u * u * X.translation();
      path.add(P);
    }
  }
  const Trapezoid tr(path.length(), moves.front()->v, moves.front()->a);
  const auto n = static_cast<std::size_t>(std::ceil(tr.T / dt - 1e-9));
  for (std::size_t k = 1; k <= n; ++k)
    out.poses.push_back(path.at(tr.s(static_cast<double>(k) * dt)));
  auto tick_at = [&](double s_at) {
    std::size_t tick = 0;
    while (tick < n && tr.s(static_cast<double>(tick) * dt) < s_at) ++tick;
    return tick;
  };
  for (const auto& [after, wr] : writes)
    out.writes.emplace_back(tick_at(after == 0 ? 0 : at_waypoint[after]), wr);
  for (std::size_t k = 0; k < moves.size(); ++k) out.lines.emplace_back(tick_at(at_waypoint[k]), 0);
  out.end_pc = j;
  return out;
}

}  // namespace

/// What the arm does for a while: a precomputed target for every controller period (joints, or
/// tool poses solved by IK as they come), and register writes at given periods.
struct SimRobot::Motion {
  std::vector<Joints> joints;  ///< joint targets per period (movej, servoj, sleep)
  std::vector<Pose> poses;     ///< TCP targets per period (movel/movep chains)
  std::vector<std::pair<std::size_t, urscript::WriteRegister>> writes;  ///< (period, write)
  std::vector<std::pair<std::size_t, int>> lines;                       ///< (period, script line)
  std::size_t next = 0;
  std::size_t end_pc = 0;
  std::size_t size() const { return std::max(joints.size(), poses.size()); }
};

SimRobot::SimRobot(SimRobotOptions options)
    : o_(std::move(options)), arm_(ur_arm(o_.arm)), dt_(1 / arm_.controller_hz), rng_(o_.seed) {
  if (!(o_.jitter_ms >= 0 && o_.jitter_ms <= 1000))
    throw InputError("--jitter-ms must be between 0 and 1000");
  if (!(o_.drop_rate >= 0 && o_.drop_rate < 1)) throw InputError("--drop-rate must be in [0, 1)");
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

bool SimRobot::begin_statement_locked() {
  // Runs non-motion statements; when a motion starts, sets motion_ and returns true.
  for (int guard = 0; guard < 100000 && pc_ < program_.statements.size(); ++guard) {
    const urscript::Statement& st = program_.statements[pc_];
    state_.script_control_line = static_cast<std::uint32_t>(st.line);
    auto m = std::make_shared<Motion>();
    if (auto* x = std::get_if<urscript::SetTcp>(&st.command)) {
      tcp_ = pose_from_ur(x->pose);
    } else if (auto* w = std::get_if<urscript::WriteRegister>(&st.command)) {
      state_.output_int_register[static_cast<std::size_t>(w->index)] = w->value;
    } else if (auto* t = std::get_if<urscript::TextMsg>(&st.command)) {
      events_.push_back("textmsg: " + t->text);
    } else if (std::get_if<urscript::StopJ>(&st.command)) {
      // At rest at the end of every precomputed motion: nothing to decelerate.
    } else if (auto* sl = std::get_if<urscript::Sleep>(&st.command)) {
      const auto n = static_cast<std::size_t>(std::llround(sl->t / dt_));
      m->joints.assign(n, q_);
    } else if (auto* sj = std::get_if<urscript::ServoJ>(&st.command)) {
      const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(sj->t / dt_)));
      for (std::size_t k = 1; k <= n; ++k) {
        Joints q;
        for (int i = 0; i < 6; ++i)
          q[i] = q_[i] + (sj->q[i] - q_[i]) * static_cast<double>(k) / static_cast<double>(n);
        m->joints.push_back(q);
      }
    } else if (auto* mj = std::get_if<urscript::MoveJ>(&st.command)) {
      m->joints = movej_targets(q_, *mj, dt_);
    } else if (std::get_if<urscript::MoveL>(&st.command)) {
      MoveChain chain = movel_chain(program_, pc_, forward_kinematics(arm_, q_) * tcp_, dt_);
      m->poses = std::move(chain.poses);
      m->writes = std::move(chain.writes);
      m->lines = std::move(chain.lines);
      m->end_pc = chain.end_pc;
      motion_ = m;
      return true;
    }
    ++pc_;
    if (m->size() > 0) {
      m->end_pc = pc_;
      motion_ = m;
      return true;
    }
  }
  return false;
}

void SimRobot::fault_locked(const std::string& why) {
  running_ = false;
  paused_ = false;
  motion_.reset();
  state_.safety_mode = state_.safety_status = 3;  // PROTECTIVE_STOP
  events_.push_back("protective stop: " + why);
  if (o_.log) o_.log("protective stop: " + why);
}

void SimRobot::step() {
  q_prev_ = q_;
  if (!running_ || paused_ || state_.safety_mode != 1) return;
  if (!motion_ && !begin_statement_locked()) {
    running_ = false;
    events_.push_back("program " + program_name_ + " finished");
    return;
  }
  Motion& m = *motion_;
  for (const auto& [tick, wr] : m.writes)
    if (tick == m.next) state_.output_int_register[static_cast<std::size_t>(wr.index)] = wr.value;
  Joints q;
  if (!m.joints.empty()) {
    q = m.joints[m.next];
  } else {
    const Pose T_ee = m.poses[m.next] * tcp_.inverse();
    if (!nearest_inverse(arm_, T_ee, q_, q)) {
      fault_locked("the pose " + std::string("p[") + std::to_string(T_ee.translation().x()) + "," +
                   std::to_string(T_ee.translation().y()) + "," +
                   std::to_string(T_ee.translation().z()) + ",...] is out of reach");
      return;
    }
  }
  for (int i = 0; i < 6; ++i) {
    const double speed = std::abs(q[i] - q_[i]) / dt_;
    if (speed > arm_.max_speed[i] * 1.001 || std::abs(q[i]) > arm_.position_limit[i]) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "joint %d %s (%.1f deg/s, %.1f deg) at script line %u", i + 1,
                    std::abs(q[i]) > arm_.position_limit[i] ? "position limit" : "speed limit",
                    speed * 180 / kPi, q[i] * 180 / kPi, state_.script_control_line);
      fault_locked(buf);
      return;
    }
  }
  q_ = q;
  if (++m.next >= m.size()) {
    for (const auto& [tick, wr] : m.writes)
      if (tick >= m.size())
        state_.output_int_register[static_cast<std::size_t>(wr.index)] = wr.value;
    pc_ = m.end_pc;
    motion_.reset();
  }
}

bool SimRobot::start_program_locked(const std::string& text, urscript::CompileError* error) {
  urscript::Program p;
  urscript::CompileError e;
  if (!urscript::parse_program(text, p, e)) {
    if (error) *error = e;
    events_.push_back("compile error, line " + std::to_string(e.line) + ": " + e.message);
    return false;
  }
  if (state_.robot_mode != 7 || state_.safety_mode != 1) {
    e = {1, 1,
         state_.safety_mode != 1
             ? "the robot is in a protective stop: unlock it (dashboard: unlock protective stop)"
             : std::string("the robot is not ready (") + robot_mode_name(state_.robot_mode) +
                   "): power on and release the brakes (dashboard: power on, brake release)"};
    if (error) *error = e;
    events_.push_back("program refused: " + e.message);
    return false;
  }
  program_ = std::move(p);
  program_name_ = program_.name;
  pc_ = 0;
  running_ = true;
  paused_ = false;
  motion_.reset();
  events_.push_back("program " + program_name_ + " started (" +
                    std::to_string(program_.statements.size()) + " statements)");
  return true;
}

bool SimRobot::run_program(const std::string& text, urscript::CompileError* error) {
  std::lock_guard lock(mutex_);
  return start_program_locked(text, error);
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
  std::string text;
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
    const long n = socket.receive(buf, sizeof buf, 20);
    if (n == 0 || n == -2) break;
    if (n < 0) continue;
    text.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n));
    // A program is complete at an "end" line in the first column.
    for (;;) {
      std::size_t pos = 0, found = std::string::npos;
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
      if (found == std::string::npos) break;
      const std::string program = text.substr(0, found);
      text.erase(0, found);
      urscript::CompileError e;
      bool ok;
      {
        std::lock_guard lock(mutex_);
        ok = start_program_locked(program, &e);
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
    running_ = paused_ = false;
    motion_.reset();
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
    running_ = paused_ = false;
    motion_.reset();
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
  if (cmd == "is in remote control") return "true";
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
