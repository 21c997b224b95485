#pragma once
// Hand-eye and robot-world calibration (the paper's §3.1 and §3.4): where the display (or the
// camera) sits on the robot's flange, and where the fixed camera (or display) stands in the base.
//
// Every setup is one chain per robot pose i, with A_i = T_base_ee_i and the board's pose in the
// camera B_i = T_camera_board_i:
//   display-on-robot (light painting):   A_i * T_ee_board  = T_base_camera * B_i
//   camera-on-robot (kinetic photography): A_i * T_ee_camera * B_i = T_base_board
// docs/calibration.md says which method to use and what each reaches.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lightpaint/calibration/camera_model.hpp"
#include "lightpaint/calibration/chessboard.hpp"
#include "lightpaint/core/pose.hpp"

namespace lightpaint {

enum class Setup { display_on_robot, camera_on_robot };

enum class HandEyeMethod {
  bundle,  ///< default: closed-form start, then the corners' reprojection error (maximum
           ///< likelihood)
  paper,   ///< the paper's Eq. 2: Tsai start, Levenberg-Marquardt on the pairwise objective
  tsai,
  park,
  horaud,
  andreff,
  daniilidis,  ///< OpenCV's calibrateHandEye closed forms
  shah,
  li,  ///< OpenCV's calibrateRobotWorldHandEye closed forms
};

std::string_view to_string(Setup setup);
std::string_view to_string(HandEyeMethod method);
/// Throw InputError listing the accepted names.
Setup parse_setup(std::string_view name);
HandEyeMethod parse_hand_eye_method(std::string_view name);
/// Every method, the default first.
std::vector<HandEyeMethod> all_hand_eye_methods();

/// What the program solves for, by setup: {"T_ee_display", "T_base_camera"} or
/// {"T_ee_camera", "T_base_display"}.
std::pair<std::string, std::string> transform_names(Setup setup);

/// One robot pose and the board's corners the camera saw there (cols x rows, OpenCV's order).
struct HandEyeSample {
  std::string name;
  Pose T_base_ee = Pose::Identity();
  std::vector<Vec2d> corners;
};

struct HandEyeOptions {
  HandEyeMethod method = HandEyeMethod::bundle;
  /// Bundle: a sample whose RMS reprojection error exceeds both `outlier_factor` times the median
  /// sample's and `outlier_min_px` is left out (the worst first, at most a fifth of the samples).
  double outlier_factor = 4.0;
  double outlier_min_px = 1.0;
  /// Bundle: the corners' loss is quadratic up to this many standard deviations, then linear.
  double huber_sigmas = 3.0;
  /// Bundle: the robot's reported poses are not exact either; with these per-axis standard
  /// deviations (UR repeatability) they are estimated with the transforms. 0 takes them as exact.
  double robot_rotation_sigma_deg = 0.05;
  double robot_translation_sigma_mm = 0.1;
  /// Motions smaller than this do not count when checking for two distinct rotation axes.
  double min_motion_deg = 2.0;
  /// The rotation axes of the motions must spread by at least this much.
  double min_axis_spread_deg = 5.0;
};

struct HandEyeSampleResult {
  std::string name;
  bool used = false;
  double rms_px = 0;   ///< reprojection error of its corners through the solved chain
  std::string reason;  ///< why not used
};

struct HandEyeResult {
  Setup setup = Setup::display_on_robot;
  HandEyeMethod method = HandEyeMethod::bundle;
  /// T_ee_display or T_ee_camera. For display-on-robot it is given for the display frame when the
  /// board's placement on the display is known, else for the board frame (in_display_frame).
  Pose T_ee_mounted = Pose::Identity();
  /// T_base_camera or T_base_display (the same rule for the display frame).
  Pose T_base_fixed = Pose::Identity();
  bool in_display_frame = false;
  double rms_px = 0;
  std::vector<HandEyeSampleResult> samples;
  int samples_used = 0;
  int pairs_used = 0;  ///< motions (pairs of poses) with enough rotation to inform the solution
  /// From the covariance at the minimum (bundle and paper; closed forms have none): the square
  /// root of the trace of the rotation (degrees) and translation (millimetres) blocks, for
  /// T_ee_mounted and T_base_fixed.
  std::optional<double> rotation_std_deg[2], translation_std_mm[2];
  double corner_sigma_px = 0;  ///< bundle: the corners' noise estimated from the residuals
  std::vector<std::string> warnings;
};

/// Solves from robot poses and corners. The camera must be calibrated already. Throws InputError
/// for degenerate input: fewer than 3 usable samples, motions without two distinct rotation axes,
/// corners outside the image, robot and camera motions that disagree in size (units).
HandEyeResult calibrate_hand_eye(Setup setup, const Board& board, const CameraModel& camera,
                                 const std::vector<HandEyeSample>& samples,
                                 const HandEyeOptions& options = {});

/// The board pose in the camera at each robot pose, when only poses are known.
struct PoseSample {
  Pose T_base_ee = Pose::Identity();
  Pose T_camera_board = Pose::Identity();
};

/// Solves from poses alone (board frame; no reprojection). `bundle` is then the closed-form start
/// and Levenberg-Marquardt on both transforms' chain residuals. Same checks and errors as above.
HandEyeResult solve_hand_eye_poses(Setup setup, const std::vector<PoseSample>& samples,
                                   HandEyeMethod method, const HandEyeOptions& options = {});

}  // namespace lightpaint
