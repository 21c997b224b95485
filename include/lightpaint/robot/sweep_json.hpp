#pragma once
// A robot sweep's figures as JSON: what `lightpaint program --json` prints and the tables of
// scripts/robot_table.py read. Lengths in mm, speeds in mm/s and deg/s, accelerations in rad/s^2
// and m/s^2, margins in degrees and mm, as the keys say.
#include <nlohmann/json.hpp>

#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

/// robot, mode, reachable, feasible, problems, duration_s, lit_duration_s, run_up_s, speeds and
/// accelerations (overall and per joint), singularity margins, min_height_mm, clearance
/// (min_clearance_mm is null when nothing was near), the IK branch, the start joints, sample_hz,
/// camera_checked.
nlohmann::json sweep_json(const Sweep& sweep);

}  // namespace lightpaint
