#include "lightpaint/core/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

TEST(Pose, ur_pose_round_trips_including_near_a_half_turn) {
  for (const URPose& p : {URPose{0.5, -0.2, 0.3, 0.1, -0.2, 0.3}, URPose{0, 0, 0, 0, 0, 0},
                          URPose{1, 2, 3, 0, M_PI - 1e-9, 0}, URPose{0.1, 0.1, 0.1, 1e-12, 0, 0}}) {
    const URPose q = ur_from_pose(pose_from_ur(p));
    for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(q[k], p[k], 1e-9) << k;
  }
}

TEST(Pose, ur_rotation_vector_is_axis_times_angle) {
  const Pose T = pose_from_ur({0, 0, 0, 0, 0, M_PI / 2});
  const Eigen::Vector3d x = T.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x.y(), 1.0, 1e-15);  // a quarter turn about z takes x to y
}

TEST(Pose, row_major_round_trips_and_refuses_non_rigid_matrices) {
  const Pose T = pose_from_ur({0.5, -0.2, 0.3, 0.1, -0.2, 0.3});
  const auto m = row_major(T);
  EXPECT_DOUBLE_EQ(m[3], 0.5);  // translation in the last column
  EXPECT_LT((pose_from_row_major(m, "T").matrix() - T.matrix()).norm(), 1e-15);
  auto scaled = m;
  scaled[0] *= 2;
  EXPECT_THROW(pose_from_row_major(scaled, "T"), InputError);
  auto bad_row = m;
  bad_row[15] = 2;
  EXPECT_THROW(pose_from_row_major(bad_row, "T"), InputError);
  EXPECT_THROW(pose_from_row_major(std::span<const double>(m.data(), 12), "T"), InputError);
}

TEST(Pose, nearest_rotation_of_a_noisy_rotation_is_a_rotation) {
  Eigen::Matrix3d M = pose_from_ur({0, 0, 0, 0.3, 0.2, -0.1}).linear();
  M(0, 1) += 1e-3;
  const Eigen::Matrix3d R = nearest_rotation(M);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
}

}  // namespace
}  // namespace lightpaint
