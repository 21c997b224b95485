#pragma once
// The rig a plan is shot with: the arm, what its flange carries (the display, or the camera in
// kinetic photography), the camera and whatever else stands in the cell. What `lightpaint
// program` and `plan --robot` hand to the robot layer (robot/sweep.hpp, robot/placement.hpp).
#include <filesystem>
#include <functional>
#include <optional>

#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/robot/placement.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

struct RigSetup {
  /// handeye.json (lightpaint calibrate hand-eye): the flange's mount and the fixed camera, or
  /// in camera-on-robot setup the flange's camera and the fixed display (kinetic photography).
  std::filesystem::path handeye;
  std::optional<Pose> T_ee_display;  ///< without handeye: the display's mount, given
  /// Where the camera stands (it and its tripod are kept clear of; overrides the calibration's).
  std::optional<Pose> T_base_camera;
  std::filesystem::path obstacles;  ///< obstacles.json (robot/obstacles.hpp), optional
};

/// The robot's sweep input for `plan` on `rig`. Throws InputError for neither or both of a
/// hand-eye file and a mount, a bad file, or a camera-on-robot calibration (kinetic photography
/// takes a kinetic file: kinetic_first()).
SweepInput sweep_input(const PlanFile& plan, const RigSetup& rig);

/// The refusal of a plan with a camera-on-robot calibration: make the kinetic file first.
std::string kinetic_first(const std::filesystem::path& handeye);

/// The sweep of a plan or a kinetic file (lightpaint program PLAN|KINETIC): a plan shot with `rig`
/// as sweep_input() takes it; a kinetic file (live/kinetic.hpp) with its own rig and viewpoint
/// `viewpoint` (0-based), its exposure when `options` has none, and its floor, clearance and the
/// arm's limits where they are stricter than `options`' (what the viewpoint was checked with).
/// `robot`: empty becomes the kinetic file's arm (else ur10). Throws InputError for a mount,
/// calibration, camera pose or obstacles given with a kinetic file (it holds the rig), and what the
/// readers throw.
SweepInput program_input(const std::filesystem::path& path, const RigSetup& rig,
                         std::size_t viewpoint, SweepOptions& options, std::string& robot);

/// How a program's recorded samples followed a plan (the display's path) or a kinetic file (the
/// camera's path of viewpoint `viewpoint`, 0-based): follow_figures(). Throws what the readers
/// throw.
std::optional<FollowFigures> follow_file(const std::vector<rtde::RobotState>& samples,
                                         const std::filesystem::path& path,
                                         std::size_t viewpoint = 0);

/// Places `plan`'s model for `arm` with the display mounted at `T_ee_display` (plan --robot):
/// at `position` (base frame, the OBB centre), or with `search` the best of
/// placement_candidates() around it, turned to the best heading (choose_placement, 24 headings at
/// 50 Hz). The plan's T_base_model and heading are set and a note added. `progress(done, total)`.
PlacementChoice place_for_arm(Plan& plan, const URArm& arm, const Pose& T_ee_display,
                              const Vec3d& position, bool search,
                              const std::function<void(int, int)>& progress = {});

}  // namespace lightpaint
