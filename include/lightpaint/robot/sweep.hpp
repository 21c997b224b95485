#pragma once
// The robot's side of a shoot: from a plan's stations and the calibrated mount to a timed,
// checked motion of the arm (docs/robot.md). The lit part of the path runs at constant speed;
// the robot accelerates on the run-up and stops on the run-out. Everything the arm would do is
// checked (reach, joint limits, joint speed and acceleration, tool speed, singularities, the
// floor) before a program is written; a sweep that fails a check is refused with what to change.
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/core/display_spec.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/station.hpp"
#include "lightpaint/core/types.hpp"
#include "lightpaint/robot/collision.hpp"
#include "lightpaint/robot/kinematics.hpp"

namespace lightpaint {

/// The poses of the moving tool (display, or camera in kinetic mode) along the plan's path, in
/// the robot base frame, by arc length (stations interpolated: translation linearly, rotation by
/// slerp).
class ToolPath {
 public:
  ToolPath(std::vector<double> s, std::vector<Pose> T_base_tool);
  Pose at(double s) const;
  double start() const { return s_.front(); }
  double end() const { return s_.back(); }
  /// The arc length whose pose is nearest (in position) to p, searched from hint (m).
  double nearest_s(const Vec3d& p, double hint) const;
  const std::vector<double>& s() const { return s_; }
  const std::vector<Pose>& poses() const { return T_; }

 private:
  std::vector<double> s_;
  std::vector<Pose> T_;
};

/// The display's poses of a plan in the base frame (T_base_model · T_model_display per station).
ToolPath display_path(const std::vector<Station>& stations, const Pose& T_base_model);
/// Kinetic photography: the camera's poses in the base frame that see the fixed display as the
/// virtual camera (T_base_camera_virtual, in the plan's base frame) sees the moving display of
/// the light painting: T_base_display_fixed · T_model_display(s)⁻¹ · T_model_camera_virtual.
ToolPath kinetic_camera_path(const std::vector<Station>& stations, const Pose& T_base_model,
                             const Pose& T_base_display_fixed, const Pose& T_base_camera_virtual);
/// Its inverse: the display pose in the model frame whose contour the fixed display shows when
/// the camera is at T_base_camera (the content follows the camera).
Pose kinetic_content_pose(const Pose& T_base_camera, const Pose& T_base_model,
                          const Pose& T_base_display_fixed, const Pose& T_base_camera_virtual);
/// The arc lengths over which the display is lit: from the first lit station to one station
/// interval past the last (its frame is shown while the display covers that interval), so that
/// at the plan's speed lit station i is shown i / fps after the first and the exposure lasts
/// (lit stations) / fps. False when no station is lit.
bool lit_range(const std::vector<Station>& stations, double& start, double& end);

enum class SweepMode { light_painting, kinetic };

struct SweepInput {
  std::vector<Station> stations;
  Pose T_base_model = Pose::Identity();
  DisplaySpec display;
  double plan_speed_m_s = 0;
  SweepMode mode = SweepMode::light_painting;
  /// Light painting: T_ee_display. Kinetic: T_ee_camera.
  Pose T_ee_tool = Pose::Identity();
  /// Kinetic only: where the (fixed) display is, and where the camera of the equivalent light
  /// painting would be (T_base_camera in the plan's base frame): the robot moves the camera so
  /// that its pose relative to the display is the same as in that light painting.
  Pose T_base_display_fixed = Pose::Identity();
  Pose T_base_camera_virtual = Pose::Identity();
  /// Light painting: where the (real, fixed) camera stands, when known: it and its tripod are
  /// obstacles. Kinetic mode: the fixed display is the obstacle, the camera the tool.
  std::optional<Pose> T_base_camera;
  /// Anything else the arm must keep clear of (boxes in the base frame; lightpaint program
  /// --obstacles).
  std::vector<NamedBox> obstacles;
};

struct SweepOptions {
  double exposure_s = 0;           ///< > 0: the lit part lasts this long (else the plan's speed)
  double slow_factor = 1;          ///< dry run slower: every speed times this (<= 1)
  double sample_hz = 0;            ///< the trajectory's rate; 0: the controller's (125 or 500 Hz)
  double max_tcp_speed_m_s = 1.0;  ///< below UR's default safety limit (1.5 m/s)
  double max_joint_speed_fraction = 0.9;  ///< of each joint's rated maximum speed
  double max_joint_accel_rad_s2 = 4.0;    ///< UR does not publish these; conservative
  double min_wrist_deg = 5;               ///< |q5| from 0 and 180 degrees
  double min_elbow_deg = 5;               ///< |q3| from 0 and 180 degrees
  double min_shoulder_m = 0.05;           ///< wrist centre from the base-shoulder plane
  /// The table the arm stands on, as a height in the base frame (0: the base's own plane).
  double floor_m = 0.0;
  /// No link, display (camera) or obstacle comes closer than this to another at any servo step
  /// (links and the tool against the floor, the camera and the obstacles; links against links
  /// that are not neighbours; the display against the arm).
  double clearance_m = 0.02;
};

/// One sample of the timed motion.
struct SweepSample {
  double t = 0;  ///< s from the start of the sweep (at rest at the first station)
  double s = 0;  ///< arc length, m
  bool lit = false;
  Pose T_base_tool;  ///< the display (camera) pose: what actual_TCP_pose reports with the TCP set
  Joints q{};
};

struct SweepFigures {
  double duration_s = 0, lit_duration_s = 0, run_up_s = 0;
  double lit_speed_m_s = 0;
  double lit_start_s_m = 0, lit_end_s_m = 0;  ///< arc lengths where the lit part begins and ends
  double max_tcp_speed_m_s = 0, max_tcp_accel_m_s2 = 0;
  Joints max_joint_speed{}, max_joint_accel{};  ///< rad/s, rad/s² per joint
  double max_joint_speed_fraction = 0;          ///< of the rated speed, worst joint
  SingularityMargin min_margin;                 ///< each the smallest along the path
  double min_singularity_margin = 0;            ///< SingularityMargin::normalized, smallest
  double min_height_m = 0;  ///< lowest point of the moving links and the tool, base frame
  /// The smallest distance between two parts that could meet (collision.hpp) over the sweep,
  /// which two, and where (arc length).
  Clearance min_clearance;
  double min_clearance_s_m = 0;
  bool reachable = false;
  int branch = -1;  ///< which of the 8 IK solutions at the start the path follows
  /// That branch in words ("shoulder left, elbow up, wrist down") and why it was chosen.
  std::string branch_name, branch_reason;
  int branches_continuous = 0;  ///< branches that follow the whole path without a flip
};

struct Sweep {
  URArm arm;
  SweepMode mode = SweepMode::light_painting;
  Pose T_ee_tool = Pose::Identity();
  double sample_dt = 0;
  std::vector<SweepSample> samples;  ///< at sample_dt, from rest to rest
  SweepFigures figures;
  /// What makes the sweep impossible or unsafe, each with what to change. Empty: the arm can do it.
  std::vector<std::string> problems;
  ToolPath path{{0, 1}, {Pose::Identity(), Pose::Identity()}};
  /// Whether the camera's pose was known, so the camera and its tripod were checked.
  bool camera_checked = false;
};

/// The scene of a sweep's collision check: the floor, the camera (light painting) or the fixed
/// display (kinetic), the obstacles, and the tool on the flange.
CollisionScene sweep_scene(const SweepInput& input, const SweepOptions& options);

/// Times the plan's path and solves and checks the arm's motion along it. Never throws for a
/// sweep the arm cannot do (see `problems`); throws InputError for malformed input (fewer than
/// two stations, no lit part, no run-up, a non-positive speed).
Sweep plan_robot_sweep(const URArm& arm, const SweepInput& input, const SweepOptions& options);

/// How a recorded motion followed a path: each pose's distance and turn from the path's pose at
/// the nearest arc length, and the speed along the path in the lit part (arc length against the
/// controller's timestamps: a least-squares line, and in windows of `window_s`).
struct FollowFigures {
  std::size_t samples = 0, lit_samples = 0;
  double max_mm = 0, mean_mm = 0, max_deg = 0, mean_deg = 0;
  double worst_s_m = 0;               ///< arc length of the largest distance
  double lit_speed_m_s = 0;           ///< the fit over the whole lit part
  double worst_window_speed_m_s = 0;  ///< the window whose speed is furthest from the request
  double lit_duration_s = 0;
  double rate_hz = 0;  ///< samples per second of controller time
  /// With the lit flags: when the flags turned lit against when the arm reached the lit part's
  /// start (the arc length lit_start), and when they turned off against when it passed its end
  /// (lit_end, one station interval past the last lit station); positive: the flag came later.
  bool lit_window_measured = false;
  double lit_on_delay_s = 0, lit_off_delay_s = 0;
  /// The larger gap between the samples on either side of the two flag changes: a change is
  /// known to this (one period when no sample was lost).
  double lit_window_gap_s = 0;
};
/// `t` are controller timestamps (s), `T` the recorded tool poses; lit samples are those with
/// arc length in [lit_start, lit_end], or the `lit` flags when given (same size as t).
FollowFigures compare_to_path(const ToolPath& path, const std::vector<double>& t,
                              const std::vector<Pose>& T, double lit_start, double lit_end,
                              double requested_speed_m_s, const std::vector<bool>* lit = nullptr,
                              double window_s = 0.25);

/// Throws InputError listing sweep.problems, when there are any.
void require_feasible(const Sweep& sweep);

}  // namespace lightpaint
