#pragma once
// The photograph of a plan before the shoot, or of a shoot after it: the long exposure simulated
// (render/exposure.hpp) from a plan file, a camera (calibrated or a preset, placed by a named view
// or a pose) and what the robot and the display did (a pose log, a frame log). What
// `lightpaint preview` and `lightpaint shoot` run; the caller reads and writes the files.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/calibration/camera_model.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/camera.hpp"
#include "lightpaint/render/exposure.hpp"
#include "lightpaint/robot/pose_log.hpp"

namespace lightpaint {

struct PhotoOptions {
  /// The camera's intrinsics and lens distortion; without one, a full-frame camera of
  /// width x height pixels with a focal_mm lens, or the plan's camera's lens (scaled to
  /// width x height when those are given: its field of view kept).
  std::optional<CameraModel> camera;
  int width = 0, height = 0;  ///< 0: the plan camera's size, or 1920 x 1080
  double focal_mm = 50;
  /// Where the camera stands: T_base_camera (z forward), or else a named view of the model, or
  /// else the camera the plan was made for (plan --view, --camera-pose), or else three-quarter.
  /// A named view that is the plan's is the plan's camera (its pose and, unless `camera` is
  /// given, its lens).
  std::optional<Pose> T_base_camera;
  std::optional<View> view;
  /// View compensation (ViewCompensation): on or off; unset, on exactly when the plan was made
  /// for a camera (the live display then compensates for it, and the preview shows what it will).
  std::optional<bool> view_compensation;
  FrameOptions frame;  ///< the display's frames (mode, colour, line width)
  bool occlusion = false, uniform_brightness = false, prerendered = false;
  /// preview_plan() of a kinetic file: which of its viewpoints (0-based). The pose log is then
  /// the moving camera's.
  std::size_t kinetic_viewpoint = 0;
  /// Kinetic photography's rig (kinetic_photo_options() sets it): a frame log's poses are the
  /// moving camera's, each standing for the display pose of the equivalent light painting.
  std::optional<LiveScene::Kinetic> kinetic;
  Seconds latency{0};  ///< the display's lag behind the pose (a pose log's or a plan's)
  double speed_ripple = 0, ripple_hz = 1.5;
  double calib_error_deg = 0, calib_error_mm = 0;  ///< the display's mount off by this
  double contrast = 0, peak_nits = 0;              ///< 0: the display preset's
  double ev = 0;                                   ///< exposure compensation, stops
  bool linear = false;                             ///< also the 16-bit linear photo
  /// What happened: the display's recorded poses (base frame), or a shoot's frame log (the
  /// frames as the live loop drew them, lit when the display reported them; it has the poses).
  std::vector<LoggedPose> pose_log;
  std::vector<FrameRecord> frame_log;
  std::string frame_log_name = "the frame log";  ///< for messages: its file
  std::function<void(std::size_t done, std::size_t total)> progress;
};

struct Photo {
  Image photo, reference;             ///< tone-mapped, through the lens (distorted when calibrated)
  std::vector<std::uint16_t> linear;  ///< RGB, 16 bits, when asked for
  int width = 0, height = 0;
  Pose T_base_camera = Pose::Identity();  ///< where the camera stood
  std::string view;                       ///< the named view, "plan camera (VIEW)" or "camera-pose"
  ExposureFigures figures;
  ShownSweep shown;  ///< with a frame log: what it says was shown
};

/// Throws InputError for options that contradict each other, before anything is loaded: a frame
/// log (what happened) with a pose log, latency, pre-rendering or speed ripple.
void check_photo_options(const PhotoOptions& options, bool has_pose_log, bool has_frame_log);

/// The photo of `plan`, whose model (`model`, in metres: the model file's coordinates times
/// plan.scale) is exposed as the options say. Throws InputError for options that contradict each
/// other (a frame log with a pose log, latency or ripple), a frame log that
/// shows nothing, or a camera that does not see the model.
Photo simulate_photo(const PlanFile& plan, const Mesh& model, const PhotoOptions& options);

/// The photo's figures as the plan predicts them (lightpaint plan): a quick exposure (480 x 270
/// pixels, every k-th lit frame for at most 240, each lit k times as long: the ratios of light
/// are kept) of the frames as the live display draws them by default (contour mode, view-
/// compensated for the plan's camera), from the plan's camera or else the three-quarter view.
/// Its haze says whether the display's black glow will outshine the model.
ExposureFigures predict_photo(const PlanFile& plan, const Mesh& model);

/// A note for the user when the predicted haze exceeds the model's light (what to change), or
/// empty.
std::string haze_note(const ExposureFigures& predicted, const std::string& display_name);

/// predict_photo() for `plan` of `model` (the model file's coordinates, as plan_sweep took it):
/// sets plan.predicted_haze and predicted_silhouette_iou, and adds the haze note when it has one.
void predict_for_plan(Plan& plan, const Mesh& model);

/// The images a preview writes, each when named (.png, atomically): the photo, the shaded
/// reference render, both side by side, and the photo in linear light (16-bit; options.linear
/// must be set for it).
struct PhotoFiles {
  std::filesystem::path photo, reference, compare, linear;
};

/// Throws InputError for a file that is not a .png or whose folder does not exist: checked
/// before anything is simulated, so that a typo costs no time.
void check_photo_files(const PhotoFiles& files);

/// `lightpaint preview` as a call: reads the plan (or a kinetic file: kinetic_photo_options())
/// and its model, simulates the photo as simulate_photo() does, and writes `files`. Throws what
/// they throw, and InputError for a camera given with a kinetic file (it has its own).
Photo preview_plan(const std::filesystem::path& plan_file, const PhotoOptions& options,
                   const PhotoFiles& files);

/// The photo's figures as `lightpaint preview --json` prints them: view (its name, or
/// "camera-pose" for a given pose), camera_pose (x,y,z mm, rx,ry,rz rad), image_size, the
/// options (mode, occlusion, uniform_brightness, kinetic, latency_ms, prerendered, speed_ripple),
/// the exposure's figures (frames, exposure_s, the errors and displacement in mm, coverage, haze,
/// brightness_cv, silhouette_iou, ...), and with a frame log what it says was `shown`.
nlohmann::json photo_json(const Photo& photo, const PhotoOptions& options);
/// The photo's figures for people: frames, view, mode, the errors, coverage, silhouette, haze,
/// and what a frame log said was shown (stalls as a warning).
std::string photo_summary_text(const Photo& photo, const PhotoOptions& options);

}  // namespace lightpaint
