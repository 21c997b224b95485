#pragma once
// A rehearsal to look at before the arm moves (lightpaint program --export sweep.glb): the cell
// as an animated glTF that any viewer plays at the program's speed. The arm from UR's own
// collision meshes, each link a node turned by its joint; the display (light painting) or the
// camera (kinetic) on the flange; the camera and its tripod, the fixed display, the obstacles;
// the model as placed and the display's lit path; the display's light on where register 24 says
// lit. Time 0 is the arm at the sweep's first pose (the approach from wherever it stands is the
// controller's), the program's half second of settling, then the sweep.
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/io/scene_export.hpp"
#include "lightpaint/robot/arm_geometry.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

/// UR's collision mesh of every link of the arm (data/ur/<arm>/collision, BSD-3-Clause), placed
/// in the link's frame by the <collision> origins of UR's ur_macro.xacro and the arm's offsets
/// (physical_parameters.yaml, visual_parameters.yaml). Throws InputError when a file is missing.
std::array<Mesh, kArmLinks> ur_link_meshes(const URArm& arm, const std::filesystem::path& ur_data);

struct CellExportOptions {
  double keyframe_hz = 50;  ///< joint keyframes per second (and one at every lit change)
  double settle_s = 0.5;    ///< the program's sleep at the start pose before the sweep
};

struct CellExport {
  ExportScene scene;
  double duration_s = 0;  ///< the animation: settling and the sweep
  std::size_t keyframes = 0;
  /// The joints at each keyframe time, as the animation holds them (for the figures and tests).
  std::vector<double> times;
  std::vector<Joints> joints;
};

/// The cell of a checked sweep. `plan_parts` (the model as placed, its path: plan_export_scene's
/// parts, in the base frame) are added as they are, without their display snapshots.
CellExport cell_export(const Sweep& sweep, const SweepInput& input, const SweepOptions& options,
                       const std::array<Mesh, kArmLinks>& links, const ExportScene& plan_parts,
                       const CellExportOptions& export_options = {});

/// What program --export writes: the cell of the sweep of `plan_or_kinetic` (a plan.json: its
/// model as placed and the display's path; a kinetic file: the fixed display and the camera's
/// path), UR's meshes from `ur_data`. A plan's model that cannot be loaded is left out with a
/// warning in `warning`.
CellExport export_cell(const std::filesystem::path& plan_or_kinetic, const Sweep& sweep,
                       const SweepInput& input, const SweepOptions& options,
                       const std::filesystem::path& ur_data, std::string& warning);

}  // namespace lightpaint
