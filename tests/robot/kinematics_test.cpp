#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"
#include "lightpaint/robot/kinematics.hpp"

using namespace lightpaint;

namespace {
constexpr double kPi = std::numbers::pi;

double pose_distance_m(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}
}  // namespace

TEST(Kinematics, known_pose_at_zero_from_the_dh_table) {
  // At q = 0 the UR arm is stretched along -x: x = a2 + a3, y = -(d4 + d6), z = d1 - d5, and the
  // flange looks along -y. UR5: the pendant's well-known (-817.25, -191.45, -5.49) mm.
  for (const URArm& arm : ur_arms()) {
    const Pose T = forward_kinematics(arm, Joints{});
    EXPECT_NEAR(T.translation().x(), arm.a2 + arm.a3, 1e-12) << arm.name;
    EXPECT_NEAR(T.translation().y(), -(arm.d4 + arm.d6), 1e-12) << arm.name;
    EXPECT_NEAR(T.translation().z(), arm.d1 - arm.d5, 1e-12) << arm.name;
    EXPECT_NEAR(T.linear().col(2).y(), -1, 1e-12) << arm.name;
  }
  const Pose T = forward_kinematics(ur_arm("ur5"), Joints{});
  EXPECT_NEAR(T.translation().x() * 1000, -817.25, 1e-9);
  EXPECT_NEAR(T.translation().y() * 1000, -191.45, 1e-9);
  EXPECT_NEAR(T.translation().z() * 1000, -5.491, 1e-9);
  // Shoulder lifted by -90°: the arm points straight up, the flange at z = d1 - a2 - a3 + ... .
  const URArm& ur10 = ur_arm("UR10");
  const Pose U = forward_kinematics(ur10, Joints{0, -kPi / 2, 0, -kPi / 2, 0, 0});
  EXPECT_NEAR(U.translation().z(), ur10.d1 - ur10.a2 - ur10.a3 + ur10.d5, 1e-12);
  EXPECT_NEAR(U.translation().x(), 0, 1e-12);
  EXPECT_NEAR(U.translation().y(), -(ur10.d4 + ur10.d6), 1e-12);
}

TEST(Kinematics, eight_solutions_that_all_reach_the_pose_for_every_arm) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-kPi, kPi);
  for (const URArm& arm : ur_arms()) {
    int eight = 0, found = 0;
    for (int trial = 0; trial < 500; ++trial) {
      Joints q;
      for (double& x : q) x = U(rng);
      const Pose T = forward_kinematics(arm, q);
      const auto sols = inverse_kinematics(arm, T);
      ASSERT_FALSE(sols.empty()) << arm.name;
      bool has_q = false;
      for (const Joints& s : sols) {
        const Pose Ts = forward_kinematics(arm, s);
        EXPECT_LT(pose_distance_m(Ts, T), 1e-9) << arm.name;
        EXPECT_LT(rotation_angle_between(Ts.linear(), T.linear()), 1e-9) << arm.name;
        double d = 0;
        for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(std::remainder(s[i] - q[i], 2 * kPi)));
        has_q = has_q || d < 1e-7;
      }
      EXPECT_TRUE(has_q) << arm.name << ": the state the pose came from is among the solutions";
      found += has_q;
      EXPECT_LE(sols.size(), 8u);
      EXPECT_EQ(sols.size() % 2, 0u) << "the wrist solutions come in pairs";
      eight += sols.size() == 8;
    }
    EXPECT_EQ(found, 500);
    // Where the other shoulder or elbow branch is out of reach there are fewer; in the middle of
    // the workspace all eight exist.
    EXPECT_GT(eight, 250) << arm.name;
    if (arm.reach() > 1.0) {  // UR10, UR10e
      Joints mid{0.3, -1.2, 1.5, -1.9, -1.2, 0.4};
      EXPECT_EQ(inverse_kinematics(arm, forward_kinematics(arm, mid)).size(), 8u) << arm.name;
    }
  }
}

TEST(Kinematics, nearest_inverse_follows_the_branch_without_flips) {
  const URArm& arm = ur_arm("ur10e");
  Joints q{0.3, -1.2, 1.5, -1.9, -1.57, 0.4};
  q[5] += 2 * kPi;  // a wrist 3 turned once: the nearest solution keeps the turn
  const Pose T = forward_kinematics(arm, q);
  Joints out;
  ASSERT_TRUE(nearest_inverse(arm, T, q, out));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(out[i], q[i], 1e-9);
}

TEST(Kinematics, out_of_reach_gives_no_solution) {
  const URArm& arm = ur_arm("ur5e");
  Pose T = Pose::Identity();
  T.translation() = Vec3d(2.0, 0, 0.3);  // beyond the 0.82 m reach
  EXPECT_TRUE(inverse_kinematics(arm, T).empty());
  T.translation() = Vec3d(0.0, 0.0, 0.5);  // wrist centre on the base axis (closer than d4)
  T.linear() = Eigen::Matrix3d::Identity();
  T.translation() += arm.d6 * Vec3d::UnitZ();
  EXPECT_TRUE(inverse_kinematics(arm, T).empty());
}

TEST(Kinematics, singularity_margins_vanish_at_the_singularities) {
  const URArm& arm = ur_arm("ur10");
  const SingularityMargin stretched = singularity_margin(arm, Joints{0, -1, 0, -1, 1, 0});
  EXPECT_NEAR(stretched.elbow_rad, 0, 1e-12);
  const SingularityMargin wrist = singularity_margin(arm, Joints{0, -1, 1, -1, 0, 0});
  EXPECT_NEAR(wrist.wrist_rad, 0, 1e-12);
  EXPECT_NEAR(wrist.normalized(), 0, 1e-12);
  const SingularityMargin good = singularity_margin(arm, Joints{0, -1.2, 1.5, -1.9, -1.57, 0});
  EXPECT_GT(good.normalized(), 0.2);
  EXPECT_THROW(ur_arm("ur11"), InputError);
}
