#pragma once
// A calibration run captured by the robot (lightpaint calibrate capture): the arm moved through
// the suggested poses (URScript over the secondary interface, each move checked first: reach,
// joint limits, singularities, collisions), left to settle (RTDE), its flange pose recorded, a
// photograph taken by a camera source, and DIR/samples.json written after every pose, so a run
// cut off resumes where it stopped.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/seconds.hpp"
#include "lightpaint/robot/joint_move.hpp"

namespace lightpaint {

/// What a camera source knows of the shot it takes.
struct ShotContext {
  std::size_t index = 0;              ///< the pose's place in poses.json, from 0
  Pose T_base_ee = Pose::Identity();  ///< the flange where the robot reports it
};

/// Takes a photograph and writes it to a file (PNG, or what the camera gives: JPEG...).
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  /// Writes the photograph to `out` (its extension as `extension()` says). Throws Error (or
  /// InputError for a source that cannot work at all) saying what went wrong.
  virtual void shoot(const std::filesystem::path& out, const ShotContext& shot) = 0;
  /// The file extension of what it writes, with the dot (".png").
  virtual std::string extension() const { return ".png"; }
  virtual std::string describe() const = 0;
};

/// A camera source from its description:
///   virtual:TRUTH.json        the studio of `calibrate studio` photographs its board for the pose
///                             the robot reports (the robot's true pose off it by UR's
///                             repeatability: 0.05 deg and 0.1 mm per axis, seeded by the shot)
///   v4l2:/dev/video0 | v4l2:0 a V4L2/UVC camera through OpenCV's VideoCapture
///   gphoto2 | gphoto2:PORT    a DSLR through libgphoto2 (the first camera found, or the one on
///                             PORT, e.g. usb:001,004)
///   command:CMD               a shell command that writes the photograph to {out} (its path),
///                             e.g. "command:gphoto2 --capture-image-and-download --filename {out}"
/// Throws InputError for an unknown kind, a missing truth file, a camera that cannot be opened.
std::unique_ptr<CameraSource> open_camera_source(const std::string& description);

struct CaptureOptions {
  std::string host = "127.0.0.1";  ///< the controller
  std::uint16_t rtde_port = 30004, script_port = 30002, dashboard_port = 29999;
  std::string arm = "ur10e";  ///< for the moves' checks
  std::filesystem::path poses_file;
  std::filesystem::path out;  ///< the run's folder: view01.png..., samples.json, capture.json
  /// The board the display shows, and the display (its body is checked against the arm);
  /// from poses.json when empty.
  std::string display;
  double floor_m = 0;  ///< the table's height in the base frame
  JointMoveOptions move;
  double settle_s = 0.5;  ///< the arm at rest this long before the shot
  double reach_tolerance_mm = 1, reach_tolerance_deg = 0.1;
  Seconds move_timeout{60};
  bool restart = false;  ///< start over instead of resuming a run in `out`
  const std::atomic<bool>* stop = nullptr;
  /// After each pose: (poses done, poses, what happened to this one).
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
};

struct CaptureResult {
  std::size_t poses = 0;
  std::size_t captured = 0;  ///< photographs in samples.json, this run and before
  std::size_t resumed = 0;   ///< of them, taken by an earlier run
  struct Skipped {
    std::size_t index = 0;
    std::string reason;
  };
  std::vector<Skipped> skipped;
  std::filesystem::path samples;
  double seconds = 0;
};

/// For each pose of `poses`, why the arm cannot hold it (empty when it can): out of reach, past a
/// joint limit, near a singularity, or the arm, the display (camera) and the cell (the fixed
/// camera and its tripod, or the fixed display, as poses.json's guesses place them; the floor)
/// closer than the clearance at the pose itself. `calibrate poses --arm` keeps only poses the
/// arm can hold; the moves between them are checked again by the capture.
std::vector<std::string> pose_problems(const URArm& arm, const PosesFile& poses,
                                       const DisplaySpec& display, double floor_m,
                                       const JointMoveOptions& options = {});

/// Keeps in `poses` the first `count` poses the arm can hold (pose_problems), in order, and
/// returns how many before them it left out. Throws InputError, naming the first problem, when
/// fewer than `count` can be held.
std::size_t keep_holdable_poses(const URArm& arm, PosesFile& poses, const DisplaySpec& display,
                                double floor_m, std::size_t count,
                                const JointMoveOptions& options = {});

/// The run. Throws InputError for bad input (poses file, a run in `out` of other poses, too few
/// poses left to calibrate), Error when the robot cannot be reached, stops protectively, does not
/// settle, or the camera fails; samples.json holds every shot taken before.
CaptureResult run_capture(const CaptureOptions& options, CameraSource& camera);

/// `calibrate capture --json`: poses, captured, resumed, skipped [{index, reason}], samples.
nlohmann::json capture_json(const CaptureResult& result);

}  // namespace lightpaint
