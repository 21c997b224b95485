#include "lightpaint/robot/arm_geometry.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
constexpr double kPi = std::numbers::pi;

struct CapsuleRow {
  const char* arm;
  int link;
  double ax, ay, az, bx, by, bz, radius;
};
constexpr CapsuleRow kCapsules[] = {
#include "ur_capsules.inc"
};

/// URDF's fixed-axis roll, pitch, yaw: Rz(yaw) Ry(pitch) Rx(roll).
Mat3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3d::UnitX()))
      .toRotationMatrix();
}

Pose joint(const Vec3d& xyz, const Mat3d& R, double q) {
  Pose T = Pose::Identity();
  T.translation() = xyz;
  T.linear() = R * Eigen::AngleAxisd(q, Vec3d::UnitZ()).toRotationMatrix();
  return T;
}
}  // namespace

std::string_view link_name(int link) {
  static constexpr std::string_view names[kArmLinks] = {
      "base", "shoulder", "upper arm", "forearm", "wrist 1", "wrist 2", "wrist 3"};
  return link >= 0 && link < kArmLinks ? names[link] : std::string_view("?");
}

std::array<Pose, kArmLinks> link_joint_origins(const URArm& arm) {
  // The joint origins of UR's URDF (default_kinematics.yaml) in terms of the DH lengths:
  // shoulder (0, 0, d1); upper arm rpy (pi/2, 0, 0); forearm (a2, 0, 0); wrist 1 (a3, 0, d4);
  // wrist 2 (0, -d5, 0) rpy (pi/2, 0, 0); wrist 3 (0, d6, 0) rpy (pi/2, pi, pi). The URDF's
  // base_link_inertia is the controller's Base frame (base_link turned by pi about z).
  static const Mat3d kI = Mat3d::Identity(), kX90 = rpy(kPi / 2, 0, 0),
                     kW3 = rpy(kPi / 2, kPi, kPi);
  return {Pose::Identity(),
          joint(Vec3d(0, 0, arm.d1), kI, 0),
          joint(Vec3d::Zero(), kX90, 0),
          joint(Vec3d(arm.a2, 0, 0), kI, 0),
          joint(Vec3d(arm.a3, 0, arm.d4), kI, 0),
          joint(Vec3d(0, -arm.d5, 0), kX90, 0),
          joint(Vec3d(0, arm.d6, 0), kW3, 0)};
}

std::array<Pose, kArmLinks> link_frames(const URArm& arm, const Joints& q) {
  const std::array<Pose, kArmLinks> o = link_joint_origins(arm);
  std::array<Pose, kArmLinks> L;
  L[kBase] = Pose::Identity();
  for (int i = 1; i < kArmLinks; ++i)
    L[static_cast<std::size_t>(i)] =
        L[static_cast<std::size_t>(i - 1)] * joint(o[static_cast<std::size_t>(i)].translation(),
                                                   o[static_cast<std::size_t>(i)].linear(),
                                                   q[static_cast<std::size_t>(i - 1)]);
  return L;
}

Pose T_wrist3_flange() {
  // wrist_3_link -> flange rpy (0, -pi/2, -pi/2), flange -> tool0 rpy (pi/2, 0, pi/2).
  Pose T = Pose::Identity();
  T.linear() = rpy(0, -kPi / 2, -kPi / 2) * rpy(kPi / 2, 0, kPi / 2);
  return T;
}

const std::array<std::vector<Capsule>, kArmLinks>& link_capsules(const URArm& arm) {
  static const std::map<std::string, std::array<std::vector<Capsule>, kArmLinks>> table = [] {
    std::map<std::string, std::array<std::vector<Capsule>, kArmLinks>> t;
    for (const CapsuleRow& r : kCapsules) {
      t[r.arm][static_cast<std::size_t>(r.link)].push_back(
          {Vec3d(r.ax, r.ay, r.az), Vec3d(r.bx, r.by, r.bz), r.radius});
    }
    return t;
  }();
  const auto it = table.find(arm.name);
  if (it == table.end()) throw InputError("no collision model for the arm '" + arm.name + "'");
  return it->second;
}

}  // namespace lightpaint
