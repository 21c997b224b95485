#include "lightpaint/robot/joint_move.hpp"

#include <algorithm>
#include <cmath>

#include "lightpaint/core/text.hpp"

namespace lightpaint {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;
}  // namespace

namespace {

// The move to the joint state `to`, checked: joint limits, singularities at the target, the
// clearance along the way.
JointMove check_move(const URArm& arm, const Joints& from, const Joints& to,
                     const std::string& where, const CollisionChecker& checker,
                     const JointMoveOptions& o) {
  JointMove m;
  m.from = from;
  m.to = to;
  for (int j = 0; j < 6; ++j)
    if (std::abs(m.to[j]) > arm.position_limit[j])
      m.problems.push_back(format_text("%s needs joint %d at %.0f deg, past its limit of %.0f",
                                       where.c_str(), j + 1, m.to[j] / kDeg,
                                       arm.position_limit[j] / kDeg));
  const SingularityMargin s = singularity_margin(arm, m.to);
  if (s.wrist_rad < o.min_wrist_deg * kDeg || s.elbow_rad < o.min_elbow_deg * kDeg ||
      s.shoulder_m < o.min_shoulder_m)
    m.problems.push_back(
        where + format_text(" is near a singularity (wrist %.1f deg, elbow %.1f deg from it, "
                            "wrist centre %.0f mm from the base axis): leave this pose out",
                            s.wrist_rad / kDeg, s.elbow_rad / kDeg, s.shoulder_m * 1000));
  double travel = 0;
  for (int j = 0; j < 6; ++j) travel = std::max(travel, std::abs(m.to[j] - from[j]));
  const double ramp = o.speed_rad_s / o.accel_rad_s2;
  m.duration_s = travel >= o.speed_rad_s * ramp ? travel / o.speed_rad_s + ramp
                                                : 2 * std::sqrt(travel / o.accel_rad_s2);
  for (int j = 0; j < 6; ++j)
    if (o.speed_rad_s > arm.max_speed[j])
      m.problems.push_back(format_text("--speed %.2f rad/s is over joint %d's rated %.2f rad/s",
                                       o.speed_rad_s, j + 1, arm.max_speed[j]));
  const int n = std::max(2, o.samples);
  Vec3d last = forward_kinematics(arm, from).translation();
  double longest_step = 0;  // of the flange between samples, m
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    Joints q;
    for (int j = 0; j < 6; ++j) q[j] = from[j] + u * (m.to[j] - from[j]);
    const Clearance c = checker.clearance(q);
    if (c.distance_m < m.min_clearance.distance_m) m.min_clearance = c;
    const Vec3d at = forward_kinematics(arm, q).translation();
    longest_step = std::max(longest_step, (at - last).norm());
    last = at;
  }
  // At the top speed the path parameter runs at speed / travel per second.
  m.max_tcp_speed_m_s = travel > 0 ? longest_step * n * o.speed_rad_s / travel : 0;
  if (m.max_tcp_speed_m_s > o.max_tcp_speed_m_s)
    m.problems.push_back(format_text(
        "the flange would move at %.0f mm/s on the way to %s, over the %.0f mm/s limit: lower "
        "--speed",
        m.max_tcp_speed_m_s * 1000, where.c_str(), o.max_tcp_speed_m_s * 1000));
  const Clearance& c = m.min_clearance;
  if (c.distance_m < o.clearance_m)
    m.problems.push_back(
        "on the way to " + where + ", the " + c.a +
        (c.distance_m <= 0
             ? " would hit the " + c.b
             : format_text(" would come within %.0f mm of the ", c.distance_m * 1000) + c.b) +
        ": leave this pose out, or move the arm by hand to a pose from which the way is clear");
  return m;
}

}  // namespace

JointMove plan_joint_move(const URArm& arm, const Joints& from, const Pose& T_base_flange,
                          const CollisionChecker& checker, const JointMoveOptions& o) {
  const Vec3d p = T_base_flange.translation() * 1000;
  const std::string where = format_text("the pose at %.0f, %.0f, %.0f mm", p.x(), p.y(), p.z());
  // Every inverse-kinematics solution, each angle within half a turn of where the arm is,
  // the least travel first: the first whose move is clear.
  std::vector<std::pair<double, Joints>> targets;
  for (Joints q : inverse_kinematics(arm, T_base_flange, from[5])) {
    double travel = 0;
    for (int j = 0; j < 6; ++j) {
      q[j] = from[j] + std::remainder(q[j] - from[j], 2 * kPi);
      travel = std::max(travel, std::abs(q[j] - from[j]));
    }
    targets.emplace_back(travel, q);
  }
  if (targets.empty()) {
    JointMove m;
    m.from = from;
    m.problems.push_back(where + " is out of the " + arm.name +
                         "'s reach: suggest poses nearer the base (calibrate poses --near-mm / "
                         "--far-mm, or a rough --fixed pose nearer the robot)");
    return m;
  }
  std::sort(targets.begin(), targets.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  JointMove nearest;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    JointMove m = check_move(arm, from, targets[i].second, where, checker, o);
    if (m.ok()) return m;
    if (i == 0) nearest = std::move(m);
  }
  return nearest;
}

std::string joint_move_script(const std::vector<JointMove>& moves, const JointMoveOptions& o,
                              const std::string& name) {
  std::string script = "def " + name + "():\n";
  for (const JointMove& m : moves) {
    std::string q;
    for (int j = 0; j < 6; ++j) q += format_text(j ? ", %.6f" : "%.6f", m.to[j]);
    script +=
        format_text("  movej([%s], a=%.3f, v=%.3f)\n", q.c_str(), o.accel_rad_s2, o.speed_rad_s);
  }
  return script + "end\n";
}

}  // namespace lightpaint
