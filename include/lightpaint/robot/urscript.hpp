#pragma once
// The URScript program of a shoot (docs/robot.md): a `def ... end` program that sets the TCP to
// the display (camera) mount and the payload, moves to the start with movej, and sweeps the
// path:
// - spline (the default): the planned joint trajectory as quintic segments, one line each,
//   evaluated by the controller every period and played with speedj: a small program whose size
//   does not grow with the controller's rate, and no servo lag;
// - stream: a fixed control script that connects back to lightpaint, which sends the same
//   segments (short ones) a little ahead of the arm (segment_stream.hpp);
// - servoj: one servoj line per period with the precomputed joints (large: real controllers
//   refuse programs of a few thousand motion commands), the register led by servoj's lag;
// - movep: waypoints with blends (constant tool speed, timing left to the controller).
// output_int_register_24 tells the live display what the program is doing (kSweepRegister).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lightpaint/robot/segment_stream.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

enum class ScriptStrategy { spline, stream, servoj, movep };
std::string_view to_string(ScriptStrategy s);
/// Throws InputError listing the names.
ScriptStrategy parse_strategy(std::string_view name);

/// The general-purpose output register (24..47 are for external clients) and its values.
constexpr int kSweepRegister = 24;
enum SweepState : int {
  kIdle = 0,    ///< approaching the start, or done
  kRunUp = 1,   ///< moving, not lit (run-up and run-out)
  kLit = 2,     ///< the lit part: the display shows the contours
  kDryRun = 3,  ///< moving in a dry run: the display stays dark
};

/// What the arm carries: set_payload's mass and centre of gravity (in the flange frame).
struct Payload {
  double mass_kg = 0;
  Vec3d cog_m = Vec3d::Zero();
};

/// The payload of a sweep's tool: the display preset's mass at its centre (kinetic: a camera of
/// camera_kg at its optical centre) plus a mount of mount_kg halfway between flange and tool.
Payload tool_payload(const SweepInput& input, double mount_kg, double camera_kg = 1.5);

/// servoj's lag behind a ramp of targets, as the simulator models it (docs/robot.md): the
/// program's lit register follows the targets by this.
double servoj_lag_s(double lookahead_s, double gain, double period_s);

struct ScriptOptions {
  ScriptStrategy strategy = ScriptStrategy::spline;
  bool dry_run = false;  ///< register kDryRun instead of kRunUp/kLit: display dark
  std::string name = "lightpaint_sweep";
  double approach_speed_rad_s = 0.5;  ///< movej to the start (leading joint)
  double approach_accel_rad_s2 = 0.5;
  double servo_lookahead_s = 0.1;     ///< servoj lookahead_time (0.03..0.2)
  double servo_gain = 300;            ///< servoj gain (100..2000)
  double movep_tolerance_m = 2e-5;    ///< waypoints: chord from the path at most this
  double movep_tolerance_deg = 0.02;  ///< and the orientation between them at most this
  double movep_max_accel_m_s2 =
      1.2;  ///< movep's a (UR's default); refused if the run-up needs more
  /// spline: the tool's largest distance and turn from the plan at any sample of the sweep.
  double spline_tolerance_m = 2.5e-5, spline_tolerance_deg = 0.01;
  /// spline: speedj's acceleration cap (the leading joint), rad/s²; the commanded speeds change
  /// by what the plan's accelerations need, far below it.
  double spline_speedj_accel_rad_s2 = 8;
  std::optional<Payload> payload;  ///< set_payload when given
  /// stream: where the control script connects back to (lightpaint's address as the robot sees
  /// it), and the segments file's name (beside the script) for its header.
  std::string stream_host = "127.0.0.1";
  std::uint16_t stream_port = 50002;
  std::string stream_segments_name = "sweep.segments.csv";
};

struct Waypoint {
  Pose T_base_tool;
  double s = 0;        ///< arc length, m
  double blend_m = 0;  ///< movep's r
};

struct Script {
  std::string text;
  ScriptStrategy strategy = ScriptStrategy::spline;
  std::size_t lines = 0, bytes = 0;
  std::size_t motion_commands = 0;  ///< motion calls in the text: servoj lines, movep waypoints
  std::size_t segments = 0;         ///< spline only
  /// spline only: the tool against the plan at every sample, and the spline's worst joint.
  double fit_error_mm = 0, fit_error_deg = 0;
  double spline_max_joint_speed_fraction = 0, spline_max_joint_accel_rad_s2 = 0;
  /// How far behind its targets the arm is expected to run (servoj's lag; 0 for spline and
  /// movep), and how many periods after the targets the lit register changes for it.
  double expected_lag_s = 0;
  int register_lag_periods = 0;
  double controller_period_s = 0;
  std::vector<StreamSegment> stream_segments;  ///< stream only: what the sender sends
  double payload_kg = 0;                       ///< set_payload's, when set
  Vec3d payload_cog_m = Vec3d::Zero();
  std::vector<Waypoint> waypoints;  ///< movep only
  double movep_accel_m_s2 = 0;      ///< movep only
  double movep_speed_m_s = 0;       ///< movep only: the display centre's constant speed
  double servo_dt = 0;              ///< servoj only
};

/// Writes the program for a feasible sweep (call require_feasible first; throws InputError when
/// the sweep has problems or movep would need more acceleration than allowed).
Script write_urscript(const Sweep& sweep, const ScriptOptions& options);

/// Above this many motion commands a program is likely too long for a real controller (users
/// report failures from about 1,000 on a UR10 and 2,500 on a UR5: docs/robot.md).
constexpr std::size_t kManyMotionCommands = 1000;
/// The warning for such a program, naming it, saying why and what to use instead.
std::string many_motion_commands_warning(const std::string& name, std::size_t motion_commands);
/// One line: the program's size and what it expects ("128 lines, 41 KB, 1 motion command
/// (spline: 97 segments within 0.021 mm and 0.004 deg of the plan, no servo lag)").
std::string script_summary_text(const Script& script);

/// "p[x,y,z,rx,ry,rz]" of a pose (metres and rotation vector, as URScript takes it).
std::string urscript_pose(const Pose& T);

}  // namespace lightpaint
