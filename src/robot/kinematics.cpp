#include "lightpaint/robot/kinematics.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180;
constexpr double kZero = 1e-10;

URArm make(std::string name, bool e, std::array<double, 6> dh, Joints speed_deg,
           double payload_kg) {
  URArm a;
  a.name = std::move(name);
  a.payload_kg = payload_kg;
  a.e_series = e;
  a.d1 = dh[0], a.a2 = dh[1], a.a3 = dh[2], a.d4 = dh[3], a.d5 = dh[4], a.d6 = dh[5];
  for (int i = 0; i < 6; ++i) {
    a.max_speed[i] = speed_deg[i] * kDeg;
    a.position_limit[i] = 2 * kPi;
  }
  a.controller_hz = e ? 500 : 125;
  return a;
}

/// One DH link: Rz(theta) Tz(d) Tx(a) Rx(alpha).
Pose link(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha),
               sa = std::sin(alpha);
  Pose T = Pose::Identity();
  T.matrix() << ct, -st * ca, st * sa, a * ct,  //
      st, ct * ca, -ct * sa, a * st,            //
      0, sa, ca, d,                             //
      0, 0, 0, 1;
  return T;
}

constexpr std::array<double, 6> kAlpha{kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};

std::array<double, 6> ds(const URArm& r) {
  return {r.d1, 0, 0, r.d4, r.d5, r.d6};
}
std::array<double, 6> as(const URArm& r) {
  return {0, r.a2, r.a3, 0, 0, 0};
}

double wrap(double x) {
  x = std::remainder(x, 2 * kPi);
  return x <= -kPi ? x + 2 * kPi : x;
}

double clamp_unit(double c) {
  return std::clamp(c, -1.0, 1.0);
}
}  // namespace

double URArm::reach() const {
  return std::abs(a2) + std::abs(a3);
}

const std::vector<URArm>& ur_arms() {
  // DH lengths (m) from the reference's table; speeds (deg/s) from joint_limits.yaml; rated
  // payloads (kg) from UR's datasheets (the UR10e's 12.5 kg is its current rating; earlier 10).
  static const std::vector<URArm> arms{
      make("ur3", false, {0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819},
           {180, 180, 180, 360, 360, 360}, 3),
      make("ur5", false, {0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823},
           {180, 180, 180, 180, 180, 180}, 5),
      make("ur10", false, {0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922},
           {120, 120, 180, 180, 180, 180}, 10),
      make("ur3e", true, {0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921},
           {180, 180, 180, 360, 360, 360}, 3),
      make("ur5e", true, {0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996},
           {180, 180, 180, 180, 180, 180}, 5),
      make("ur10e", true, {0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655},
           {120, 120, 180, 180, 180, 180}, 12.5),
      make("ur16e", true, {0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655},
           {120, 120, 180, 180, 180, 180}, 16),
  };
  return arms;
}

const URArm& ur_arm(std::string_view name) {
  std::string lower(name);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string names;
  for (const URArm& a : ur_arms()) {
    if (a.name == lower) return a;
    names += (names.empty() ? "" : ", ") + a.name;
  }
  throw InputError("unknown robot \"" + std::string(name) + "\": use one of " + names);
}

Pose forward_kinematics(const URArm& arm, const Joints& q) {
  const auto d = ds(arm), a = as(arm);
  Pose T = Pose::Identity();
  for (int i = 0; i < 6; ++i) T = T * link(q[i], d[i], a[i], kAlpha[i]);
  return T;
}

std::vector<Joints> inverse_kinematics(const URArm& arm, const Pose& T06, double q6_hint) {
  std::vector<Joints> out;
  const auto d = ds(arm), a = as(arm);
  const Mat3d R = T06.linear();
  const Vec3d p06 = T06.translation();
  const Vec3d p05 = p06 - arm.d6 * R.col(2);

  // Shoulder: the wrist centre's distance from the base axis must exceed d4.
  const double r = std::hypot(p05.x(), p05.y());
  if (r < std::abs(arm.d4) - 1e-12) return out;
  const double psi = std::atan2(p05.y(), p05.x());
  const double phi = std::acos(clamp_unit(arm.d4 / std::max(r, kZero)));
  for (int s1 : {1, -1}) {
    const double q1 = psi + s1 * phi + kPi / 2;
    const double c1 = std::cos(q1), sn1 = std::sin(q1);
    const double c5 = (p06.x() * sn1 - p06.y() * c1 - arm.d4) / arm.d6;
    if (std::abs(c5) > 1 + 1e-9) continue;
    const double q5a = std::acos(clamp_unit(c5));
    for (int s5 : {1, -1}) {
      const double q5 = s5 * q5a;
      const double sn5 = std::sin(q5);
      double q6 = q6_hint;
      if (std::abs(sn5) > kZero) {
        q6 =
            std::atan2((-R(0, 1) * sn1 + R(1, 1) * c1) / sn5, (R(0, 0) * sn1 - R(1, 0) * c1) / sn5);
      }
      const Pose T01 = link(q1, d[0], a[0], kAlpha[0]);
      const Pose T46 = link(q5, d[4], a[4], kAlpha[4]) * link(q6, d[5], a[5], kAlpha[5]);
      const Pose T14 = T01.inverse() * T06 * T46.inverse();
      const Vec3d p14 = T14.translation();
      // Joints 2 and 3 form a planar 2R arm in frame 1's x-y plane: p14 = p13 + d4 z1.
      const double L = std::hypot(p14.x(), p14.y());
      const double c3 = (L * L - arm.a2 * arm.a2 - arm.a3 * arm.a3) / (2 * arm.a2 * arm.a3);
      if (std::abs(c3) > 1 + 1e-9) continue;
      const double q3a = std::acos(clamp_unit(c3));
      for (int s3 : {1, -1}) {
        const double q3 = s3 * q3a;
        const double q2 = std::atan2(p14.y(), p14.x()) -
                          std::atan2(arm.a3 * std::sin(q3), arm.a2 + arm.a3 * std::cos(q3));
        const Pose T13 = link(q2, d[1], a[1], kAlpha[1]) * link(q3, d[2], a[2], kAlpha[2]);
        const Pose T34 = T13.inverse() * T14;
        const double q4 = std::atan2(T34(1, 0), T34(0, 0));
        Joints q{wrap(q1), wrap(q2), wrap(q3), wrap(q4), wrap(q5), wrap(q6)};
        out.push_back(q);
        if (q3a < kZero) break;  // stretched out: the two elbow solutions coincide
      }
      if (q5a < kZero || std::abs(q5a - kPi) < kZero) break;
    }
    if (phi < kZero) break;
  }
  return out;
}

bool nearest_inverse(const URArm& arm, const Pose& T, const Joints& near, Joints& best) {
  const auto sols = inverse_kinematics(arm, T, near[5]);
  double best_d = std::numeric_limits<double>::infinity();
  for (Joints q : sols) {
    double dist = 0;
    for (int i = 0; i < 6; ++i) {
      q[i] = near[i] + wrap(q[i] - near[i]);
      dist = std::max(dist, std::abs(q[i] - near[i]));
    }
    if (dist < best_d) best_d = dist, best = q;
  }
  return !sols.empty();
}

double SingularityMargin::normalized() const {
  return std::min({std::abs(std::sin(wrist_rad)), std::abs(std::sin(elbow_rad)),
                   reach_m > 0 ? shoulder_m / reach_m : 1.0});
}

SingularityMargin singularity_margin(const URArm& arm, const Joints& q) {
  SingularityMargin m;
  const double s5 = std::remainder(q[4], kPi), s3 = std::remainder(q[2], kPi);
  m.wrist_rad = std::abs(s5);
  m.elbow_rad = std::abs(s3);
  // The wrist centre (origin of frame 5 before d5's offset, i.e. the point p05 of the IK) in the
  // base frame; the shoulder singularity is where it lies in the plane spanned by the base axis
  // and the shoulder axis, at the offset d4 from the base axis.
  const Pose T = forward_kinematics(arm, q);
  const Vec3d p05 = T.translation() - arm.d6 * T.linear().col(2);
  const double r2 = p05.x() * p05.x() + p05.y() * p05.y();
  m.reach_m = arm.reach();
  m.shoulder_m = std::sqrt(std::max(0.0, r2 - arm.d4 * arm.d4));
  return m;
}

}  // namespace lightpaint
