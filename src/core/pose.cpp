#include "lightpaint/core/pose.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& R) {
  // Eigen's AngleAxis goes through a quaternion, which stays accurate near 0 and near pi.
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > M_PI) {
    angle = 2 * M_PI - angle;
    axis = -axis;
  }
  return axis * angle;
}

Pose pose_from_ur(const URPose& p) {
  Pose T = Pose::Identity();
  T.linear() = rotation_from_vector({p[3], p[4], p[5]});
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return T;
}

URPose ur_from_pose(const Pose& T) {
  const Eigen::Vector3d r = vector_from_rotation(T.linear());
  const Eigen::Vector3d t = T.translation();
  return {t.x(), t.y(), t.z(), r.x(), r.y(), r.z()};
}

double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return vector_from_rotation(R_a.transpose() * R_b).norm();
}

std::array<double, 16> row_major(const Pose& T) {
  std::array<double, 16> m{};
  const Eigen::Matrix4d& M = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[static_cast<std::size_t>(r * 4 + c)] = M(r, c);
  return m;
}

Pose pose_from_row_major(std::span<const double> m, const std::string& what) {
  if (m.size() != 16)
    throw InputError(what + ": a transform needs 16 numbers (4x4, row-major), got " +
                     std::to_string(m.size()));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = m[static_cast<std::size_t>(r * 4 + c)];
  if (!M.allFinite()) throw InputError(what + ": the transform has a non-finite number");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(what + ": the last row of a rigid transform must be 0 0 0 1");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0)
    throw InputError(what +
                     ": the rotation part is not a rotation (orthonormal, determinant +1); "
                     "write it with at least 7 significant digits");
  Pose T = Pose::Identity();
  T.linear() = nearest_rotation(R);
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Pose interpolate(const Pose& a, const Pose& b, double t) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  Pose out = Pose::Identity();
  if (t >= 0 && t <= 1) {
    out.linear() = qa.slerp(t, qb).toRotationMatrix();
  } else {
    // Eigen's slerp clamps nothing but is meant for [0, 1]: extrapolate by the relative rotation.
    const Eigen::AngleAxisd rel(a.linear().transpose() * b.linear());
    out.linear() = a.linear() * Eigen::AngleAxisd(rel.angle() * t, rel.axis()).toRotationMatrix();
  }
  out.translation() = (1 - t) * a.translation() + t * b.translation();
  return out;
}

}  // namespace lightpaint
