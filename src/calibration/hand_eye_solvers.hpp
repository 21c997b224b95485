#pragma once
// The solvers behind hand_eye.hpp, on one uniform chain: A_i * X * C_i = Y for every sample i.
//   display-on-robot: A_i = T_base_ee_i, X = T_ee_board,  C_i = T_board_camera_i, Y = T_base_camera
//   camera-on-robot:  A_i = T_base_ee_i, X = T_ee_camera, C_i = T_camera_board_i, Y = T_base_board
#include <Eigen/Core>
#include <vector>

#include "lightpaint/calibration/hand_eye.hpp"

namespace lightpaint::detail {

struct Chain {
  std::vector<Pose> A, C;
};

struct XY {
  Pose X = Pose::Identity(), Y = Pose::Identity();
};

/// OpenCV's calibrateHandEye (tsai, park, horaud, andreff, daniilidis) for X, Y from mean_y().
XY opencv_hand_eye(const Chain& chain, HandEyeMethod method);
/// OpenCV's calibrateRobotWorldHandEye (shah, li) for both.
XY opencv_robot_world(const Chain& chain, HandEyeMethod method);
/// A linear closed form for both transforms at once (rotation from the null space of the stacked
/// Kronecker equations R_Ai R_X R_Ci = R_Y, then translations by least squares): it needs no pair
/// selection, so small or half-turn motions cannot make it unstable.
XY linear_closed_form(const Chain& chain);
/// The Y that best fits a known X: rotations averaged (chordal mean), translations averaged.
Pose mean_y(const Chain& chain, const Pose& X);

// --- Ceres (hand_eye_ceres.cpp) -----------------------------------------------------------------

/// The paper's Eq. 2: X as three Euler angles and a translation, Levenberg-Marquardt on
/// sum_{i<j} ||A_i X C_i - A_j X C_j||_F^2. Returns X and the 6x6 covariance (rotation,
/// translation) scaled by the residual variance.
Pose refine_paper(const Chain& chain, const Pose& X0, Eigen::Matrix<double, 6, 6>* covariance);

/// Levenberg-Marquardt on both transforms' chain residuals log(Y^-1 A_i X C_i) (rotation in
/// radians, translation in units of `translation_scale_m` per radian).
XY refine_chain(const Chain& chain, const XY& start, double translation_scale_m);

struct BundleProblem {
  Setup setup = Setup::display_on_robot;
  const CameraModel* camera = nullptr;
  std::vector<Vec3d> board_points;
  std::vector<Pose> T_base_ee;
  std::vector<const std::vector<Vec2d>*> corners;
  double corner_sigma_px = 1;  ///< the corners are whitened by this
  double huber_sigmas = 3;
  double robot_rotation_sigma_rad = 0;  ///< 0: robot poses exact
  double robot_translation_sigma_m = 0;
};

struct BundleSolution {
  XY xy;
  std::vector<double> sample_rms_px;
  double sum_squared_px = 0;
  int residual_count = 0;
  /// Covariances of (rotation in the local frame, translation) of X and Y, 6x6 each; valid when
  /// covariance_ok.
  Eigen::Matrix<double, 6, 6> cov_X, cov_Y;
  bool covariance_ok = false;
};

/// Minimises the corners' reprojection error over X and Y (and each robot pose's small error when
/// its sigmas are > 0), from `start`.
BundleSolution bundle_adjust(const BundleProblem& problem, const XY& start, bool covariance);

/// The reprojection errors of every sample for a given X, Y (robot poses as given).
std::vector<double> reprojection_rms(const BundleProblem& problem, const XY& xy);

}  // namespace lightpaint::detail
