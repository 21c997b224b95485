#pragma once
// A plan as geometry to look at beside the cell (plan --export): everything in the robot's base
// frame, in metres.
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/io/scene_export.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {

/// The parts: "model" (the model placed and scaled), "path" (the display's centre over every
/// station), "lit_path" (over the lit ones), "display_01"... (the display's active area at
/// `displays` lit stations spread evenly over the lit part), "skeleton" (its edges) and
/// "backbone" (its points in order). `model` is the model as loaded (its file's units).
ExportScene plan_export_scene(const Plan& plan, const Mesh& model, int displays = 9);

/// A contour (slice --export) as line parts "polyline_001"..., in the model's coordinates.
ExportScene contour_export_scene(const Contour& contour);

}  // namespace lightpaint
