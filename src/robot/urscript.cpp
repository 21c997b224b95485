#include "lightpaint/robot/urscript.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"
#include "lightpaint/robot/joint_spline.hpp"
#include "lightpaint/robot/urscript_program.hpp"

namespace lightpaint {

namespace {
constexpr double kDeg = std::numbers::pi / 180;

void append(std::string& out, const char* f, auto... args) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, f, args...);
  out.append(buf, static_cast<std::size_t>(std::max(0, n)));
}

std::string fmt_kg(double kg) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f kg", kg);
  return buf;
}

std::string joints_text(const Joints& q) {
  std::string s = "[";
  for (int i = 0; i < 6; ++i) append(s, i ? ",%.7f" : "%.7f", q[i]);
  return s + "]";
}

/// Waypoints along the path: greedy, each as far as the chord stays within the tolerances of
/// every station pose between.
std::vector<Waypoint> pick_waypoints(const ToolPath& path, double tol_m, double tol_rad) {
  const auto& s = path.s();
  const auto& T = path.poses();
  std::vector<Waypoint> w{{T.front(), s.front(), 0}};
  std::size_t i = 0;
  while (i + 1 < s.size()) {
    std::size_t j = i + 1;
    for (std::size_t cand = i + 2; cand < s.size(); ++cand) {
      bool ok = true;
      for (std::size_t m = i + 1; m < cand && ok; ++m) {
        const double u = (s[m] - s[i]) / (s[cand] - s[i]);
        const Pose P = interpolate(T[i], T[cand], u);
        ok = (P.translation() - T[m].translation()).norm() <= tol_m &&
             rotation_angle_between(P.linear(), T[m].linear()) <= tol_rad;
      }
      if (!ok) break;
      j = cand;
    }
    w.push_back({T[j], s[j], 0});
    i = j;
  }
  // Blend radii: under half of each neighbouring segment, so blends never overlap (which would
  // make the controller skip a move), and small enough that the blend (a curve from the entry
  // point E to the exit point X, the orientation slerped between them) stays within the
  // tolerances of the path: where the path's turn rate steps, a wide blend would cut the corner.
  for (std::size_t k = 1; k + 1 < w.size(); ++k) {
    const Vec3d a = w[k - 1].T_base_tool.translation(), b = w[k].T_base_tool.translation(),
                c = w[k + 1].T_base_tool.translation();
    const double la = (b - a).norm(), lb = (c - b).norm();
    double r = 0.4 * std::min(la, lb);
    for (; r > 1e-6; r *= 0.5) {
      const double se = w[k].s - (w[k].s - w[k - 1].s) * r / la;
      const double sx = w[k].s + (w[k + 1].s - w[k].s) * r / lb;
      const Pose E = interpolate(w[k - 1].T_base_tool, w[k].T_base_tool, 1 - r / la);
      const Pose X = interpolate(w[k].T_base_tool, w[k + 1].T_base_tool, r / lb);
      bool ok = true;
      for (int q = 1; q < 8 && ok; ++q) {
        const double u = q / 8.0;
        Pose P = interpolate(E, X, u);
        P.translation() =
            (1 - u) * (1 - u) * E.translation() + 2 * (1 - u) * u * b + u * u * X.translation();
        const Pose Q = path.at(se + u * (sx - se));
        ok = (P.translation() - Q.translation()).norm() <= 2 * tol_m &&
             rotation_angle_between(P.linear(), Q.linear()) <= 2 * tol_rad;
      }
      if (ok) break;
    }
    w[k].blend_m = std::max(r, 1e-6);
  }
  return w;
}
}  // namespace

std::string_view to_string(ScriptStrategy s) {
  switch (s) {
    case ScriptStrategy::spline:
      return "spline";
    case ScriptStrategy::stream:
      return "stream";
    case ScriptStrategy::servoj:
      return "servoj";
    default:
      return "movep";
  }
}

ScriptStrategy parse_strategy(std::string_view name) {
  if (name == "spline") return ScriptStrategy::spline;
  if (name == "stream") return ScriptStrategy::stream;
  if (name == "servoj") return ScriptStrategy::servoj;
  if (name == "movep") return ScriptStrategy::movep;
  throw InputError("unknown strategy \"" + std::string(name) +
                   "\": use spline, stream, servoj or movep");
}

Payload tool_payload(const SweepInput& in, double mount_kg, double camera_kg) {
  if (!(mount_kg >= 0 && mount_kg < 100)) throw InputError("--mount-mass-kg must be 0..100 kg");
  double tool_kg = in.mode == SweepMode::kinetic ? camera_kg : in.display.mass_kg;
  if (!(tool_kg > 0)) tool_kg = 1.0;  // a custom display of unknown mass (printed as assumed)
  const Vec3d tool = in.T_ee_tool.translation();
  Payload p;
  p.mass_kg = tool_kg + mount_kg;
  p.cog_m = (tool_kg * tool + mount_kg * 0.5 * tool) / p.mass_kg;
  return p;
}

std::string many_motion_commands_warning(const std::string& name, std::size_t n) {
  return "warning: " + name + " has " + std::to_string(n) +
         " motion commands: real UR controllers have been reported to fail on programs of more "
         "than about 1,000 (UR10) to 2,500 (UR5) motion commands, and read and compile the whole "
         "program before the first move; write the sweep with lightpaint program's default "
         "strategy (spline), whose size does not grow with the sweep";
}

std::string script_summary_text(const Script& s) {
  char buf[400];
  const int n =
      std::snprintf(buf, sizeof buf, "%zu lines, %.1f KB, %zu motion command%s (%s", s.lines,
                    static_cast<double>(s.bytes) / 1000, s.motion_commands,
                    s.motion_commands == 1 ? "" : "s", std::string(to_string(s.strategy)).c_str());
  std::string out(buf, static_cast<std::size_t>(std::max(0, n)));
  if (s.strategy == ScriptStrategy::spline)
    append(out,
           ": %zu quintic segments within %.4f mm and %.4f deg of the plan, played with "
           "speedj: no servo lag)",
           s.segments, s.fit_error_mm, s.fit_error_deg);
  else if (s.strategy == ScriptStrategy::stream)
    append(out,
           ": a control script fed %zu segments within %.4f mm and %.4f deg of the plan over a "
           "socket by robot run)",
           s.segments, s.fit_error_mm, s.fit_error_deg);
  else if (s.strategy == ScriptStrategy::servoj)
    append(out, ": the arm %.0f ms behind its targets, the lit register %d periods after them)",
           s.expected_lag_s * 1000, s.register_lag_periods);
  else
    append(out, ": constant tool speed %.3f mm/s)", s.movep_speed_m_s * 1000);
  return out;
}

double servoj_lag_s(double lookahead_s, double gain, double period_s) {
  // The simulator's servo (docs/robot.md): a first-order filter of time constant lookahead_s,
  // which the joints follow at the rate gain; behind a ramp by the sum less one period.
  return lookahead_s + 1 / gain - period_s;
}

std::string urscript_pose(const Pose& T) {
  const URPose p = ur_from_pose(T);
  std::string s;
  append(s, "p[%.7f,%.7f,%.7f,%.8f,%.8f,%.8f]", p[0], p[1], p[2], p[3], p[4], p[5]);
  return s;
}

namespace {

std::string numbers_text(const Joints& q, const char* f) {
  std::string s = "[";
  for (int i = 0; i < 6; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, f, std::abs(q[i]) < 5e-13 ? 0.0 : q[i]);
    s += (i ? "," : "") + std::string(buf);
  }
  return s + "]";
}

// The quintic's coefficients c3..c5 of each joint (joint_spline.cpp's formula) from the segment's
// start (p0, v0, a0: URScript expressions in j) to the knot (q1, v1, a1) over T, at `in`.
void append_quintic_coefficients(std::string& t, const std::string& in, const char* p0,
                                 const char* v0, const char* a0) {
  const std::string i2 = in + "  ";
  t += in + "local T2 = T * T\n" + in + "local T3 = T2 * T\n" + in + "j = 0\n" + in +
       "while j < 6:\n";
  append(t, "%slocal d = q1[j] - %s\n%slocal sv = %s\n%slocal sa = %s\n", i2.c_str(), p0,
         i2.c_str(), v0, i2.c_str(), a0);
  t += i2 + "c3[j] = (20 * d - (8 * v1[j] + 12 * sv) * T - (3 * sa - a1[j]) * T2) / (2 * T3)\n" +
       i2 + "c4[j] = (-30 * d + (14 * v1[j] + 16 * sv) * T + (3 * sa - 2 * a1[j]) * T2) / " +
       "(2 * T3 * T)\n" + i2 +
       "c5[j] = (12 * d - 6 * (v1[j] + sv) * T + (a1[j] - sa) * T2) / (2 * T3 * T2)\n";
}

// One period of a player, at `in`: the position one period ahead on the quintic (p0, v0, a0 as
// expressions in j) as the joint speed from where the controller's target is now, by speedj.
void append_speedj_step(std::string& t, const std::string& in, const char* p0, const char* v0,
                        const char* a0, double dt, double accel) {
  const std::string i2 = in + "  ";
  t += in + "local now = get_target_joint_positions()\n" + in + "local qd = [0, 0, 0, 0, 0, 0]\n" +
       in + "j = 0\n" + in + "while j < 6:\n";
  append(t, "%slocal p = %s + x * (%s + x * (%s / 2 + x * (c3[j] + x * (c4[j] + x * c5[j]))))\n",
         i2.c_str(), p0, v0, a0);
  append(t, "%sqd[j] = (p - now[j]) / %.6f\n%sj = j + 1\n%send\n", i2.c_str(), dt, i2.c_str(),
         in.c_str());
  append(t, "%sspeedj(qd, %.3f, %.6f)\n", in.c_str(), accel, dt);
}

// The spline program's segment player: from the state s = [t carried over, q0, v0, a0] to the
// knot (q1, v1, a1) over T seconds, each period the position one period ahead on the quintic
// (the same formula as joint_spline.cpp) turned into a joint speed from where the controller's
// target is now, so the arm is on the polynomial at every period and no error accumulates.
// Returns the state at the knot. Only lists, indexing and loops: URScript on CB3 and e-Series.
void append_segment_player(std::string& t, double dt, double accel) {
  append(t, "  def lp_seg(s, T, q1, v1, a1):\n");
  t += "    local c3 = [0, 0, 0, 0, 0, 0]\n    local c4 = [0, 0, 0, 0, 0, 0]\n"
       "    local c5 = [0, 0, 0, 0, 0, 0]\n    local j = 0\n";
  append_quintic_coefficients(t, "    ", "s[1 + j]", "s[7 + j]", "s[13 + j]");
  t += "      j = j + 1\n    end\n    local x = s[0]\n";
  append(t, "    while x + %.6f <= T + 0.000001:\n", dt);
  append(t, "      x = x + %.6f\n", dt);
  append_speedj_step(t, "      ", "s[1 + j]", "s[7 + j]", "s[13 + j]", dt, accel);
  t += "    end\n    local r = s\n    r[0] = x - T\n    j = 0\n    while j < 6:\n"
       "      r[1 + j] = q1[j]\n      r[7 + j] = v1[j]\n      r[13 + j] = a1[j]\n"
       "      j = j + 1\n    end\n    return r\n  end\n";
}

// The stream's control script after the approach (segment_stream.hpp): a thread fills the ring
// from the socket; the body plays its segments as lp_seg plays the spline's, each period
// checking how much path is left in the ring: under half the braking time (and two periods) it
// turns the display dark and slows the path's clock to a stop over kStreamBrakeS, so the arm
// stops on the path within its limits (the joints' speeds scale with the clock, and the extra
// acceleration is speed / kStreamBrakeS).
void append_stream_player(std::string& t, const Joints& q0, const ScriptOptions& o, double dt,
                          double accel, int dark) {
  const int K = kStreamRing;
  t += "  global lp_ring = [";
  for (int k = 0; k < K * 20; ++k) t += k ? ",0" : "0";
  t += "]\n  global lp_head = 0\n  global lp_count = 0\n  global lp_ahead = 0\n"
       "  global lp_end = False\n";
  append(t, "  thread lp_receive():\n    while not lp_end:\n      if lp_count < %d:\n", K);
  t += "        local m = socket_read_ascii_float(20, \"lp\", 0.02)\n"
       "        if m[0] == 20:\n          if m[1] <= 0:\n            lp_end = True\n"
       "          else:\n";
  append(t, "            local at = ((lp_head + lp_count) %% %d) * 20\n", K);
  t += "            local k = 0\n            while k < 20:\n"
       "              lp_ring[at + k] = m[k + 1]\n              k = k + 1\n            end\n"
       "            lp_count = lp_count + 1\n            lp_ahead = lp_ahead + m[1]\n"
       "          end\n        end\n      else:\n        sync()\n      end\n    end\n  end\n";
  append(t, "  if not socket_open(\"%s\", %u, \"lp\"):\n", o.stream_host.c_str(), o.stream_port);
  append(t, "    textmsg(\"lightpaint: cannot reach the stream at %s:%u\")\n",
         o.stream_host.c_str(), o.stream_port);
  append(t, "    write_output_integer_register(%d, %d)\n    halt\n  end\n", kSweepRegister, kIdle);
  t += "  global lp_thread = run lp_receive()\n  socket_send_line(\"ready\", \"lp\")\n"
       "  local waited = 0\n";
  append(t, "  while lp_ahead < %.3f and not lp_end and waited < 10:\n    sync()\n", kStreamBrakeS);
  append(t, "    waited = waited + %.6f\n  end\n", dt);
  t += "  if lp_count == 0:\n    textmsg(\"lightpaint: no segment came from the stream\")\n"
       "    socket_send_line(\"dry\", \"lp\")\n";
  append(t, "    write_output_integer_register(%d, %d)\n    halt\n  end\n", kSweepRegister, kIdle);
  t += "  socket_send_line(\"go\", \"lp\")\n";
  std::string q = numbers_text(q0, "%.9g");
  append(t, "  local q0 = %s\n", q.c_str());
  t += "  local v0 = [0, 0, 0, 0, 0, 0]\n  local a0 = [0, 0, 0, 0, 0, 0]\n"
       "  local c3 = [0, 0, 0, 0, 0, 0]\n  local c4 = [0, 0, 0, 0, 0, 0]\n"
       "  local c5 = [0, 0, 0, 0, 0, 0]\n  local rate = 1\n  local braking = False\n"
       "  local x = 0\n  local j = 0\n"
       "  while lp_count > 0 and not (braking and rate <= 0):\n"
       "    local at = lp_head * 20\n    local T = lp_ring[at]\n"
       "    local q1 = [0, 0, 0, 0, 0, 0]\n    local v1 = [0, 0, 0, 0, 0, 0]\n"
       "    local a1 = [0, 0, 0, 0, 0, 0]\n    j = 0\n    while j < 6:\n"
       "      q1[j] = lp_ring[at + 1 + j]\n      v1[j] = lp_ring[at + 7 + j]\n"
       "      a1[j] = lp_ring[at + 13 + j]\n      j = j + 1\n    end\n";
  append_quintic_coefficients(t, "    ", "q0[j]", "v0[j]", "a0[j]");
  t += "      j = j + 1\n    end\n    if not braking:\n";
  append(t, "      write_output_integer_register(%d, floor(lp_ring[at + 19] + 0.5))\n    end\n",
         kSweepRegister);
  append(t, "    while x + %.6f * rate <= T + 0.000001:\n", dt);
  append(t, "      if not braking and not lp_end and lp_ahead - x < %.6f:\n",
         kStreamBrakeS / 2 + 2 * dt);
  append(t, "        braking = True\n        write_output_integer_register(%d, %d)\n",
         kSweepRegister, dark);
  t += "        textmsg(\"lightpaint: the stream ran low: braking along the path\")\n      end\n"
       "      if braking:\n";
  append(t, "        rate = rate - %.6f\n", dt / kStreamBrakeS);
  t += "        if rate <= 0:\n          break\n        end\n      end\n";
  append(t, "      x = x + %.6f * rate\n", dt);
  append_speedj_step(t, "      ", "q0[j]", "v0[j]", "a0[j]", dt, accel);
  t += "    end\n";
  append(
      t,
      "    if not (braking and rate <= 0):\n      x = x - T\n      lp_head = (lp_head + 1) %% %d\n",
      K);
  t += "      lp_count = lp_count - 1\n      lp_ahead = lp_ahead - T\n"
       "      q0 = q1\n      v0 = v1\n      a0 = a1\n    end\n  end\n  stopj(2.0)\n";
  append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, kIdle);
  t += "  if braking or not lp_end:\n"
       "    textmsg(\"lightpaint: the stream ran dry: the arm stopped along the path\")\n"
       "    socket_send_line(\"dry\", \"lp\")\n  else:\n"
       "    socket_send_line(\"done\", \"lp\")\n  end\n  kill lp_thread\n"
       "  socket_close(\"lp\")\n";
}

// The sweep's joints as quintic segments (spline and stream), the fit's figures in the script's.
JointSpline fit_for_program(const Sweep& sw, const ScriptOptions& o, double max_segment_s,
                            Script& out) {
  JointSplineOptions jo;
  jo.tolerance_m = o.spline_tolerance_m;
  jo.tolerance_deg = o.spline_tolerance_deg;
  jo.max_segment_s = max_segment_s;
  JointSpline spline = fit_joint_spline(sw, jo);
  out.segments = spline.segments();
  out.fit_error_mm = spline.max_error_mm;
  out.fit_error_deg = spline.max_error_deg;
  out.spline_max_joint_speed_fraction = spline.max_joint_speed_fraction;
  out.spline_max_joint_accel_rad_s2 = spline.max_joint_accel_rad_s2;
  return spline;
}

std::size_t count_lines(const std::string& t) {
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

}  // namespace

Script write_urscript(const Sweep& sw, const ScriptOptions& o) {
  require_feasible(sw);
  if (sw.samples.empty()) throw InputError("the sweep has no motion");
  Script out;
  out.strategy = o.strategy;
  out.controller_period_s = 1 / sw.arm.controller_hz;
  std::string& t = out.text;
  const SweepFigures& f = sw.figures;
  const int moving = o.dry_run ? kDryRun : kRunUp;
  const int lit = o.dry_run ? kDryRun : kLit;
  const double period = out.controller_period_s;

  if (o.strategy == ScriptStrategy::stream && (o.stream_port == 0 || o.stream_host.empty()))
    throw InputError(
        "a stream program connects back to lightpaint: give the --stream-host and "
        "--stream-port (1-65535) the robot reaches this computer at");
  if (o.payload && !(o.payload->mass_kg >= 0 && o.payload->mass_kg <= sw.arm.payload_kg))
    throw InputError("the payload (" + fmt_kg(o.payload->mass_kg) + ") is over the " + sw.arm.name +
                     "'s rated " + fmt_kg(sw.arm.payload_kg) +
                     ": use a lighter mount (--mount-mass-kg) or a larger arm (--robot)");

  append(t, "def %s():\n", o.name.c_str());
  if (o.strategy == ScriptStrategy::stream)
    append(t, "  # lightpaint stream: segments=%s port=%u host=%s\n",
           o.stream_segments_name.c_str(), o.stream_port, o.stream_host.c_str());
  append(t, "  # lightpaint sweep for a %s, %s: lit part %.3f s at %.3f mm/s%s\n",
         sw.arm.name.c_str(), std::string(to_string(o.strategy)).c_str(), f.lit_duration_s,
         f.lit_speed_m_s * 1000, o.dry_run ? " (dry run: display dark)" : "");
  append(t, "  # output_int_register_%d: 0 idle, 1 run-up/out, 2 lit, 3 dry run\n", kSweepRegister);
  if (!o.dry_run && o.strategy != ScriptStrategy::movep) {
    // How long the run-up lasts, from register 1 to register 2 (lightpaint shoot opens the
    // shutter ahead of the light by it): the lit knot's time, and servoj's lag on top.
    std::size_t first_lit = 1;
    while (first_lit < sw.samples.size() && !sw.samples[first_lit].lit) ++first_lit;
    double run_up = sw.samples[first_lit - 1].t;
    if (o.strategy == ScriptStrategy::servoj)
      run_up +=
          std::lround(servoj_lag_s(o.servo_lookahead_s, o.servo_gain, period) / sw.sample_dt) *
          sw.sample_dt;
    append(t, "  # lightpaint timing: run_up_s=%.6f lit_s=%.6f\n", run_up, f.lit_duration_s);
  }
  append(t, "  set_tcp(%s)\n", urscript_pose(sw.T_ee_tool).c_str());
  if (o.payload) out.payload_kg = o.payload->mass_kg, out.payload_cog_m = o.payload->cog_m;
  if (o.payload)
    append(t, "  set_payload(%.4f, [%.5f, %.5f, %.5f])\n", o.payload->mass_kg, o.payload->cog_m.x(),
           o.payload->cog_m.y(), o.payload->cog_m.z());
  append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, kIdle);
  append(t, "  movej(%s, a=%.4f, v=%.4f)\n", joints_text(sw.samples.front().q).c_str(),
         o.approach_accel_rad_s2, o.approach_speed_rad_s);
  append(t, "  sleep(0.5)\n");

  if (o.strategy == ScriptStrategy::spline) {
    const JointSpline spline = fit_for_program(sw, o, JointSplineOptions{}.max_segment_s, out);
    append(t,
           "  # the planned joints as %zu quintic segments, within %.4f mm and %.4f deg of the "
           "plan,\n",
           out.segments, spline.max_error_mm, spline.max_error_deg);
    t += "  # played every period by lp_seg with a joint speed command\n";
    append_segment_player(t, period, o.spline_speedj_accel_rad_s2);
    // The state: no time carried over, the start joints, at rest.
    std::string q0 = numbers_text(sw.samples.front().q, "%.9g");
    q0 = q0.substr(1, q0.size() - 2);
    append(t, "  global lp_s = [0, %s, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n", q0.c_str());
    append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, moving);
    bool was_lit = false;
    for (std::size_t k = 1; k < spline.knots.size(); ++k) {
      const SplineKnot& a = spline.knots[k - 1];
      const SplineKnot& b = spline.knots[k];
      const bool seg_lit = sw.samples[a.sample + 1].lit;
      if (seg_lit != was_lit) {
        append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister,
               seg_lit ? lit : moving);
        was_lit = seg_lit;
      }
      append(t, "  lp_s = lp_seg(lp_s, %.6f, %s, %s, %s)\n", b.t - a.t,
             numbers_text(b.q, "%.9g").c_str(), numbers_text(b.qd, "%.7g").c_str(),
             numbers_text(b.qdd, "%.6g").c_str());
    }
    if (was_lit) append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, moving);
    append(t, "  stopj(2.0)\n");
  } else if (o.strategy == ScriptStrategy::stream) {
    const JointSpline spline = fit_for_program(sw, o, kStreamSegmentS, out);
    for (std::size_t k = 1; k < spline.knots.size(); ++k) {
      const SplineKnot& a = spline.knots[k - 1];
      const SplineKnot& b = spline.knots[k];
      StreamSegment g;
      g.T = b.t - a.t;
      g.q = b.q, g.qd = b.qd, g.qdd = b.qdd;
      g.reg = sw.samples[a.sample + 1].lit ? lit : moving;
      out.stream_segments.push_back(g);
    }
    append(t,
           "  # the sweep's %zu segments come over a socket from lightpaint (%s:%u): the "
           "control script's size does not depend on them\n",
           out.segments, o.stream_host.c_str(), o.stream_port);
    append_stream_player(t, sw.samples.front().q, o, period, o.spline_speedj_accel_rad_s2, moving);
  } else if (o.strategy == ScriptStrategy::servoj) {
    append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, moving);
    out.servo_dt = sw.sample_dt;
    // The arm runs behind servoj's targets (its lookahead filter): the lit register changes
    // that many periods after the targets enter (leave) the lit part, when the arm does.
    out.expected_lag_s = servoj_lag_s(o.servo_lookahead_s, o.servo_gain, period);
    out.register_lag_periods = static_cast<int>(std::lround(out.expected_lag_s / sw.sample_dt));
    const auto lag = static_cast<std::size_t>(out.register_lag_periods);
    const std::size_t n = sw.samples.size();
    bool was_lit = false;
    for (std::size_t k = 1; k < n; ++k) {
      const bool x_lit = k >= lag && sw.samples[k - lag].lit;
      if (x_lit != was_lit) {
        append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister,
               x_lit ? lit : moving);
        was_lit = x_lit;
      }
      append(t, "  servoj(%s, t=%.4f, lookahead_time=%.3f, gain=%.0f)\n",
             joints_text(sw.samples[k].q).c_str(), sw.sample_dt, o.servo_lookahead_s, o.servo_gain);
      ++out.motion_commands;
    }
    // Let the arm settle onto the last target before the program ends.
    append(t, "  sleep(%.3f)\n", std::ceil(5 * out.expected_lag_s * 100) / 100);
    append(t, "  stopj(2.0)\n");
  } else {
    append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, moving);
    out.waypoints = pick_waypoints(sw.path, o.movep_tolerance_m, o.movep_tolerance_deg * kDeg);
    // movep keeps the TCP's (the display centre's) speed constant. Where the path bends with
    // the content off the path, the centre travels a longer or shorter way than the path itself:
    // the tool speed is the one that covers the centre's way over the lit part in the exposure.
    double lit_way = 0;
    const auto& ps = sw.path.s();
    const auto& pT = sw.path.poses();
    for (std::size_t k = 1; k < ps.size(); ++k)
      if (ps[k - 1] >= f.lit_start_s_m - 1e-12 && ps[k] <= f.lit_end_s_m + 1e-12)
        lit_way += (pT[k].translation() - pT[k - 1].translation()).norm();
    const double v = lit_way > 0 ? lit_way / f.lit_duration_s : f.lit_speed_m_s;
    out.movep_speed_m_s = v;
    // Reach speed v within half the run-up (and stop within half the run-out; both straight).
    const double run = std::min(f.lit_start_s_m - sw.path.start(), sw.path.end() - f.lit_end_s_m);
    const double a = v * v / run;
    if (a > o.movep_max_accel_m_s2)
      throw InputError("movep would need " + std::to_string(a) +
                       " m/s² to reach the sweep's speed within the run-up: re-plan with a longer "
                       "run-up (plan --run-up), slow down (--exposure), or use --strategy servoj");
    out.movep_accel_m_s2 = a;
    for (std::size_t k = 1; k < out.waypoints.size(); ++k) {
      const Waypoint& w = out.waypoints[k];
      append(t, "  movep(%s, a=%.5f, v=%.6f, r=%.6f)\n", urscript_pose(w.T_base_tool).c_str(), a, v,
             w.blend_m);
      ++out.motion_commands;
    }
  }
  append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, kIdle);
  t += "end\n";
  out.lines = count_lines(t);
  out.bytes = t.size();
  out.motion_commands = urscript::count_motion_commands(t);
  return out;
}

}  // namespace lightpaint
