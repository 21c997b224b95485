#pragma once
// The URScript program of a shoot (docs/robot.md): a `def ... end` program that sets the TCP to
// the display (camera) mount, moves to the start with movej, and sweeps the path either by
// servoj streaming of the precomputed joint trajectory (the default: exact timing) or by movep
// through waypoints with blends (constant tool speed, timing left to the controller).
// output_int_register_24 tells the live display what the program is doing (kSweepRegister).
#include <string>
#include <string_view>
#include <vector>

#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

enum class ScriptStrategy { servoj, movep };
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

struct ScriptOptions {
  ScriptStrategy strategy = ScriptStrategy::servoj;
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
};

struct Waypoint {
  Pose T_base_tool;
  double s = 0;        ///< arc length, m
  double blend_m = 0;  ///< movep's r
};

struct Script {
  std::string text;
  ScriptStrategy strategy = ScriptStrategy::servoj;
  std::size_t motion_commands = 0;  ///< servoj lines or movep waypoints
  std::vector<Waypoint> waypoints;  ///< movep only
  double movep_accel_m_s2 = 0;      ///< movep only
  double movep_speed_m_s = 0;       ///< movep only: the display centre's constant speed
  double servo_dt = 0;              ///< servoj only
};

/// Writes the program for a feasible sweep (call require_feasible first; throws InputError when
/// the sweep has problems or movep would need more acceleration than allowed).
Script write_urscript(const Sweep& sweep, const ScriptOptions& options);

/// "p[x,y,z,rx,ry,rz]" of a pose (metres and rotation vector, as URScript takes it).
std::string urscript_pose(const Pose& T);

}  // namespace lightpaint
