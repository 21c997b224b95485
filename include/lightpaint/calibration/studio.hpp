#pragma once
// A synthetic studio: calibration scenes with a known answer, the photographs a camera would
// take of the display's chessboard in them, and robot poses that make a good calibration run.
#include <cstdint>
#include <optional>
#include <vector>

#include "lightpaint/calibration/camera_model.hpp"
#include "lightpaint/calibration/chessboard.hpp"
#include "lightpaint/calibration/hand_eye.hpp"
#include "lightpaint/core/display_spec.hpp"
#include "lightpaint/core/image.hpp"
#include "lightpaint/core/pose.hpp"

namespace lightpaint {

struct StudioOptions {
  Setup setup = Setup::display_on_robot;
  int poses = 20;
  CameraModel camera = ideal_camera(1920, 1080, 1400);
  /// The board: 9 x 6 inner corners of 25 mm, unless `display` is set, when it is that display's
  /// `calibrate pattern` board (placed on the display).
  Board board;
  std::optional<DisplaySpec> display;
  double min_distance_m = 0.5;  ///< board centre from the camera
  double max_distance_m = 1.5;
  double min_tilt_deg = 10;  ///< each view turned from facing the camera, about a random axis
  double max_tilt_deg = 40;
  double corner_noise_px = 0.3;            ///< Gaussian, per coordinate
  double robot_rotation_noise_deg = 0.05;  ///< per axis, in the tool frame (UR repeatability)
  double robot_translation_noise_mm = 0.1;
  std::uint64_t seed = 1;
  /// The cell as it stands, instead of at random: the mounted device on the flange (T_ee_display
  /// or T_ee_camera) and the fixed one in the base frame (T_base_camera or T_base_display), in
  /// the display's frame when `display` is set (as the calibration reports them).
  std::optional<Pose> T_ee_mounted, T_base_fixed;
};

/// Ground truth and measurements of one scene. The mounted transform is for the board frame.
struct StudioScene {
  Setup setup = Setup::display_on_robot;
  CameraModel camera;
  Board board;
  std::optional<DisplaySpec> display;
  Pose T_ee_board_or_camera = Pose::Identity();           ///< X: T_ee_board or T_ee_camera
  Pose T_base_fixed = Pose::Identity();                   ///< Y: T_base_camera or T_base_board
  std::vector<Pose> T_camera_board;                       ///< true, per pose
  std::vector<Pose> T_base_ee_true, T_base_ee;            ///< true, and as the robot reports it
  std::vector<std::vector<Vec2d>> corners_true, corners;  ///< exact, and with noise

  /// The samples a calibration receives (measured poses and noisy corners).
  std::vector<HandEyeSample> samples() const;
  /// The true mounted and fixed transforms in the frames calibrate_hand_eye() reports them.
  Pose true_mounted() const;
  Pose true_fixed() const;
};

/// A random scene after the reference's protocol (docs/calibration.md): random camera and mount,
/// the board 0.5-1.5 m from the camera anywhere in its central field of view, each view turned
/// 10-40 degrees about a random axis, every corner inside the image. Deterministic in the seed.
StudioScene make_studio_scene(const StudioOptions& options);

struct RenderOptions {
  double blur_sigma_px = 0.7;      ///< optics (Gaussian)
  double noise_sigma = 2.0;        ///< sensor noise, grey levels of 255
  double white = 230, black = 25;  ///< the display's white and black as the camera records them
  double background = 8;           ///< the dark studio beyond the display
  int supersample = 3;             ///< per axis, for anti-aliased edges
};

/// The photograph of view i (8-bit grey in RGBA): the display's chessboard in perspective, with
/// distortion, blur and noise; the white margin reaches the display's edge when the display is
/// known, else one square around the board.
Image render_studio_view(const StudioScene& scene, std::size_t i, const RenderOptions& options = {},
                         std::uint64_t noise_seed = 1);

/// The photograph the cell's camera takes with the robot's flange at T_base_ee (the cell's
/// setup, camera, board, display and transforms; its poses unused): what a virtual camera sees
/// (calibrate capture's `virtual:` source). The board's pose in the camera goes to
/// `T_camera_board` when given.
Image studio_view_at(const StudioScene& cell, const Pose& T_base_ee,
                     const RenderOptions& options = {}, std::uint64_t noise_seed = 1,
                     Pose* T_camera_board = nullptr);

/// Robot poses for a calibration run from rough guesses of where the camera (or display) stands
/// and how the display (or camera) is mounted: the board in view, well inside the image, turned
/// about well-spread axes by 15-35 degrees, at distances spread over [near, far].
std::vector<Pose> suggest_calibration_poses(Setup setup, const CameraModel& camera,
                                            const Board& board, const Pose& T_base_fixed_guess,
                                            const Pose& T_ee_mounted_guess, int count,
                                            double near_m, double far_m);

}  // namespace lightpaint
