#include "lightpaint/robot/sim_robot.hpp"

#include <ucontext.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>

#if defined(__SANITIZE_ADDRESS__) || (defined(__has_feature) && __has_feature(address_sanitizer))
#include <sanitizer/common_interface_defs.h>
#endif
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

namespace {
using clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
constexpr std::size_t kHistory = 4096;
/// How the arm brakes when its program is stopped mid-move, rad/s² (a controlled stop; under
/// the simulator's acceleration limit).
constexpr double kStopDecel = 10;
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
struct MoveJ {
  Joints q{};
  double a = 1.4, v = 1.05, t = 0;
};
std::vector<Joints> movej_targets(const Joints& from, const MoveJ& mj, double dt) {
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

// A chain of movel/movep blended where r > 0 (the controller plans a blended move together with
// the next): the TCP's targets per period, and the period at which each register write between
// the moves comes due.
struct ChainMove {
  Pose target;
  double a = 1.2, v = 0.25, r = 0;
};
struct ChainWrite {
  std::size_t after = 0;  ///< moves before it
  int index = 0, value = 0;
};
struct MoveChain {
  std::vector<Pose> poses;
  std::vector<std::pair<std::size_t, ChainWrite>> writes;  ///< (period, write)
};

MoveChain plan_chain(const std::vector<ChainMove>& moves, const std::vector<ChainWrite>& writes,
                     const Pose& start, double dt) {
  MoveChain out;
  std::vector<Pose> W{start};
  for (const ChainMove& mv : moves) W.push_back(mv.target);
  PosePath path;
  path.add(W[0]);
  std::vector<double> at_waypoint(W.size(), 0);
  for (std::size_t k = 1; k < W.size(); ++k) {
    const double r = moves[k - 1].r;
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
  const Trapezoid tr(path.length(), moves.front().v, moves.front().a);
  const auto n = static_cast<std::size_t>(std::ceil(tr.T / dt - 1e-9));
  for (std::size_t k = 1; k <= n; ++k)
    out.poses.push_back(path.at(tr.s(static_cast<double>(k) * dt)));
  auto tick_at = [&](double s_at) {
    std::size_t tick = 0;
    while (tick < n && tr.s(static_cast<double>(tick) * dt) < s_at) ++tick;
    return tick;
  };
  for (const ChainWrite& w : writes)
    out.writes.emplace_back(tick_at(w.after == 0 ? 0 : at_waypoint[w.after]), w);
  return out;
}

/// The program's thread stops here when the program is interrupted (stop, a new program).
struct Aborted {};

}  // namespace

/// A running program: the interpreter on a thread of its own, in lockstep with the controller's
/// clock. Each period the clock's thread lets it run until it asks something of the arm for that
/// period (a move's next target, a sleep's period); the clock's thread waits meanwhile and holds
/// the controller's lock, so the program's thread reads and writes the controller's state alone.
/// One thread of control of the program (the main one, or one started with `run`): a coroutine
/// with a stack of its own, run on the thread that holds the controller's lock (the clock's, or
/// a dashboard's that stops the program), so no scheduler stands between the clock and the
/// program: the simulated time does not stretch on a loaded machine.
struct SimRobot::Fiber {
  std::string thread_name;  ///< empty: the program's body
  ucontext_t context{};
  std::unique_ptr<char[]> stack;
  bool done = false, abort = false;
  std::optional<urscript::CompileError> error;  ///< a runtime error: line and message
  std::size_t statements = 0;                   ///< run since the last period
  std::vector<ChainMove> chain;                 ///< movel/movep blended into the next
  std::vector<ChainWrite> chain_writes;
  SimRobot* sim = nullptr;
  SimRobot::Run* run = nullptr;
  void* asan_fake_stack = nullptr;
};

struct SimRobot::Run {
  urscript::Program program;
  std::unique_ptr<urscript::Session> session;
  std::vector<std::unique_ptr<Fiber>> fibers;  ///< [0] the program's body
  std::uint64_t start_tick = 0;                ///< after compiling
  /// The program's sockets (socket_open) by name, with what came and was not read yet.
  struct ProgramSocket {
    net::Socket socket;
    std::string pending;
    bool closed = false;
  };
  std::map<std::string, ProgramSocket> sockets;
  ucontext_t caller{};                 ///< where a fiber returns to when it gives up its period
  const void* caller_stack = nullptr;  ///< (for AddressSanitizer's fiber annotations)
  std::size_t caller_stack_size = 0;
};

namespace {
constexpr std::size_t kFiberStack = 4u << 20;  // the interpreter recurses: deep expressions, calls

#if defined(__SANITIZE_ADDRESS__)
#define LIGHTPAINT_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LIGHTPAINT_ASAN 1
#endif
#endif
}  // namespace

// Into a fiber from the caller's stack, and back (AddressSanitizer told of each switch).
void SimRobot::enter_fiber(Run& run, Fiber& f) {
#ifdef LIGHTPAINT_ASAN
  void* fake = nullptr;
  __sanitizer_start_switch_fiber(&fake, f.stack.get(), kFiberStack);
#endif
  swapcontext(&run.caller, &f.context);
#ifdef LIGHTPAINT_ASAN
  __sanitizer_finish_switch_fiber(fake, nullptr, nullptr);
#endif
}

void SimRobot::leave_fiber(Run& run, Fiber& f) {
#ifdef LIGHTPAINT_ASAN
  __sanitizer_start_switch_fiber(f.done ? nullptr : &f.asan_fake_stack, run.caller_stack,
                                 run.caller_stack_size);
#endif
  swapcontext(&f.context, &run.caller);
#ifdef LIGHTPAINT_ASAN
  __sanitizer_finish_switch_fiber(f.asan_fake_stack, &run.caller_stack, &run.caller_stack_size);
#endif
}

/// The robot functions of URScript, on the simulated arm (called on the program's thread).
class SimRobot::ProgramHost : public urscript::Host {
 public:
  ProgramHost(SimRobot& sim, Run& run, Fiber& fiber) : s_(sim), run_(run), r_(fiber) {}

  void at_line(int line) override {
    s_.state_.script_control_line = static_cast<std::uint32_t>(line);
    // A program that computes without ever giving the arm a period holds up the controller:
    // the real one stops it ("Runtime is too much behind").
    if (++r_.statements > 1'000'000)
      throw urscript::RuntimeError(line,
                                   "the program ran a million statements within one period "
                                   "without a move, sleep or sync(): the controller's runtime is "
                                   "too much behind");
  }

  urscript::Value call(std::string_view f, std::vector<urscript::Value>& a, int line) override {
    using V = urscript::Value;
    if (f == "write_output_integer_register") {
      const double n = number(a[0], f, "address", line), v = number(a[1], f, "value", line);
      if (n < 0 || n > 47 || n != std::floor(n) || v != std::floor(v))
        throw urscript::RuntimeError(
            line, "write_output_integer_register takes a register 0..47 and a whole number");
      if (!r_.chain.empty())
        r_.chain_writes.push_back({r_.chain.size(), static_cast<int>(n), static_cast<int>(v)});
      else
        s_.state_.output_int_register[static_cast<std::size_t>(n)] = static_cast<int>(v);
      return {};
    }
    if (f == "set_tcp") {
      s_.tcp_ = pose_from_ur(pose(a[0], f, line));
      return {};
    }
    if (f == "set_payload") {
      const double m = number(a[0], f, "m", line);
      if (!(m >= 0 && m <= s_.arm_.payload_kg))
        throw urscript::RuntimeError(line, "set_payload: " + std::to_string(m) +
                                               " kg is outside the " + s_.arm_.name + "'s 0.." +
                                               std::to_string(s_.arm_.payload_kg) + " kg");
      if (a[1].kind != V::Kind::none && (a[1].kind != V::Kind::list || a[1].items.size() != 3))
        throw urscript::RuntimeError(line, "set_payload: cog is a list [x, y, z] in metres");
      s_.payload_kg_ = m;
      s_.note_locked("payload " + std::to_string(m) + " kg");
      return {};
    }
    if (f == "textmsg") {
      s_.note_locked("textmsg: " + text(a[0]) + text(a[1]));
      return {};
    }
    if (f == "get_actual_joint_positions" || f == "get_target_joint_positions")
      return V::list({s_.q_.begin(), s_.q_.end()});
    if (f == "get_actual_joint_speeds") return V::list({s_.qd_.begin(), s_.qd_.end()});
    if (f == "get_actual_tcp_pose") {
      const URPose p = ur_from_pose(forward_kinematics(s_.arm_, s_.q_) * s_.tcp_);
      return V::pose({p.begin(), p.end()});
    }
    if (f == "get_steptime") return V::number(s_.dt_);
    if (f == "movel" || f == "movep") {
      ChainMove mv;
      mv.target = pose_from_ur(pose(a[0], f, line));
      mv.a = number(a[1], f, "a", line), mv.v = number(a[2], f, "v", line);
      mv.r = number(a[f == "movel" ? 4 : 3], f, "r", line);
      if (!(mv.a > 0 && mv.v > 0 && mv.r >= 0))
        throw urscript::RuntimeError(
            line, std::string(f) + ": a and v must be positive and r not negative");
      r_.chain.push_back(mv);
      if (mv.r <= 0) flush();
      return {};
    }
    if (f.rfind("socket_", 0) == 0) return socket_call(f, a, line);
    flush();  // every other function waits for the blended moves before it
    if (f == "sleep") {
      const double t = number(a[0], f, "t", line);
      if (t < 0) throw urscript::RuntimeError(line, "sleep: t must not be negative");
      for (auto n = std::llround(t / s_.dt_); n > 0; --n) period({});
      return {};
    }
    if (f == "sync") {
      period({});
      return {};
    }
    if (f == "movej") {
      MoveJ mj;
      mj.q = joints(a[0], f, line);
      mj.a = number(a[1], f, "a", line), mj.v = number(a[2], f, "v", line);
      mj.t = number(a[3], f, "t", line);
      if (!(mj.a > 0 && mj.v > 0 && mj.t >= 0))
        throw urscript::RuntimeError(line, "movej: a and v must be positive and t not negative");
      for (const Joints& q : movej_targets(s_.q_, mj, s_.dt_)) position(q);
      return {};
    }
    if (f == "servoj") {
      ArmCommand c;
      c.kind = ArmCommand::servo;
      c.q = joints(a[0], f, line);
      const double t = a[3].kind == V::Kind::none ? s_.dt_ : number(a[3], f, "t", line);
      c.lookahead_s = number(a[4], f, "lookahead_time", line);
      c.gain = number(a[5], f, "gain", line);
      if (!(t > 0) || c.lookahead_s < 0.03 || c.lookahead_s > 0.2 || c.gain < 100 || c.gain > 2000)
        throw urscript::RuntimeError(
            line, "servoj: t must be positive, lookahead_time in 0.03..0.2 and gain in 100..2000");
      for (auto n = std::max(1LL, std::llround(t / s_.dt_)); n > 0; --n) period(c);
      return {};
    }
    if (f == "speedj" || f == "stopj") {
      ArmCommand c;
      c.kind = ArmCommand::speed;
      if (f == "speedj") c.q = joints(a[0], f, line);
      c.accel = number(a[f == "speedj" ? 1 : 0], f, "a", line);
      if (!(c.accel > 0))
        throw urscript::RuntimeError(line, std::string(f) + ": a must be positive");
      if (f == "speedj" && a[2].kind != V::Kind::none) {
        const double t = number(a[2], f, "t", line);
        if (t < 0) throw urscript::RuntimeError(line, "speedj: t must not be negative");
        for (auto n = std::max(1LL, std::llround(t / s_.dt_)); n > 0; --n) period(c);
        return {};
      }
      // Without t (and stopj): returns when the joints have reached the speed.
      for (int k = 0; k < 60 * 500; ++k) {
        period(c);
        bool reached = true;
        for (int i = 0; i < 6; ++i) reached = reached && std::abs(s_.qd_[i] - c.q[i]) < 1e-9;
        if (reached) break;
      }
      return {};
    }
    throw urscript::RuntimeError(line, "the simulator has no " + std::string(f));
  }

  double start_thread(std::string_view name, int) override {
    return static_cast<double>(s_.start_fiber_locked(run_, std::string(name)));
  }
  void join_thread(double h, int line) override {
    Fiber& f = fiber(h, line);
    while (!f.done) period({});
  }
  void kill_thread(double h, int line) override {
    Fiber& f = fiber(h, line);
    if (&f == &r_) throw urscript::RuntimeError(line, "a thread cannot kill itself");
    // It unwinds the next time the clock gives it its period (it waits for one now).
    f.abort = true;
  }

  /// Plays the blended moves that are waiting for their successor (at the program's end too).
  void flush() {
    if (r_.chain.empty()) return;
    const std::vector<ChainMove> moves = std::move(r_.chain);
    const std::vector<ChainWrite> writes = std::move(r_.chain_writes);
    r_.chain.clear(), r_.chain_writes.clear();
    const MoveChain c =
        plan_chain(moves, writes, forward_kinematics(s_.arm_, s_.q_) * s_.tcp_, s_.dt_);
    for (std::size_t k = 0; k <= c.poses.size(); ++k) {
      for (const auto& [tick, w] : c.writes)
        if (tick == k) s_.state_.output_int_register[static_cast<std::size_t>(w.index)] = w.value;
      if (k == c.poses.size()) break;
      Joints q;
      const Pose T_ee = c.poses[k] * s_.tcp_.inverse();
      if (!nearest_inverse(s_.arm_, T_ee, s_.q_, q)) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the pose p[%.4f,%.4f,%.4f,...] is out of reach",
                      T_ee.translation().x(), T_ee.translation().y(), T_ee.translation().z());
        s_.fault_pending_ = buf;
        throw Aborted{};
      }
      position(q);
    }
  }

 private:
  Fiber& fiber(double h, int line) {
    if (h != std::floor(h) || h < 0 || h >= static_cast<double>(run_.fibers.size()))
      throw urscript::RuntimeError(line, "no thread with that handle");
    return *run_.fibers[static_cast<std::size_t>(h)];
  }

  // The socket functions: a TCP client of the program's (UR's socket_open ...), read without
  // holding up the controller: a read that finds nothing waits a period at a time.
  urscript::Value socket_call(std::string_view f, std::vector<urscript::Value>& a, int line) {
    using V = urscript::Value;
    const std::string name = f == "socket_open" ? text(a[2]) : text(a[f == "socket_close" ? 0 : 1]);
    if (f == "socket_open") {
      const double port = number(a[1], f, "port", line);
      if (a[0].kind != V::Kind::string || port < 1 || port > 65535 || port != std::floor(port))
        throw urscript::RuntimeError(line, "socket_open takes an address, a port and a name");
      run_.sockets.erase(name);
      try {
        Run::ProgramSocket ps;
        ps.socket = net::connect_tcp(a[0].s, static_cast<std::uint16_t>(port), 200);
        run_.sockets[name] = std::move(ps);
        s_.note_locked("socket_open " + a[0].s + ":" + std::to_string(static_cast<int>(port)) +
                       " (" + name + ")");
        return V::boolean(true);
      } catch (const std::exception& e) {
        s_.note_locked(std::string("socket_open failed: ") + e.what());
        return V::boolean(false);
      }
    }
    const auto it = run_.sockets.find(name);
    if (f == "socket_close") {
      if (it != run_.sockets.end()) run_.sockets.erase(it);
      return {};
    }
    if (it == run_.sockets.end())
      throw urscript::RuntimeError(line, std::string(f) + ": no socket named " + name + " is open");
    Run::ProgramSocket& ps = it->second;
    if (f == "socket_send_line" || f == "socket_send_string") {
      const std::string out = text(a[0]) + (f == "socket_send_line" ? "\n" : "");
      if (!ps.closed && !ps.socket.send_all(out)) ps.closed = true;
      return {};
    }
    // socket_read_ascii_float(n, name, timeout): "(f1, ..., fn)"; [n, f1..fn], or [0] when
    // nothing complete came within the timeout (or the connection is closed).
    const double n = number(a[0], f, "number", line), timeout = number(a[2], f, "timeout", line);
    if (n < 1 || n > 30 || n != std::floor(n))
      throw urscript::RuntimeError(line, "socket_read_ascii_float reads 1..30 numbers");
    const auto periods = timeout <= 0 ? -1L : std::max(1L, std::lround(timeout / s_.dt_));
    for (long waited = 0;; ++waited) {
      std::uint8_t buf[4096];
      for (long got; !ps.closed && (got = ps.socket.receive(buf, sizeof buf, 0)) != -1;) {
        if (got <= 0) {
          ps.closed = true;
          break;
        }
        ps.pending.append(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(got));
      }
      const std::size_t open = ps.pending.find('('), close = ps.pending.find(')', open);
      if (open != std::string::npos && close != std::string::npos) {
        std::string body = ps.pending.substr(open + 1, close - open - 1);
        ps.pending.erase(0, close + 1);
        std::vector<double> values;
        for (std::size_t at = 0; at <= body.size();) {
          const std::size_t comma = std::min(body.find(',', at), body.size());
          try {
            values.push_back(std::stod(body.substr(at, comma - at)));
          } catch (...) {
            values.clear();
            break;
          }
          at = comma + 1;
        }
        if (values.size() != static_cast<std::size_t>(n)) return V::list({0});
        values.insert(values.begin(), n);
        return V::list(values);
      }
      if (ps.closed || (periods >= 0 && waited >= periods)) return V::list({0});
      period({});
    }
  }

  void position(const Joints& q) {
    ArmCommand c;
    c.kind = ArmCommand::position;
    c.q = q;
    period(c);
  }
  /// Gives the arm one period with this command, then waits for the next period.
  void period(const ArmCommand& c) {
    if (c.kind != ArmCommand::none) {
      if (s_.cmd_.kind != ArmCommand::none)
        throw urscript::RuntimeError(static_cast<int>(s_.state_.script_control_line),
                                     "two threads move the arm in the same period");
      s_.cmd_ = c;
    }
    s_.leave_fiber(run_, r_);
    r_.statements = 0;
    if (r_.abort) throw Aborted{};
  }
  static double number(const urscript::Value& v, std::string_view f, const char* what, int line) {
    if (v.kind != urscript::Value::Kind::number)
      throw urscript::RuntimeError(line, std::string(f) + ": " + what + " must be a number");
    return v.x;
  }
  static std::string text(const urscript::Value& v) {
    if (v.kind == urscript::Value::Kind::string) return v.s;
    if (v.kind == urscript::Value::Kind::number) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%g", v.x);
      return buf;
    }
    return v.kind == urscript::Value::Kind::boolean ? (v.x ? "True" : "False") : "[...]";
  }
  static std::array<double, 6> six(const urscript::Value& v, urscript::Value::Kind kind,
                                   std::string_view f, int line) {
    std::array<double, 6> out{};
    bool ok = v.kind == kind && v.items.size() == 6;
    for (std::size_t i = 0; ok && i < 6; ++i) {
      ok = v.items[i].kind == urscript::Value::Kind::number && std::isfinite(v.items[i].x);
      if (ok) out[i] = v.items[i].x;
    }
    if (!ok)
      throw urscript::RuntimeError(
          line, std::string(f) + ": the first argument must be " +
                    (kind == urscript::Value::Kind::pose ? "a pose p[x,y,z,rx,ry,rz]"
                                                         : "a list of 6 joint numbers"));
    return out;
  }
  static Joints joints(const urscript::Value& v, std::string_view f, int line) {
    return six(v, urscript::Value::Kind::list, f, line);
  }
  static URPose pose(const urscript::Value& v, std::string_view f, int line) {
    return six(v, urscript::Value::Kind::pose, f, line);
  }

  SimRobot& s_;
  Run& run_;
  Fiber& r_;
};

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

void SimRobot::program_thread(Run& run, Fiber& fiber) {
#ifdef LIGHTPAINT_ASAN
  __sanitizer_finish_switch_fiber(nullptr, &run.caller_stack, &run.caller_stack_size);
#endif
  ProgramHost host(*this, run, fiber);
  try {
    if (!fiber.abort) {
      if (fiber.thread_name.empty())
        run.session->run_main(host);
      else
        run.session->run_thread(fiber.thread_name, host);
      host.flush();
    }
  } catch (const Aborted&) {
  } catch (const urscript::RuntimeError& e) {
    fiber.error = urscript::CompileError{e.line, 0, e.what()};
  } catch (const std::exception& e) {
    fiber.error = urscript::CompileError{static_cast<int>(state_.script_control_line), 0, e.what()};
  }
  fiber.done = true;
  leave_fiber(run, fiber);  // for good: a finished fiber is never entered again
}

void SimRobot::fiber_entry(unsigned lo, unsigned hi) {
  auto* f = reinterpret_cast<Fiber*>((static_cast<std::uintptr_t>(hi) << 32) | lo);
  f->sim->program_thread(*f->run, *f);
}

std::size_t SimRobot::start_fiber_locked(Run& run, const std::string& thread_name) {
  auto f = std::make_unique<Fiber>();
  f->thread_name = thread_name;
  f->sim = this;
  f->run = &run;
  f->stack.reset(new char[kFiberStack]);
  getcontext(&f->context);
  f->context.uc_stack.ss_sp = f->stack.get();
  f->context.uc_stack.ss_size = kFiberStack;
  f->context.uc_link = nullptr;
  const auto ptr = reinterpret_cast<std::uintptr_t>(f.get());
  makecontext(&f->context, reinterpret_cast<void (*)()>(fiber_entry), 2,
              static_cast<unsigned>(ptr & 0xffffffffu), static_cast<unsigned>(ptr >> 32));
  run.fibers.push_back(std::move(f));
  return run.fibers.size() - 1;
}

// Gives a fiber its period: it runs until it asks something of the arm, or ends.
void SimRobot::resume_fiber_locked(Run& run, Fiber& f) {
  if (f.done) return;
  enter_fiber(run, f);
}

void SimRobot::abort_run_locked() {
  if (!run_) return;
  // Each fiber that is still going waits for a period: given one with abort set, it unwinds.
  for (std::size_t i = 0; i < run_->fibers.size(); ++i) {
    Fiber& f = *run_->fibers[i];
    f.abort = true;
    resume_fiber_locked(*run_, f);
  }
  run_.reset();
  // A program stopped mid-move: the arm brakes to rest (a controlled stop, in joint space).
  mode_ = ArmCommand::speed;
  stop_accel_ = kStopDecel;
}

void SimRobot::finish_run_locked() {
  std::optional<urscript::CompileError> error;
  for (auto& f : run_->fibers)
    if (f->done && f->error && !error) error = f->error;
  // The program's end ends its threads (as on the controller).
  for (std::size_t i = 0; i < run_->fibers.size(); ++i) {
    Fiber& f = *run_->fibers[i];
    f.abort = true;
    resume_fiber_locked(*run_, f);
  }
  if (error) {
    note_locked("runtime error, line " + std::to_string(error->line) + ": " + error->message);
    if (script_session_) reports_.emplace_back(script_session_, *error);
  } else if (fault_pending_.empty()) {
    note_locked("program " + program_name_ + " finished");
  }
  run_.reset();
  running_ = paused_ = false;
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
