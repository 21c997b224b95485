#pragma once
// Where the model stands for the arm (lightpaint plan --robot): the place of the model in the base
// frame and its turn about the vertical at which a given arm, with its display mount, does the
// sweep best. The sweep in the model frame does not change, only T_base_model.
#include <functional>
#include <vector>

#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

struct PlacementChoice {
  Vec3d position = Vec3d::Zero();  ///< where the pivot (the model's place) went, base frame
  double heading_rad = 0;          ///< the turn about the vertical through it
  Pose T_base_model = Pose::Identity();
  bool feasible = false;    ///< the chosen placement's sweep passed every check at the full rate
  Sweep sweep;              ///< its sweep at the full rate
  int tried = 0;            ///< placements tried on the coarse time step
  int coarse_feasible = 0;  ///< of them, how many passed every check there
  int feasible_count = 0;   ///< of those re-checked at the full rate, how many passed
};

/// Tries every heading (`headings` turns about the vertical, evenly spaced) at every one of
/// `positions` (base frame; where `pivot`, the model's place in input.T_base_model, is moved to),
/// each checked as `plan_robot_sweep` checks it at `search_hz`, then the four best again at
/// `options`' rate (and the next, up to 16, while none of them passes there), and keeps the
/// feasible one whose joints accelerate at most half the limit with the largest clearance (then the
/// lower joint acceleration, then the earlier position: put the preferred place first); if none is
/// feasible, the one with the fewest problems. `progress(done, total)` is called after each coarse
/// try when given.
PlacementChoice choose_placement(const URArm& arm, const SweepInput& input, const Vec3d& pivot,
                                 const std::vector<Vec3d>& positions, SweepOptions options,
                                 int headings = 24, double search_hz = 50,
                                 const std::function<void(int, int)>& progress = {});

/// The places `lightpaint plan --robot` tries for a model of radius `model_radius_m` when the
/// user names none: `preferred` first, then a grid in front of the arm (distances from the base
/// axis as fractions of the arm's reach, heights above the floor that keep the model clear of
/// it, all on the base's x axis: the base is round, so the heading covers every azimuth).
std::vector<Vec3d> placement_candidates(const URArm& arm, const Vec3d& preferred,
                                        double model_radius_m, double floor_m = 0);

}  // namespace lightpaint
