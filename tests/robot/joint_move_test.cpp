// The capture's checked moves: what they refuse, and that what they send gets there.
#include "lightpaint/robot/joint_move.hpp"

#include <gtest/gtest.h>

namespace lightpaint {
namespace {

const Joints kHome{0, -1.5708, 1.5708, -1.5708, -1.5708, 0};

CollisionChecker floor_only(const URArm& arm) {
  CollisionScene scene;
  // The iPad 30 mm out from the flange, its screen facing away from it.
  Pose mount = Pose::Identity();
  mount.linear() = rotation_from_vector(Vec3d(3.14159265, 0, 0));
  mount.translation() = Vec3d(0, 0, 0.03);
  scene.tool.push_back(
      {"display", transformed(mount, display_body(display_preset("ipad-pro-12.9")))});
  return CollisionChecker(arm, scene);
}

// A flange pose 0.7 m out, 0.5 m up, pointing down (a calibration pose's kind).
Pose out_front(double x, double y, double z) {
  Pose T = Pose::Identity();
  T.linear() = rotation_from_vector(Vec3d(3.14159265, 0, 0));
  T.translation() = Vec3d(x, y, z);
  return T;
}

bool mentions(const JointMove& m, const std::string& what) {
  for (const std::string& p : m.problems)
    if (p.find(what) != std::string::npos) return true;
  return false;
}

TEST(JointMove, a_clear_move_gets_to_the_pose_and_its_script_says_so) {
  const URArm& arm = ur_arm("ur10e");
  const CollisionChecker checker = floor_only(arm);
  const Pose T = out_front(0.7, 0.2, 0.5);
  const JointMove m = plan_joint_move(arm, kHome, T, checker);
  ASSERT_TRUE(m.ok()) << m.problems.front();
  EXPECT_LT((forward_kinematics(arm, m.to).matrix() - T.matrix()).norm(), 1e-9);
  EXPECT_GT(m.duration_s, 0);
  EXPECT_GT(m.min_clearance.distance_m, 0.02);
  EXPECT_LE(m.max_tcp_speed_m_s, 1.0);
  const std::string script = joint_move_script({m}, {}, "go");
  EXPECT_EQ(script.rfind("def go():\n  movej([", 0), 0u) << script;
  EXPECT_NE(script.find("a=1.000, v=0.500)\nend\n"), std::string::npos) << script;
}

TEST(JointMove, each_unsafe_move_is_refused_with_what_to_change) {
  const URArm& arm = ur_arm("ur10e");
  const CollisionChecker checker = floor_only(arm);
  EXPECT_TRUE(mentions(plan_joint_move(arm, kHome, out_front(3, 0, 0.5), checker), "out of the"));
  // The display (10 mm thick, on the flange pointing down) pushed into the table.
  EXPECT_TRUE(mentions(plan_joint_move(arm, kHome, out_front(0.7, 0.2, 0.005), checker), "floor"));
  JointMoveOptions fast;
  fast.speed_rad_s = 3.2;
  EXPECT_TRUE(
      mentions(plan_joint_move(arm, kHome, out_front(0.7, 0.2, 0.5), checker, fast), "rated"));
  fast.speed_rad_s = 2.0;
  EXPECT_TRUE(mentions(plan_joint_move(arm, kHome, out_front(0.9, -0.6, 0.3), checker, fast),
                       "lower --speed"));
  // Straight above the base: the shoulder singularity.
  // Wrist 2 at 1 degree: wrist 1's and wrist 3's axes nearly aligned, on every branch.
  const Pose wrist = forward_kinematics(arm, Joints{0.3, -1.2, 1.4, -1.7, 0.0175, 0.5});
  const JointMove near = plan_joint_move(arm, kHome, wrist, checker);
  EXPECT_TRUE(mentions(near, "singularity")) << (near.ok() ? "" : near.problems.front());
}

}  // namespace
}  // namespace lightpaint
