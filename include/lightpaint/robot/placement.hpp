#pragma once
// Where the model stands for the arm: the turn about the vertical (through the model's place)
// at which a given arm, with its display mount, does the sweep best (lightpaint plan --robot).
// The sweep in the model frame does not change, only T_base_model.
#include <vector>

#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

struct HeadingChoice {
  double heading_rad = 0;  ///< the turn added to the input's T_base_model
  Pose T_base_model = Pose::Identity();
  bool feasible = false;  ///< the chosen heading's sweep passed every check
  Sweep sweep;            ///< its sweep (at the search's sample rate)
  int tried = 0, feasible_count = 0;
};

/// Tries `headings` turns about the vertical through `pivot` (base frame; the model's place),
/// each checked as `plan_robot_sweep` checks it (at `search_hz`), then the four best again at
/// `options`' rate, and keeps the feasible one whose joints accelerate at most half the limit
/// with the largest clearance (then the lowest joint acceleration); if none is feasible, the one
/// with the fewest problems. `feasible_count` counts
/// the feasible among those four.
HeadingChoice choose_heading(const URArm& arm, const SweepInput& input, const Vec3d& pivot,
                             SweepOptions options, int headings = 24, double search_hz = 50);

}  // namespace lightpaint
