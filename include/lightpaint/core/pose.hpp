#pragma once
// The one pose type of lightpaint, and its conversions at the edges (architecture: "Frames",
// "Robot poses at the boundary").
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string>

namespace lightpaint {

/// A rigid transform T_a_b: maps coordinates in frame b into frame a (metres).
using Pose = Eigen::Isometry3d;

/// UR's [x, y, z, rx, ry, rz]: metres and a rotation vector (axis times angle, radians).
using URPose = std::array<double, 6>;

Pose pose_from_ur(const URPose& p);
URPose ur_from_pose(const Pose& T);

/// Exp of a rotation vector (axis times angle) and its inverse; the angle is in [0, pi].
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& rotation_vector);
Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& R);

/// The angle of the rotation R_a^T R_b, radians.
double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

/// 16 numbers, row-major, as calibration and plan files store a 4x4 transform.
std::array<double, 16> row_major(const Pose& T);
/// From 16 row-major numbers; throws InputError naming `what` when the last row is not 0 0 0 1 or
/// the rotation part is not orthonormal with determinant +1 (to 1e-6).
Pose pose_from_row_major(std::span<const double> m, const std::string& what);

/// The nearest rotation (in the Frobenius sense) to a 3x3 matrix, by SVD.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M);

/// The pose a fraction t of the way from a to b: translation linearly, rotation along the
/// shortest great arc (slerp). t outside [0, 1] extrapolates.
Pose interpolate(const Pose& a, const Pose& b, double t);

}  // namespace lightpaint
