#pragma once
// The robot layer's figures as JSON: a sweep's (what `lightpaint program --json` prints and the
// tables of scripts/robot_table.py read), how the arm followed a plan, a placement, a pose stream.
// Lengths in mm, speeds in mm/s and deg/s, accelerations in rad/s^2 and m/s^2, margins in degrees
// and mm, as the keys say.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "lightpaint/robot/placement.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/sweep.hpp"
#include "lightpaint/robot/urscript.hpp"

namespace lightpaint {

/// robot, mode, reachable, feasible, problems, duration_s, lit_duration_s, run_up_s, speeds and
/// accelerations (overall and per joint), singularity margins, min_height_mm, clearance
/// (min_clearance_mm is null when nothing was near), the IK branch, the start joints, sample_hz,
/// camera_checked.
nlohmann::json sweep_json(const Sweep& sweep);

/// The sweep for people: its duration and speeds, the singularity margins, the closest approach
/// (with the `clearance_m` asked for), the arm's posture, and whether the camera was checked.
std::string sweep_summary_text(const Sweep& sweep, double clearance_m);

/// A program's figures: waypoints (its motion commands, 0 without a program), script_bytes, and
/// for movep its acceleration and tool speed.
nlohmann::json script_json(const Script* script);

/// How the arm followed the plan: {max_mm, mean_mm, max_deg, mean_deg, lit_speed_mm_s,
/// worst_window_speed_mm_s, lit_duration_s}.
nlohmann::json follow_json(const FollowFigures& follow);

/// A placement for `arm_name` (lightpaint plan --robot): {robot, position_mm, heading_deg (the
/// plan's heading with the placement's turn, `heading_rad`), tried, coarse_feasible, feasible}.
nlohmann::json placement_json(const PlacementChoice& choice, const std::string& arm_name,
                              double heading_rad);
/// The note a plan keeps of its placement: where, at which heading, the best of how many.
std::string placement_note(const PlacementChoice& choice, const std::string& arm_name,
                           double heading_rad);

/// A recorded pose stream's figures: controller_version, controller_rate_hz, samples,
/// measured_hz, duration_s, and the client's skipped, stalls, longest_silence_ms, drops and
/// reconnects.
nlohmann::json rtde_stream_json(const RtdeClient& client,
                                const std::vector<rtde::RobotState>& samples);

}  // namespace lightpaint
