#pragma once
// camera.json, samples.json and handeye.json (docs/calibration-files.md). Lengths in the files:
// metres for transforms and robot poses (as UR reports them), millimetres for board sizes.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/calibration/camera_calibration.hpp"
#include "lightpaint/calibration/hand_eye.hpp"
#include "lightpaint/calibration/studio.hpp"

namespace lightpaint {

/// Reads camera.json; throws InputError naming the file and the field.
CameraModel read_camera_file(const std::filesystem::path& path);
/// The camera of a camera.json object (image_size, K, dist), e.g. embedded in another file;
/// `where` names it in errors.
CameraModel camera_from_json(const nlohmann::json& j, const std::string& where);
/// The camera.json object of a model.
nlohmann::json camera_model_json(const CameraModel& camera);
/// camera.json text for a calibration (the model plus its RMS and per-view report).
std::string camera_to_json(const CameraCalibration& calibration, const Board& board);
/// The calibration for people: views used, RMS, the intrinsics and distortion, each view's error
/// or why it was rejected.
std::string camera_calibration_text(const CameraCalibration& calibration);

/// camera.json text for a bare model (e.g. the studio's ground truth).
std::string camera_model_to_json(const CameraModel& camera);

/// The camera's calibration from photographs of the chessboard (corners found in each, a view
/// without the board rejected with the reason). Throws InputError when an image cannot be read or
/// its size differs from the first's, and as calibrate_camera() does. `progress(done, total)`
/// after each image.
CameraCalibration calibrate_camera_from_images(
    const std::vector<std::filesystem::path>& images, const Board& board,
    const CameraCalibrationOptions& options = {},
    const std::function<void(std::size_t, std::size_t)>& progress = {});

/// A display's chessboard pattern as `lightpaint calibrate pattern --json` prints it: the display
/// (name, width_px, height_px), cols, rows, square_px, square_mm, square_y_mm, first_corner_px,
/// The pattern for people: its corners and squares, where its first corner is, and how to show
/// it, with `board_json` (the "board" entry of pattern_to_json) to put in samples.json.
std::string pattern_text(const Pattern& pattern, const std::string& board_json);

/// origin_display_mm, and the `board` object samples.json takes.
std::string pattern_to_json(const Pattern& pattern, const DisplaySpec& display);

/// poses.json: the setup, the robot's flange poses (UR [x, y, z, rx, ry, rz], metres, radians,
/// under robot_poses_m) and what `calibrate poses` was told, so `calibrate capture` can check
/// each move against the cell: the rough fixed and mounted poses, the display and its board.
struct PosesFile {
  Setup setup = Setup::display_on_robot;
  std::vector<Pose> poses;
  std::optional<Pose> T_base_fixed_guess, T_ee_mounted_guess;  ///< as calibrate poses' flags
  std::string display;  ///< the display showing the board (a preset name or WxH mm); may be empty
  int cols = 9, rows = 6;
};
std::string poses_to_json(const PosesFile& poses);
/// Reads poses.json; throws InputError naming the file and the field.
PosesFile read_poses_file(const std::filesystem::path& path);

/// One entry of samples.json: the robot pose and the image or the corners.
struct SampleEntry {
  URPose robot_pose{};
  std::optional<std::filesystem::path> image;  ///< resolved against the samples file's folder
  std::optional<std::vector<Vec2d>> corners;
};

struct SamplesFile {
  Setup setup = Setup::display_on_robot;
  Board board;
  std::vector<SampleEntry> samples;
};

/// Reads samples.json. Throws InputError naming the file, the sample and the field: missing or
/// mistyped fields, a robot pose in millimetres or degrees, a board size in metres, a corner
/// count that does not match the board, an entry with neither image nor corners.
SamplesFile read_samples(const std::filesystem::path& path);
/// samples.json text; image paths are written relative to `folder` when under it.
std::string samples_to_json(const SamplesFile& samples, const std::filesystem::path& folder);

/// The hand-eye samples of a file: corners as given, or found in the images (a sample whose board
/// is not found keeps no corners, and calibrate_hand_eye() reports it). Throws InputError when an
/// image cannot be read or its size is not the camera's.
/// `progress` (optional) is told after each sample: (done, total).
std::vector<HandEyeSample> load_hand_eye_samples(
    const SamplesFile& file, const CameraModel& camera, const std::string& file_name,
    const std::function<void(std::size_t, std::size_t)>& progress = {});

/// What the robot program and the preview need from handeye.json.
struct HandEyeFile {
  Setup setup = Setup::display_on_robot;
  Pose T_ee_mounted = Pose::Identity();  ///< T_ee_display or T_ee_camera
  Pose T_base_fixed = Pose::Identity();  ///< T_base_camera or T_base_display
  bool in_display_frame = true;          ///< false: the board's frame stands for the display's
};
/// Reads handeye.json; throws InputError naming the file and field for anything malformed.
HandEyeFile read_hand_eye_file(const std::filesystem::path& path);

/// The hand-eye result for people: the setup and `method`, samples and motions used, RMS, both
/// transforms (mm, rotation vector) with their uncertainty, rejected samples, warnings.
std::string hand_eye_text(const HandEyeResult& result, Setup setup, const std::string& method);

/// A transform as ROS and MoveIt take it: translation (metres) and unit quaternion (x, y, z, w;
/// w >= 0), and URDF's fixed-axis roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll)).
struct RosTransform {
  Vec3d translation_m = Vec3d::Zero();
  Eigen::Vector4d quaternion_xyzw{0, 0, 0, 1};
  Vec3d rpy = Vec3d::Zero();
};
RosTransform ros_transform(const Pose& T);
/// The ROS frame names of a setup's transforms: (parent, child) of the mounted one (tool0 to
/// display, or tool0 to camera_optical_frame) and of the fixed one (base to camera_optical_frame,
/// or base to display). UR's ROS driver names the flange tool0 and the controller's base base.
std::pair<std::pair<std::string, std::string>, std::pair<std::string, std::string>> ros_frames(
    Setup setup);
/// `ros2 run tf2_ros static_transform_publisher ...` (ROS 2's named arguments) for T from
/// `parent` to `child`.
std::string static_transform_publisher(const Pose& T, const std::string& parent,
                                       const std::string& child);
/// A URDF fixed <joint> from `parent` to `child` at T.
std::string urdf_joint(const Pose& T, const std::string& parent, const std::string& child);

/// handeye.json text (docs/calibration-files.md), with each transform also as ROS takes it
/// ("ros": translation_m, quaternion_xyzw, rpy, parent, child, static_transform_publisher,
/// urdf_joint).
std::string hand_eye_to_json(const HandEyeResult& result, const Board& board);

/// The ground truth of a studio scene (truth.json).
std::string studio_truth_to_json(const StudioScene& scene);
/// The cell of a truth.json (setup, camera, board, display, the mounted and fixed transforms),
/// as a scene without poses: what a virtual camera needs to photograph the board for any robot
/// pose (studio_view_at). Throws InputError naming the file and the field.
StudioScene read_studio_truth(const std::filesystem::path& path);

/// Writes a studio scene to `folder` (made if missing) as a calibration run would leave it:
/// samples.json with the robot poses and a photograph per pose (view01.png, ...; with
/// `corner_sets`, the corners in the file instead), camera.json (the true intrinsics) and
/// truth.json. `seed` makes the photographs' noise. `progress(done, total)` after each pose.
void write_studio_folder(const StudioScene& scene, const std::filesystem::path& folder,
                         bool corner_sets, std::uint64_t seed,
                         const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace lightpaint
