#pragma once
// The bodies of the UR arms, for the whole-arm collision check (docs/robot.md): each link's
// frame as UR's URDF defines it (Universal_Robots_ROS2_Description, whose joint origins are the
// DH parameters of kinematics.hpp rewritten), and the capsules that hold each link's published
// collision mesh (data/ur/, fitted by scripts/fit_ur_capsules.py; every mesh vertex lies inside).
#include <array>
#include <string_view>
#include <vector>

#include "lightpaint/core/distance.hpp"
#include "lightpaint/robot/kinematics.hpp"

namespace lightpaint {

/// The seven bodies of the arm, from the base to the flange.
constexpr int kArmLinks = 7;
enum ArmLink : int { kBase = 0, kShoulder, kUpperArm, kForearm, kWrist1, kWrist2, kWrist3 };
/// "base", "shoulder", "upper arm", "forearm", "wrist 1", "wrist 2", "wrist 3".
std::string_view link_name(int link);

/// T_base_link of every link at joint state q, in the controller's Base frame (the frame of
/// forward_kinematics): link i turns with joint i about its z axis, the base does not move.
std::array<Pose, kArmLinks> link_frames(const URArm& arm, const Joints& q);

/// Each link's frame in the one before it with its joint at zero (the base's: the identity):
/// link_frames(q)[i] = link_frames(q)[i - 1] * link_joint_origins()[i] * Rz(q[i - 1]).
std::array<Pose, kArmLinks> link_joint_origins(const URArm& arm);

/// The flange (tool0, what forward_kinematics returns) in the wrist 3 link's frame.
Pose T_wrist3_flange();

/// The capsules that hold each link's collision mesh, in the link's frame (metres).
const std::array<std::vector<Capsule>, kArmLinks>& link_capsules(const URArm& arm);

}  // namespace lightpaint
