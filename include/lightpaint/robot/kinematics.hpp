#pragma once
// Universal Robots arms: their DH parameters and limits, forward and analytic inverse kinematics
// (all eight solutions), and how far a joint state is from the arm's singularities.
// Sources: ../shared/reference/ur-interfaces.md §4 (UR's DH page, ros-industrial ur_kinematics,
// Universal_Robots_ROS2_Description joint_limits.yaml). Frames: the controller's Base and the
// tool flange (tool0 in UR's words), as the pendant and actual_TCP_pose use them.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "lightpaint/core/pose.hpp"

namespace lightpaint {

/// Joint angles in radians, base, shoulder, elbow, wrist 1, wrist 2, wrist 3.
using Joints = std::array<double, 6>;

struct URArm {
  std::string name;  ///< "ur10", "ur10e", ...
  bool e_series = false;
  /// Standard DH (UR's "a" is the common-normal length): alpha = [pi/2, 0, 0, pi/2, -pi/2, 0].
  double d1 = 0, a2 = 0, a3 = 0, d4 = 0, d5 = 0, d6 = 0;
  Joints max_speed{};        ///< rad/s, per joint (UR user manuals via joint_limits.yaml)
  Joints position_limit{};   ///< |q| <= this, rad (±360° on every joint)
  double controller_hz = 0;  ///< 125 (CB3) or 500 (e-Series)
  double payload_kg = 0;     ///< rated payload (UR's datasheets)
  /// Reach of the wrist centre from the shoulder, |a2| + |a3| (m).
  double reach() const;
};

/// The arm of that name (ur3, ur5, ur10, ur3e, ur5e, ur10e, ur16e; case-insensitive). Throws
/// InputError listing the names otherwise.
const URArm& ur_arm(std::string_view name);
/// Every known arm.
const std::vector<URArm>& ur_arms();

/// T_base_flange for the joint state q.
Pose forward_kinematics(const URArm& arm, const Joints& q);

/// Every joint state (at most 8) whose flange pose is T_base_flange, each angle in (-pi, pi].
/// At a wrist singularity (sin q5 = 0) wrist 3 is set to q6_hint. Empty when out of reach.
std::vector<Joints> inverse_kinematics(const URArm& arm, const Pose& T_base_flange,
                                       double q6_hint = 0);

/// The solution of inverse_kinematics nearest to `near` (each angle moved by a multiple of 2 pi
/// to be closest to near's, so a path never flips), or nothing when out of reach.
bool nearest_inverse(const URArm& arm, const Pose& T_base_flange, const Joints& near, Joints& out);

/// How far a joint state is from the three singularities of the UR arm.
struct SingularityMargin {
  double wrist_rad = 0;   ///< |q5| from 0 or pi: wrist 1 and wrist 3 axes align
  double elbow_rad = 0;   ///< |q3| from 0 or pi: arm stretched out or folded
  double shoulder_m = 0;  ///< wrist centre from the plane of the base and shoulder axes
  double reach_m = 1;     ///< the arm's reach, to make shoulder_m dimensionless
  /// The smallest of sin(wrist), sin(elbow) and shoulder / reach: 0 at a singularity, 1 far.
  double normalized() const;
};
SingularityMargin singularity_margin(const URArm& arm, const Joints& q);

}  // namespace lightpaint
