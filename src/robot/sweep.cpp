#include "lightpaint/robot/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}
std::string mm(double m) {
  return fmt("%.1f mm", m * 1000);
}

/// Arc length at time t of the motion: a cosine speed ramp from rest over the run-up (length La,
/// duration Ta = 2 La / v), constant speed v over the lit part, the mirror ramp to rest.
struct Timing {
  double s0 = 0, La = 0, Ll = 0, Lc = 0, v = 0;
  double Ta() const { return 2 * La / v; }
  double Tl() const { return Ll / v; }
  double Tc() const { return 2 * Lc / v; }
  double total() const { return Ta() + Tl() + Tc(); }
  double s(double t) const {
    const double ta = Ta(), tl = Tl(), tc = Tc();
    if (t <= 0) return s0;
    if (t < ta) return s0 + v * (t / 2 - ta / (2 * kPi) * std::sin(kPi * t / ta));
    if (t <= ta + tl) return s0 + La + v * (t - ta);
    const double u = std::min(t - ta - tl, tc);
    // Mirror of the run-up: speed v (1 + cos(pi u / tc)) / 2.
    return s0 + La + Ll + v * (u / 2 + tc / (2 * kPi) * std::sin(kPi * u / tc));
  }
};

/// Whether the elbow is above the line from the shoulder to wrist 1 (in the arm's plane).
bool elbow_up(const URArm& arm, const Joints& q) {
  const auto L = link_frames(arm, q);
  const Vec3d s = L[kUpperArm].translation(), e = L[kForearm].translation(),
              w = L[kWrist1].translation();
  const Vec3d n = w - s, v = e - s;
  const Vec3d perp = v - n * (v.dot(n) / std::max(n.squaredNorm(), 1e-30));
  return perp.z() > 0;
}

double joint_step_limit(const URArm& arm, int i, double dt) {
  // Twice what the joint's rated speed allows in a period.
  return 2 * arm.max_speed[i] * dt;
}
}  // namespace

ToolPath::ToolPath(std::vector<double> s, std::vector<Pose> T)
    : s_(std::move(s)), T_(std::move(T)) {
  if (s_.size() < 2 || s_.size() != T_.size())
    throw InputError("a tool path needs at least two poses, one per arc length");
  for (std::size_t i = 1; i < s_.size(); ++i)
    if (!(s_[i] > s_[i - 1])) throw InputError("the path's arc lengths must increase");
}

Pose ToolPath::at(double s) const {
  if (s <= s_.front()) return T_.front();
  if (s >= s_.back()) return T_.back();
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - s_.begin()) - 1;
  // Cubic Hermite (Catmull-Rom with the arc-length spacing) through the stations, for the
  // position and for the rotation as a rotation vector relative to station i: smooth in speed
  // and turn rate across stations, so the arm's joints see no kinks (a piecewise-linear path
  // would jerk the wrist at every station).
  const std::size_t n = s_.size();
  const std::size_t a = i == 0 ? 0 : i - 1, d = std::min(n - 1, i + 2), b = i, c = i + 1;
  const double h = s_[c] - s_[b];
  const double u = (s - s_[b]) / h;
  const Mat3d Rb_t = T_[b].linear().transpose();
  auto rel = [&](std::size_t k) { return vector_from_rotation(Rb_t * T_[k].linear()); };
  const Vec3d rb = Vec3d::Zero(), rc = rel(c), ra = rel(a), rd = rel(d);
  const Vec3d pb = T_[b].translation(), pc = T_[c].translation();
  auto tangent = [&](const Vec3d& prev, const Vec3d& next, double sp, double sn) {
    return sn > sp ? Vec3d((next - prev) / (sn - sp)) : Vec3d::Zero();
  };
  const Vec3d mpb = tangent(T_[a].translation(), pc, s_[a], s_[c]) * h;
  const Vec3d mpc = tangent(pb, T_[d].translation(), s_[b], s_[d]) * h;
  const Vec3d mrb = tangent(ra, rc, s_[a], s_[c]) * h;
  const Vec3d mrc = tangent(rb, rd, s_[b], s_[d]) * h;
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
               h11 = u3 - u2;
  Pose P = Pose::Identity();
  P.translation() = h00 * pb + h10 * mpb + h01 * pc + h11 * mpc;
  P.linear() = T_[b].linear() * rotation_from_vector(h00 * rb + h10 * mrb + h01 * rc + h11 * mrc);
  return P;
}

double ToolPath::nearest_s(const Vec3d& p, double hint) const {
  // Search the segments around the hint, widening until the distance stops improving.
  const auto it = std::upper_bound(s_.begin(), s_.end(), hint);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(s_.size());
  const std::ptrdiff_t c = std::clamp<std::ptrdiff_t>(it - s_.begin() - 1, 0, n - 2);
  double best_d = std::numeric_limits<double>::infinity(), best_s = hint;
  auto try_segment = [&](std::ptrdiff_t i) {
    const Vec3d a = T_[static_cast<std::size_t>(i)].translation();
    const Vec3d b = T_[static_cast<std::size_t>(i + 1)].translation();
    const Vec3d ab = b - a;
    const double u = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-30), 0.0, 1.0);
    const double d = (a + u * ab - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      const auto si = static_cast<std::size_t>(i);
      best_s = s_[si] + u * (s_[si + 1] - s_[si]);
    }
  };
  const std::ptrdiff_t window = 64;
  for (std::ptrdiff_t i = std::max<std::ptrdiff_t>(0, c - window); i <= std::min(n - 2, c + window);
       ++i)
    try_segment(i);
  return best_s;
}

ToolPath display_path(const std::vector<Station>& stations, const Pose& T_base_model) {
  std::vector<double> s;
  std::vector<Pose> T;
  for (const Station& st : stations) {
    s.push_back(st.s);
    T.push_back(T_base_model * st.T_model_display);
  }
  return ToolPath(std::move(s), std::move(T));
}

ToolPath kinetic_camera_path(const std::vector<Station>& stations, const Pose& T_base_model,
                             const Pose& T_base_display_fixed, const Pose& T_base_camera_virtual) {
  const Pose T_model_camera = T_base_model.inverse() * T_base_camera_virtual;
  std::vector<double> s;
  std::vector<Pose> T;
  for (const Station& st : stations) {
    s.push_back(st.s);
    T.push_back(T_base_display_fixed * st.T_model_display.inverse() * T_model_camera);
  }
  return ToolPath(std::move(s), std::move(T));
}

Pose kinetic_content_pose(const Pose& T_base_camera, const Pose& T_base_model,
                          const Pose& T_base_display_fixed, const Pose& T_base_camera_virtual) {
  return T_base_model.inverse() * T_base_camera_virtual * T_base_camera.inverse() *
         T_base_display_fixed;
}

bool lit_range(const std::vector<Station>& stations, double& start, double& end) {
  bool any = false;
  std::size_t last = 0;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    if (!stations[i].lit) continue;
    if (!any) start = stations[i].s;
    last = i;
    any = true;
  }
  if (!any) return false;
  // The last frame is shown while the display covers one more station interval.
  const double spacing = stations.size() >= 2 ? stations[1].s - stations[0].s : 0.0;
  end = last + 1 < stations.size() ? stations[last + 1].s : stations[last].s + spacing;
  return true;
}

CollisionScene sweep_scene(const SweepInput& in, const SweepOptions& o) {
  CollisionScene scene;
  scene.floor_z_m = o.floor_m;
  scene.obstacles = in.obstacles;
  if (in.mode == SweepMode::light_painting) {
    scene.tool.push_back({"display", transformed(in.T_ee_tool, display_body(in.display))});
    if (in.T_base_camera) {
      for (NamedBox& b : camera_and_tripod(*in.T_base_camera, o.floor_m))
        scene.obstacles.push_back(std::move(b));
    }
  } else {
    scene.tool.push_back({"camera", transformed(in.T_ee_tool, camera_body())});
    scene.obstacles.push_back(
        {"display", transformed(in.T_base_display_fixed, display_body(in.display))});
  }
  return scene;
}

namespace {

// The sweep's timing along the tool's path (run-up, the lit part at constant speed, run-out) and
// its servo samples: time, arc length, lit, the tool's and the flange's poses. Throws InputError
// for a plan without a lit part or run-ups, or a speed that is not positive.
std::vector<Pose> time_the_sweep(const URArm& arm, const SweepInput& in, const SweepOptions& o,
                                 Sweep& sw) {
  double lit_start = 0, lit_end = 0;
  if (!lit_range(in.stations, lit_start, lit_end) || !(lit_end > lit_start))
    throw InputError("the plan has no lit part: re-plan it (lightpaint plan)");
  const std::vector<double>& s = sw.path.s();
  Timing tm;
  tm.s0 = s.front();
  tm.La = lit_start - s.front();
  tm.Ll = lit_end - lit_start;
  tm.Lc = s.back() - lit_end;
  if (tm.La <= 0 || tm.Lc <= 0)
    throw InputError(
        "the plan has no run-up before or after the lit part, so the arm cannot be "
        "at speed when the light starts: re-plan with a run-up (plan --run-up)");
  if (!(o.slow_factor > 0 && o.slow_factor <= 1))
    throw InputError("the slow-down factor must be in (0, 1]");
  double v = o.exposure_s > 0 ? tm.Ll / o.exposure_s : in.plan_speed_m_s;
  if (!(v > 0) || !std::isfinite(v))
    throw InputError("the sweep's speed must be positive: give --exposure S");
  v *= o.slow_factor;
  tm.v = v;

  SweepFigures& f = sw.figures;
  f.lit_speed_m_s = v;
  f.lit_duration_s = tm.Tl();
  f.run_up_s = tm.Ta();
  f.lit_start_s_m = lit_start;
  f.lit_end_s_m = lit_end;
  const double hz = o.sample_hz > 0 ? o.sample_hz : arm.controller_hz;
  sw.sample_dt = 1 / hz;
  const double dt = sw.sample_dt;
  const auto n = static_cast<std::size_t>(std::ceil(tm.total() / dt - 1e-9)) + 1;
  f.duration_s = static_cast<double>(n - 1) * dt;

  sw.samples.resize(n);
  const Pose T_tool_ee = in.T_ee_tool.inverse();
  std::vector<Pose> T_base_ee(n);
  for (std::size_t k = 0; k < n; ++k) {
    SweepSample& x = sw.samples[k];
    x.t = static_cast<double>(k) * dt;
    x.s = tm.s(x.t);
    x.lit = x.s >= lit_start - 1e-12 && x.s <= lit_end + 1e-12 && x.t >= tm.Ta() - 1e-9 &&
            x.t <= tm.Ta() + tm.Tl() + 1e-9;
    x.T_base_tool = sw.path.at(x.s);
    T_base_ee[k] = x.T_base_tool * T_tool_ee;
  }
  return T_base_ee;
}

// One of the start's IK solutions followed along the path.
struct Branch {
  std::vector<Joints> q;
  std::size_t index = 0;
  double margin = 0, clearance = 0;
  bool elbow_up = false;
};

// Follows each of the start's IK solutions along the path; returns those that stay continuous,
// with their singularity margins and (on every fourth servo step) clearances. `furthest`: the
// furthest sample a failed branch reached.
std::vector<Branch> continuous_branches(const URArm& arm, const std::vector<Joints>& starts,
                                        const std::vector<Pose>& T_base_ee, double dt,
                                        const CollisionChecker& checker, std::size_t& furthest) {
  const std::size_t n = T_base_ee.size();
  std::vector<Branch> continuous;
  furthest = 0;
  for (std::size_t b = 0; b < starts.size(); ++b) {
    std::vector<Joints> q(n);
    q[0] = starts[b];
    bool ok = true;
    double margin = singularity_margin(arm, q[0]).normalized();
    for (std::size_t k = 1; k < n && ok; ++k) {
      if (!nearest_inverse(arm, T_base_ee[k], q[k - 1], q[k])) {
        ok = false;
        furthest = std::max(furthest, k);
        break;
      }
      // A flip between branches (or a passage through a singularity) is a sudden jump: a step
      // unlike the one before by more than any motion the arm could make in a period. (A fast
      // but smooth motion is not a flip: the speed check says it is too fast.)
      for (int i = 0; i < 6; ++i) {
        const double step = q[k][i] - q[k - 1][i];
        const double before = k >= 2 ? q[k - 1][i] - q[k - 2][i] : 0.0;
        if (std::abs(step - before) > std::max(0.25, joint_step_limit(arm, i, dt))) ok = false;
      }
      if (!ok) furthest = std::max(furthest, k);
      if (k % 8 == 0) margin = std::min(margin, singularity_margin(arm, q[k]).normalized());
    }
    if (!ok) continue;
    Branch br;
    br.index = b;
    br.margin = margin;
    br.elbow_up = elbow_up(arm, q[0]);
    br.clearance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; k += 4)
      br.clearance = std::min(br.clearance, checker.clearance(q[k]).distance_m);
    br.q = std::move(q);
    continuous.push_back(std::move(br));
  }
  return continuous;
}

// Margins equal to a part in a million are a tie (mirror solutions).
bool same_margin(const Branch& x, const Branch& y) {
  return std::abs(x.margin - y.margin) <= 1e-6 * std::max(1.0, y.margin);
}

// Of the continuous branches: the one that keeps the clearance, then the one furthest from
// singularities, then elbow up (elbow-up and elbow-down solutions often have the same margins: a
// tie). Names it and says why in the figures; null when there is none.
const Branch* choose_branch(const std::vector<Branch>& continuous, double clearance_m,
                            SweepFigures& f) {
  const Branch* chosen = nullptr;
  for (const Branch& br : continuous) {
    if (!chosen) {
      chosen = &br;
      continue;
    }
    const bool clear = br.clearance >= clearance_m, chosen_clear = chosen->clearance >= clearance_m;
    if (clear != chosen_clear) {
      if (clear) chosen = &br;
      continue;
    }
    if (!clear) {  // neither keeps the clearance: the one that comes least close
      if (br.clearance > chosen->clearance) chosen = &br;
      continue;
    }
    if (!same_margin(br, *chosen)) {
      if (br.margin > chosen->margin) chosen = &br;
      continue;
    }
    if (br.elbow_up && !chosen->elbow_up) chosen = &br;
  }
  if (!chosen) return nullptr;
  f.branch = static_cast<int>(chosen->index);
  const Joints& q0 = chosen->q.front();
  f.branch_name = std::string(chosen->elbow_up ? "elbow up" : "elbow down") + ", wrist 2 " +
                  (std::sin(q0[4]) >= 0 ? "positive" : "negative") + ", base at " +
                  fmt("%.0f", q0[0] / kDeg) + " deg";
  int clear = 0, tied = 0;
  for (const Branch& br : continuous) {
    if (br.clearance >= clearance_m) ++clear;
    if (br.clearance >= clearance_m && same_margin(br, *chosen)) ++tied;
  }
  if (chosen->clearance < clearance_m)
    f.branch_reason = "no branch keeps the clearance: the one that comes least close";
  else if (clear == 1)
    f.branch_reason = "the only one of " + std::to_string(continuous.size()) +
                      " continuous branches that keeps the clearance";
  else if (tied > 1)
    f.branch_reason = "elbow up among " + std::to_string(tied) +
                      " branches that keep the clearance with the same singularity margin";
  else
    f.branch_reason = "the largest singularity margin of the " + std::to_string(clear) +
                      " branches that keep the clearance";
  return chosen;
}

// What to change, in the words of the mode: light painting moves the model or the display's
// mount; kinetic photography the viewpoint, the fixed display or the camera's mount.
struct Advice {
  const char *reach, *flip, *joint, *singular, *floor, *camera, *tool, *other;
};
const Advice& advice(SweepMode mode) {
  static const Advice light{
      "move the model closer to the robot (plan --position), plan a smaller --size, or mount the "
      "display closer to the flange",
      "move or turn the model (plan --position) so the path stays clear of the base axis and of "
      "the stretched-out arm",
      "turn the model about the path or mount the display turned on the flange",
      "move the model (plan --position) or turn the display on its mount so the wrist stays bent",
      "raise the model (plan --position, z), mount the display so the arm can stay higher, or if "
      "the table really is lower, give --floor",
      "move the camera further from the sweep (--camera-pose), or the model away from it (plan "
      "--position)",
      "mount the display further from the flange or turned (--mount), or move the model (plan "
      "--position) so the arm stretches less",
      "move the model (plan --position) so the arm takes another posture, or the obstacle away"};
  static const Advice kinetic{
      "choose a nearer viewpoint, or move the display closer to the robot (--display-pose)",
      "choose another viewpoint (its camera path runs elsewhere), or move the display "
      "(--display-pose) so the camera's path stays clear of the base axis and of the "
      "stretched-out arm",
      "choose another viewpoint, or mount the camera turned on the flange",
      "choose another viewpoint or move the display (--display-pose), or turn the camera on its "
      "mount so the wrist stays bent",
      "choose a viewpoint from higher up, raise the display (--display-pose, z), or if the table "
      "really is lower, give --floor",
      "choose a viewpoint farther from the display",
      "choose a viewpoint farther from the display, or move the display (--display-pose) so the "
      "arm passes clear of it",
      "choose another viewpoint so the arm takes another posture, or move the obstacle away"};
  return mode == SweepMode::kinetic ? kinetic : light;
}

// Why no branch follows the path, where, and what to change.
std::string no_branch_problem(const URArm& arm, const Sweep& sw, bool any_start,
                              const std::vector<Pose>& T_base_ee, std::size_t furthest) {
  const std::size_t k = std::min(furthest, T_base_ee.size() - 1);
  const SweepSample& x = sw.samples[k];
  const Vec3d p = T_base_ee[k].translation();
  if (!any_start || !inverse_kinematics(arm, T_base_ee[k]).size()) {
    return "out of reach: the " + arm.name + " cannot put the flange at (" + mm(p.x()) + ", " +
           mm(p.y()) + ", " + mm(p.z()) + ") in its base frame, " + mm(x.s) +
           " along the path (its reach is " + mm(arm.reach() + arm.d6) +
           "): " + advice(sw.mode).reach;
  }
  return "no continuous arm motion: every branch of the arm's inverse kinematics flips or passes "
         "through a singularity " +
         mm(x.s) + " along the path (flange at (" + mm(p.x()) + ", " + mm(p.y()) + ", " +
         mm(p.z()) + ")): " + advice(sw.mode).flip;
}

// Joint limits: shifts a joint's whole motion by whole turns when that centres it; a problem for
// each joint that still leaves its range.
void centre_joint_turns(const URArm& arm, SweepMode mode, std::vector<Joints>& q,
                        std::vector<std::string>& problems) {
  for (int i = 0; i < 6; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Joints& x : q) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
    const double shift = -2 * kPi * std::round((lo + hi) / 2 / (2 * kPi));
    for (Joints& x : q) x[i] += shift;
    lo += shift, hi += shift;
    if (hi > arm.position_limit[i] || lo < -arm.position_limit[i])
      problems.push_back("joint " + std::to_string(i + 1) + " would turn from " +
                         fmt("%.0f", lo / kDeg) + " to " + fmt("%.0f", hi / kDeg) +
                         " degrees, beyond its ±" + fmt("%.0f", arm.position_limit[i] / kDeg) +
                         " degree limit: " + advice(mode).joint);
  }
}

// Where the motion comes nearest its limits.
struct Worst {
  double speed_fraction = 0;
  int joint = 0;
  double speed_s = 0, margin_s = 0;  // arc lengths
};

// Speeds, accelerations, singularity margins, clearance and height at every servo step.
Worst measure_motion(const URArm& arm, const CollisionChecker& checker, Sweep& sw) {
  SweepFigures& f = sw.figures;
  const std::size_t n = sw.samples.size();
  const double dt = sw.sample_dt;
  f.min_margin.wrist_rad = f.min_margin.elbow_rad = f.min_margin.shoulder_m = 1e9;
  f.min_margin.reach_m = arm.reach();
  f.min_singularity_margin = 1;
  f.min_height_m = std::numeric_limits<double>::infinity();
  f.min_clearance = Clearance{};
  Worst w;
  for (std::size_t k = 0; k < n; ++k) {
    const SweepSample& x = sw.samples[k];
    if (k > 0 && k + 1 < n) {
      const Joints &q0 = sw.samples[k - 1].q, &q1 = x.q, &q2 = sw.samples[k + 1].q;
      for (int i = 0; i < 6; ++i) {
        const double qd = (q2[i] - q0[i]) / (2 * dt);
        const double qdd = (q2[i] - 2 * q1[i] + q0[i]) / (dt * dt);
        f.max_joint_speed[i] = std::max(f.max_joint_speed[i], std::abs(qd));
        f.max_joint_accel[i] = std::max(f.max_joint_accel[i], std::abs(qdd));
        const double frac = std::abs(qd) / arm.max_speed[i];
        if (frac > w.speed_fraction) w.speed_fraction = frac, w.joint = i, w.speed_s = x.s;
      }
      const Vec3d a = sw.samples[k - 1].T_base_tool.translation(),
                  c = sw.samples[k + 1].T_base_tool.translation(), b = x.T_base_tool.translation();
      f.max_tcp_speed_m_s = std::max(f.max_tcp_speed_m_s, (c - a).norm() / (2 * dt));
      f.max_tcp_accel_m_s2 = std::max(f.max_tcp_accel_m_s2, (c - 2 * b + a).norm() / (dt * dt));
    }
    const SingularityMargin m = singularity_margin(arm, x.q);
    f.min_margin.wrist_rad = std::min(f.min_margin.wrist_rad, m.wrist_rad);
    f.min_margin.elbow_rad = std::min(f.min_margin.elbow_rad, m.elbow_rad);
    f.min_margin.shoulder_m = std::min(f.min_margin.shoulder_m, m.shoulder_m);
    if (m.normalized() < f.min_singularity_margin) {
      f.min_singularity_margin = m.normalized();
      w.margin_s = x.s;
    }
    // Every part against every other it could meet, and the lowest point, at every servo step.
    const Clearance c = checker.clearance(x.q);
    if (c.distance_m < f.min_clearance.distance_m) {
      f.min_clearance = c;
      f.min_clearance_s_m = x.s;
    }
    f.min_height_m = std::min(f.min_height_m, c.lowest_z_m);
  }
  f.max_joint_speed_fraction = w.speed_fraction;
  return w;
}

// The speed limits: joint speed, joint acceleration, the tool's speed; each with the exposure that
// would keep to it.
void speed_problems(const URArm& arm, const SweepOptions& o, const SweepFigures& f, const Worst& w,
                    std::vector<std::string>& problems) {
  const double exposure_now = f.lit_duration_s;
  const double allowed = o.max_joint_speed_fraction;
  if (w.speed_fraction > allowed) {
    const double factor = w.speed_fraction / allowed;
    problems.push_back("too fast: joint " + std::to_string(w.joint + 1) + " would turn at " +
                       fmt("%.0f", f.max_joint_speed[w.joint] / kDeg) + " deg/s " + mm(w.speed_s) +
                       " along the path, over " + fmt("%.0f", allowed * 100) + "% of its " +
                       fmt("%.0f", arm.max_speed[w.joint] / kDeg) +
                       " deg/s: slow down, e.g. --exposure " +
                       fmt("%.1f", std::ceil(exposure_now * factor * 10.5) / 10) + " (now " +
                       fmt("%.1f", exposure_now) + " s)");
  }
  for (int i = 0; i < 6; ++i) {
    if (f.max_joint_accel[i] > o.max_joint_accel_rad_s2) {
      // Where the path bends sharply the spike grows with the speed (over one station interval)
      // or its square (over a fixed length): slowing by the ratio itself always suffices.
      const double factor = f.max_joint_accel[i] / o.max_joint_accel_rad_s2;
      problems.push_back("joint " + std::to_string(i + 1) + " would accelerate at " +
                         fmt("%.1f", f.max_joint_accel[i]) + " rad/s², over the " +
                         fmt("%.1f", o.max_joint_accel_rad_s2) +
                         " rad/s² limit: slow down (--exposure " +
                         fmt("%.1f", std::ceil(exposure_now * factor * 10.5) / 10) +
                         ") or re-plan with a longer run-up (plan --run-up)");
      break;
    }
  }
  if (f.max_tcp_speed_m_s > o.max_tcp_speed_m_s)
    problems.push_back("the tool would move at " + fmt("%.0f", f.max_tcp_speed_m_s * 1000) +
                       " mm/s, over the " + fmt("%.0f", o.max_tcp_speed_m_s * 1000) +
                       " mm/s limit: lengthen --exposure");
}

// The places the arm must keep away from: its singularities, and every part it could meet.
void clearance_problems(SweepMode mode, const SweepOptions& o, const SweepFigures& f,
                        const Worst& w, std::vector<std::string>& problems) {
  if (f.min_margin.wrist_rad < o.min_wrist_deg * kDeg ||
      f.min_margin.elbow_rad < o.min_elbow_deg * kDeg ||
      f.min_margin.shoulder_m < o.min_shoulder_m) {
    std::string which;
    if (f.min_margin.wrist_rad < o.min_wrist_deg * kDeg)
      which = "the wrist singularity (wrist 2 at " + fmt("%.1f", f.min_margin.wrist_rad / kDeg) +
              " deg from 0/180, limit " + fmt("%.0f", o.min_wrist_deg) + ")";
    else if (f.min_margin.elbow_rad < o.min_elbow_deg * kDeg)
      which = "the elbow singularity (the arm stretched out: elbow at " +
              fmt("%.1f", f.min_margin.elbow_rad / kDeg) + " deg, limit " +
              fmt("%.0f", o.min_elbow_deg) + ")";
    else
      which = "the shoulder singularity (wrist " + mm(f.min_margin.shoulder_m) +
              " from the base axis plane, limit " + mm(o.min_shoulder_m) + ")";
    problems.push_back("the path passes too near " + which + " around " + mm(w.margin_s) +
                       " along the path: " + advice(mode).singular);
  }
  if (!(f.min_clearance.distance_m < o.clearance_m)) return;
  const Clearance& c = f.min_clearance;
  const std::string what = c.distance_m <= 0 ? "the " + c.a + " would hit the " + c.b
                                             : "the " + c.a + " would come within " +
                                                   mm(c.distance_m) + " of the " + c.b;
  const Advice& a = advice(mode);
  const char* what_to_do = a.other;
  const bool kinetic = mode == SweepMode::kinetic;
  if (c.b == "floor")
    what_to_do = a.floor;
  else if (kinetic ? (c.a == "camera" && c.b == "display") : (c.b == "camera" || c.b == "tripod"))
    what_to_do = a.camera;
  else if (kinetic ? c.b == "display" : (c.a == "display" || c.a == "camera"))
    what_to_do = a.tool;
  problems.push_back(what + " (clearance " + mm(o.clearance_m) + ") " + mm(f.min_clearance_s_m) +
                     " along the path: " + what_to_do + "; --clearance sets the distance kept");
}

}  // namespace

Sweep plan_robot_sweep(const URArm& arm, const SweepInput& in, const SweepOptions& o) {
  if (in.stations.size() < 2) throw InputError("the plan has fewer than two stations");
  Sweep sw;
  sw.arm = arm;
  sw.mode = in.mode;
  sw.T_ee_tool = in.T_ee_tool;
  sw.camera_checked = in.mode == SweepMode::kinetic || in.T_base_camera.has_value();
  // The tool's poses at the stations, in the base frame.
  if (in.mode == SweepMode::light_painting) {
    sw.path = display_path(in.stations, in.T_base_model);
  } else {
    sw.path = kinetic_camera_path(in.stations, in.T_base_model, in.T_base_display_fixed,
                                  in.T_base_camera_virtual);
  }
  const std::vector<Pose> T_base_ee = time_the_sweep(arm, in, o, sw);

  const CollisionChecker checker(arm, sweep_scene(in, o));
  const auto starts = inverse_kinematics(arm, T_base_ee[0]);
  std::size_t furthest = 0;
  const std::vector<Branch> continuous =
      continuous_branches(arm, starts, T_base_ee, sw.sample_dt, checker, furthest);
  SweepFigures& f = sw.figures;
  f.branches_continuous = static_cast<int>(continuous.size());
  const Branch* chosen = choose_branch(continuous, o.clearance_m, f);
  if (!chosen) {
    f.reachable = false;
    sw.problems.push_back(no_branch_problem(arm, sw, !starts.empty(), T_base_ee, furthest));
    return sw;
  }
  f.reachable = true;
  std::vector<Joints> best = chosen->q;
  centre_joint_turns(arm, sw.mode, best, sw.problems);
  for (std::size_t k = 0; k < best.size(); ++k) sw.samples[k].q = best[k];

  const Worst worst = measure_motion(arm, checker, sw);
  speed_problems(arm, o, f, worst, sw.problems);
  clearance_problems(sw.mode, o, f, worst, sw.problems);
  return sw;
}

FollowFigures compare_to_path(const ToolPath& path, const std::vector<double>& t,
                              const std::vector<Pose>& T, double lit_start, double lit_end,
                              double requested, const std::vector<bool>* lit, double window_s) {
  FollowFigures f;
  f.samples = t.size();
  if (t.size() < 2 || T.size() != t.size()) return f;
  double hint = path.start(), sum_mm = 0, sum_deg = 0;
  std::vector<double> lt, ls;
  // The lit window against the arm: when it crosses lit_start and lit_end (interpolated between
  // the samples around), and when the flags turn on and, after that, off.
  double arm_on = -1, arm_off = -1, flag_on = -1, flag_off = -1, s_prev = 0, gap = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = path.nearest_s(T[i].translation(), hint);
    hint = s;
    if (i > 0 && s > s_prev) {
      const auto cross = [&](double at) {
        return t[i - 1] + (t[i] - t[i - 1]) * (at - s_prev) / (s - s_prev);
      };
      if (arm_on < 0 && s_prev < lit_start && s >= lit_start) arm_on = cross(lit_start);
      if (arm_off < 0 && s_prev < lit_end && s >= lit_end) arm_off = cross(lit_end);
    }
    s_prev = s;
    if (lit && (*lit)[i] && flag_on < 0) {
      flag_on = t[i];
      if (i > 0) gap = std::max(gap, t[i] - t[i - 1]);
    }
    if (lit && !(*lit)[i] && flag_on >= 0 && flag_off < 0) {
      flag_off = t[i];
      gap = std::max(gap, t[i] - t[i - 1]);
    }
    const Pose Q = path.at(s);
    const double mm = (T[i].translation() - Q.translation()).norm() * 1000;
    const double deg = rotation_angle_between(T[i].linear(), Q.linear()) * 180 / kPi;
    sum_mm += mm, sum_deg += deg;
    if (mm > f.max_mm) f.max_mm = mm, f.worst_s_m = s;
    f.max_deg = std::max(f.max_deg, deg);
    const bool is_lit = lit ? (*lit)[i] : (s >= lit_start && s <= lit_end);
    if (is_lit) lt.push_back(t[i]), ls.push_back(s);
  }
  if (lit && arm_on >= 0 && arm_off >= 0 && flag_on >= 0 && flag_off >= 0) {
    f.lit_window_measured = true;
    f.lit_on_delay_s = flag_on - arm_on;
    f.lit_off_delay_s = flag_off - arm_off;
    f.lit_window_gap_s = gap;
  }
  f.mean_mm = sum_mm / static_cast<double>(t.size());
  f.mean_deg = sum_deg / static_cast<double>(t.size());
  f.rate_hz = static_cast<double>(t.size() - 1) / (t.back() - t.front());
  f.lit_samples = lt.size();
  if (lt.size() < 3) return f;
  auto slope = [&](std::size_t a, std::size_t b) {
    double st = 0, ss = 0, stt = 0, sts = 0;
    const double n = static_cast<double>(b - a);
    const double t0 = lt[a];
    for (std::size_t k = a; k < b; ++k) {
      const double x = lt[k] - t0;
      st += x, ss += ls[k], stt += x * x, sts += x * ls[k];
    }
    return (n * sts - st * ss) / (n * stt - st * st);
  };
  f.lit_speed_m_s = slope(0, lt.size());
  f.lit_duration_s = lt.back() - lt.front() + 1 / f.rate_hz;
  f.worst_window_speed_m_s = f.lit_speed_m_s;
  const double ref = requested > 0 ? requested : f.lit_speed_m_s;
  for (std::size_t a = 0; a < lt.size();) {
    std::size_t b = a;
    while (b < lt.size() && lt[b] < lt[a] + window_s) ++b;
    if (b - a >= 3 && lt[b - 1] - lt[a] > 0.5 * window_s) {
      const double v = slope(a, b);
      if (std::abs(v - ref) > std::abs(f.worst_window_speed_m_s - ref))
        f.worst_window_speed_m_s = v;
    }
    a = b;
  }
  return f;
}

void require_feasible(const Sweep& sweep) {
  if (sweep.problems.empty()) return;
  std::string msg = "the " + sweep.arm.name + " cannot do this sweep, nothing was written:";
  for (const std::string& p : sweep.problems) msg += "\n  - " + p;
  throw InputError(msg);
}

}  // namespace lightpaint
