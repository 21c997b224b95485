#pragma once
// Camera intrinsics and distortion from chessboard views (Zhang's method through OpenCV), with
// per-view errors and the rejection of views that do not fit.
#include <string>
#include <vector>

#include "lightpaint/calibration/camera_model.hpp"
#include "lightpaint/calibration/chessboard.hpp"

namespace lightpaint {

struct CameraCalibrationOptions {
  /// A view whose RMS reprojection error exceeds both `outlier_factor` times the median view's
  /// and `outlier_min_px` is rejected and the calibration redone without it (one at a time, the
  /// worst first).
  double outlier_factor = 3.0;
  double outlier_min_px = 0.5;
  /// The sixth-order radial term k3 is poorly determined by a handful of views and trades off
  /// against k1 and k2; it is fixed at 0 unless asked for.
  bool estimate_k3 = false;
  bool estimate_tangential = true;  ///< p1, p2
};

/// One input view: its name (a file) and its corners, or why it has none.
struct CameraView {
  std::string name;
  Detection detection;
};

struct CameraViewResult {
  std::string name;
  bool used = false;
  double rms_px = 0;   ///< of the used views, against the final model
  std::string reason;  ///< why not used
  Pose T_camera_board = Pose::Identity();
};

struct CameraCalibration {
  CameraModel camera;
  double rms_px = 0;  ///< over every corner of the used views
  std::vector<CameraViewResult> views;
  int views_used = 0;
};

/// Throws InputError when fewer than 3 views have the board, or all are rejected.
CameraCalibration calibrate_camera(const std::vector<CameraView>& views, const Board& board,
                                   int image_width, int image_height,
                                   const CameraCalibrationOptions& options = {});

/// The board's pose from its corners for a known camera (OpenCV's solvePnP: IPPE start, then
/// iterative refinement), and the RMS reprojection error of that pose, pixels.
Pose board_pose(const CameraModel& camera, const Board& board, const std::vector<Vec2d>& corners,
                double* rms_px = nullptr);

}  // namespace lightpaint
