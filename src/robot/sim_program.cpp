#include <algorithm>
#include <cmath>
#include <cstdio>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/common_interface_defs.h>
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#include <sanitizer/common_interface_defs.h>
#endif
#endif

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"
#include "sim_program.hpp"

// The simulated controller's programs (docs/robot.md): the robot functions of URScript on the
// simulated arm, the moves they plan (movej's trapezoid, movel/movep chains with blends), and the
// program's threads as coroutines on the controller's own thread.
namespace lightpaint {

namespace {
using sim::ChainMove;
using sim::ChainWrite;

/// How the arm brakes when its program is stopped mid-move, rad/s² (a controlled stop; under
/// the simulator's acceleration limit).
constexpr double kStopDecel = 10;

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

}  // namespace lightpaint
