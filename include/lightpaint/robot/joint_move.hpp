#pragma once
// A checked point-to-point move (calibrate capture): from the arm's joint state to a flange pose
// by a joint-space movej, refused with the reason when the pose is out of reach, past a joint
// limit, near a singularity, faster than a joint's rated speed or the flange's limit, or when the
// arm, what it carries or the floor would meet anywhere along the move (sampled as the
// controller interpolates a movej: every joint linearly).
#include <string>
#include <vector>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/robot/collision.hpp"
#include "lightpaint/robot/kinematics.hpp"

namespace lightpaint {

struct JointMoveOptions {
  double speed_rad_s = 0.5;   ///< the largest joint's speed (movej v)
  double accel_rad_s2 = 1.0;  ///< movej a
  double min_wrist_deg = 5;   ///< at the target: |q5| from 0 and 180 degrees
  double min_elbow_deg = 5;   ///< |q3| from 0 and 180 degrees
  double min_shoulder_m = 0.05;
  double clearance_m = 0.02;       ///< no two parts closer anywhere along the move
  double max_tcp_speed_m_s = 1.0;  ///< the flange's top speed (UR's default limit is 1.5 m/s)
  int samples = 100;               ///< states checked along the move
};

struct JointMove {
  Joints from{}, to{};
  /// Why the move is refused, each with what to change; empty: the arm can make it.
  std::vector<std::string> problems;
  Clearance min_clearance;       ///< the smallest along the move
  double duration_s = 0;         ///< at the speed and acceleration asked (a trapezoid)
  double max_tcp_speed_m_s = 0;  ///< the flange's top speed on the way
  bool ok() const { return problems.empty(); }
};

/// The move from `from` to the flange pose `T_base_flange`, checked against the arm's reach, its
/// joint limits, its singularities and `checker`'s scene: to the inverse-kinematics solution
/// nearest `from` whose move is clear (the least joint travel first); when none is, the nearest
/// one's move with its problems. Never throws for a move the arm cannot make.
JointMove plan_joint_move(const URArm& arm, const Joints& from, const Pose& T_base_flange,
                          const CollisionChecker& checker, const JointMoveOptions& options = {});

/// The URScript program `name` that makes the moves, one movej to each joint target in turn.
std::string joint_move_script(const std::vector<JointMove>& moves, const JointMoveOptions& options,
                              const std::string& name);

}  // namespace lightpaint
