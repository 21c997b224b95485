#include "lightpaint/robot/urscript.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

namespace {
constexpr double kDeg = std::numbers::pi / 180;

void append(std::string& out, const char* f, auto... args) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof buf, f, args...);
  out.append(buf, static_cast<std::size_t>(std::max(0, n)));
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
  return s == ScriptStrategy::servoj ? "servoj" : "movep";
}

ScriptStrategy parse_strategy(std::string_view name) {
  if (name == "servoj") return ScriptStrategy::servoj;
  if (name == "movep") return ScriptStrategy::movep;
  throw InputError("unknown strategy \"" + std::string(name) + "\": use servoj or movep");
}

std::string urscript_pose(const Pose& T) {
  const URPose p = ur_from_pose(T);
  std::string s;
  append(s, "p[%.7f,%.7f,%.7f,%.8f,%.8f,%.8f]", p[0], p[1], p[2], p[3], p[4], p[5]);
  return s;
}

Script write_urscript(const Sweep& sw, const ScriptOptions& o) {
  require_feasible(sw);
  if (sw.samples.empty()) throw InputError("the sweep has no motion");
  Script out;
  out.strategy = o.strategy;
  std::string& t = out.text;
  const SweepFigures& f = sw.figures;
  const int moving = o.dry_run ? kDryRun : kRunUp;
  const int lit = o.dry_run ? kDryRun : kLit;

  append(t, "def %s():\n", o.name.c_str());
  append(t, "  # lightpaint sweep for a %s, %s: lit part %.3f s at %.3f mm/s%s\n",
         sw.arm.name.c_str(), std::string(to_string(o.strategy)).c_str(), f.lit_duration_s,
         f.lit_speed_m_s * 1000, o.dry_run ? " (dry run: display dark)" : "");
  append(t, "  # output_int_register_%d: 0 idle, 1 run-up/out, 2 lit, 3 dry run\n", kSweepRegister);
  append(t, "  set_tcp(%s)\n", urscript_pose(sw.T_ee_tool).c_str());
  append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, kIdle);
  append(t, "  movej(%s, a=%.4f, v=%.4f)\n", joints_text(sw.samples.front().q).c_str(),
         o.approach_accel_rad_s2, o.approach_speed_rad_s);
  append(t, "  sleep(0.5)\n");
  append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister, moving);

  if (o.strategy == ScriptStrategy::servoj) {
    out.servo_dt = sw.sample_dt;
    bool was_lit = false;
    for (std::size_t k = 1; k < sw.samples.size(); ++k) {
      const SweepSample& x = sw.samples[k];
      if (x.lit != was_lit) {
        append(t, "  write_output_integer_register(%d, %d)\n", kSweepRegister,
               x.lit ? lit : moving);
        was_lit = x.lit;
      }
      append(t, "  servoj(%s, t=%.4f, lookahead_time=%.3f, gain=%.0f)\n", joints_text(x.q).c_str(),
             sw.sample_dt, o.servo_lookahead_s, o.servo_gain);
      ++out.motion_commands;
    }
    append(t, "  stopj(2.0)\n");
  } else {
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
  return out;
}

}  // namespace lightpaint
