#pragma once
// Kinetic photography (the paper's §3.4 and §4.2): the display stands still and the robot moves
// the camera, so that at every instant the camera sees the fixed display as a fixed camera (the
// virtual camera) would see the moving display of the same plan's light painting:
//   T_base_camera(s) = T_base_display · T_model_display(s)⁻¹ · T_model_camera.
// From a plan for the fixed display, plan_kinetic() chooses the virtual viewpoint (or checks the
// one asked for) so that the arm can follow the camera's path, the whole display stays inside the
// camera's image with a margin at every lit station, the camera keeps its distance from the
// screen and faces its lit side. What `lightpaint kinetic` runs; the kinetic file it writes
// (kinetic.json, docs/kinetic.md) is what `program`, `preview` and `live` take.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/calibration/camera_model.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/camera.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

struct PhotoOptions;

/// The cell of a kinetic shoot: the fixed display, the camera on the flange and its lens.
struct KineticRig {
  Pose T_base_display = Pose::Identity();  ///< the display's centre and frame (architecture.md)
  Pose T_ee_camera = Pose::Identity();     ///< the camera (OpenCV frame) on the flange
  CameraModel camera;                      ///< its intrinsics (and distortion, for the preview)
  std::vector<NamedBox> obstacles;         ///< boxes in the base frame the arm keeps clear of
  std::string source;                      ///< where the rig came from, for messages and files
};

/// The README's kinetic rig (and the demo's): the 50" TV standing upright 2.4 m in front of the
/// arm, its centre 1 m up, its screen facing the arm (display x = -y, y = -z, z = +x of the base).
Pose kinetic_studio_display();

/// The camera's mount when none is calibrated or given: the optical centre 250 mm out along the
/// flange's axis, looking along it: the camera's body (robot/collision.hpp, 140 mm behind the
/// optical centre) then keeps 110 mm from the flange and clear of the wrist's links (at 150 mm it
/// came within 4 mm of wrist 2).
Pose default_camera_mount();

/// The rig from a camera-on-robot calibration (handeye.json: T_ee_camera and the display's
/// T_base_fixed) or from a given display pose and camera mount, with the lens. Throws InputError
/// for a display-on-robot calibration (that is light painting: plan, program) or both or neither
/// of a calibration and a display pose.
KineticRig kinetic_rig(const std::filesystem::path& handeye,
                       const std::optional<Pose>& display_pose,
                       const std::optional<Pose>& camera_mount, const CameraModel& camera);

/// The lens: camera.json when `camera_file` is given, else a full-frame camera of `image_size`
/// ("WxH") with a `focal_mm` lens. Throws InputError for a bad file, size or focal length.
CameraModel kinetic_lens(const std::string& camera_file, const std::string& image_size,
                         double focal_mm);

struct KineticOptions {
  SweepOptions sweep;                   ///< the arm's limits and the exposure (sweep.exposure_s)
  double fov_margin = 0.03;             ///< the display's corners this far inside the image (of
                                        ///< its width, of its height) at every lit station
  double min_display_distance_m = 0.3;  ///< the camera never nearer any point of the screen
  /// The display seen at most this far from its axis at a lit station: beyond, its light falls
  /// off (render/display_model.hpp). Viewpoints within it are preferred, not required.
  double max_view_angle_deg = 60;
  /// Honour these (each refused, with the nearest viewpoint that works, when the arm cannot
  /// follow it): named views, or a virtual camera pose in the plan's base frame.
  std::vector<View> views;
  double distance_factor = 1;  ///< the views' distance, times their framing distance (1 to 10)
  std::optional<Pose> T_base_camera_virtual;
  int viewpoints = 1;              ///< without views or a pose: how many, well spread (Figure 11)
  double min_separation_deg = 30;  ///< between those viewpoints' directions
  double search_hz = 50;           ///< the quick check's rate; the chosen are checked at the full
  std::function<void(int done, int total)> progress;
};

/// How a viewpoint's camera path looks, before the arm is asked.
struct KineticFigures {
  double distance_m = 0;         ///< virtual camera from the model's centre
  double path_length_m = 0;      ///< the camera's whole path (run-up and run-out included)
  double lit_path_length_m = 0;  ///< during the exposure
  double lit_speed_m_s = 0;      ///< lit_path_length / exposure
  double min_fov_margin = 0;     ///< smallest margin of the display's corners, of the image
  double min_display_distance_m = 0;
  double largest_view_angle_deg = 0;  ///< the screen's centre and corners, lit stations
};

struct KineticViewpoint {
  std::string name;  ///< "three-quarter", "virtual pose", or "yaw 30, pitch 15, 1.15x"
  Viewpoint viewpoint;
  Pose T_model_camera = Pose::Identity();
  Pose T_base_camera_virtual = Pose::Identity();  ///< the same in the plan's base frame
  KineticFigures figures;
  Sweep sweep;                        ///< the camera's sweep, at the full rate when feasible
  std::vector<std::string> problems;  ///< the view's own (field of view, distance), then the arm's
  bool feasible() const { return problems.empty(); }
};

struct KineticPlan {
  std::vector<KineticViewpoint> viewpoints;  ///< the chosen, in the order asked (best first)
  int candidates = 0;                        ///< viewpoints considered
  int view_feasible = 0;  ///< of them, with the display in view and at its distance
  int arm_checked = 0;    ///< checked with the arm
  int asked = 0;          ///< viewpoints asked for (KineticOptions::viewpoints, or the views)
  double exposure_s = 0;
  double seconds = 0;
};

/// The camera's path and figures of a virtual camera at T_model_camera (the lens: rig.camera);
/// `problems` gets what breaks the view's rules (display out of the image, too near, behind).
KineticFigures kinetic_figures(const PlanFile& plan, const KineticRig& rig,
                               const Pose& T_model_camera, const KineticOptions& options,
                               std::vector<std::string>* problems = nullptr);

/// Chooses (or checks) the viewpoints of a kinetic shoot of `plan` (its model `scaled_model`, in
/// metres) with `rig` on `arm`. Throws InputError, with the nearest viewpoint that works when
/// there is one, when a view or pose asked for cannot be shot, or when no viewpoint can; and for
/// a plan without lit stations.
KineticPlan plan_kinetic(const URArm& arm, const PlanFile& plan, const Mesh& scaled_model,
                         const KineticRig& rig, const KineticOptions& options);

/// kinetic.json: what program, preview and live need.
struct KineticFile {
  std::filesystem::path plan_path;  ///< as recorded, resolved when read
  PlanFile plan;
  std::string robot;
  double exposure_s = 0, floor_m = 0, clearance_m = 0.02;
  /// The arm's limits the viewpoint was checked with (SweepOptions').
  double max_tcp_speed_m_s = 1.0, max_joint_accel_rad_s2 = 4.0, max_joint_speed_fraction = 0.9;
  KineticRig rig;
  struct Virtual {
    std::string name;
    Pose T_model_camera;  ///< the virtual camera
  };
  std::vector<Virtual> viewpoints;
};

/// kinetic.json text (docs/kinetic.md): the plan file, the robot, the rig, and the viewpoints with
/// their figures.
std::string kinetic_to_json(const KineticPlan& kinetic, const KineticRig& rig,
                            const std::string& plan_path, const std::string& robot,
                            const SweepOptions& sweep);
/// True when `path` is a kinetic file (read as JSON, its "format"); false for anything else.
bool is_kinetic_file(const std::filesystem::path& path);
/// Reads kinetic.json and its plan (the recorded path, else beside the kinetic file). Throws
/// InputError naming the file and field.
KineticFile read_kinetic(const std::filesystem::path& path);

/// The robot's sweep input for viewpoint `index` (0-based) of a kinetic file. Throws InputError
/// for an index out of range.
SweepInput kinetic_sweep_input(const KineticFile& kinetic, std::size_t index);
/// The virtual camera of viewpoint `index` in the plan's base frame.
Pose kinetic_virtual_camera(const KineticFile& kinetic, std::size_t index);
/// The preview of viewpoint `index`: the camera is the rig's lens at the virtual camera, and a
/// pose log of the moving camera (base frame, as sim-robot or the arm records it) becomes what
/// it stands for, the display poses of the equivalent light painting (kinetic_content_pose).
void kinetic_photo_options(const KineticFile& kinetic, std::size_t index, PhotoOptions& options);

/// The figures as `lightpaint kinetic --json` prints them, and for people.
nlohmann::json kinetic_json(const KineticPlan& kinetic, const URArm& arm);
std::string kinetic_summary_text(const KineticPlan& kinetic, const URArm& arm);

}  // namespace lightpaint
