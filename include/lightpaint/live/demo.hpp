#pragma once
// The main job on one model, as `lightpaint demo` runs it: every layer once, with its pictures
// and figures (README, "Set up"). For a first look at a model and as an example of the layers
// working together.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "lightpaint/core/types.hpp"

namespace lightpaint {

struct DemoOptions {
  std::filesystem::path model;             ///< the model file
  std::filesystem::path out = "out/demo";  ///< the folder (made if missing)
  Vec3d up = Vec3d::UnitZ();               ///< the model's up axis (PlanOptions::model_up)
  std::size_t planes = 120;                ///< contours in the stack picture, 2 or more
  int width = 1920, height = 1080;         ///< the photos' size
  /// Also kinetic photography: the model at 1000 mm planned for the 50" TV (plan --kinetic), the
  /// viewpoint a UR10 can follow at a 30 s exposure (kinetic_studio_display()), its program, and
  /// its photo beside the light painting of the same plan from the same camera.
  bool kinetic = false;
  /// progress(stage, done, total): "plan: <the planner's stage>", "slicing", "frames",
  /// "exposing slab", "exposing contour".
  std::function<void(const std::string&, std::size_t, std::size_t)> progress;
};

struct DemoReport {
  nlohmann::json json;  ///< also written to out/report.json
  std::string text;     ///< the same for people
};

/// Loads and checks the model, plans the sweep with the default options, slices `planes` of its
/// lit stations (contour_stack.png), writes plan.json and plan.png, draws every lit display frame
/// (frame_25.png, frame_50.png and frame_75.png written), and simulates the photo from
/// three-quarter in slab mode (photo.png, reference.png, compare.png) and contour mode
/// (photo_contour.png); with `kinetic`, also kinetic_plan.json, kinetic.json, kinetic.script,
/// kinetic_photo.png and kinetic_compare.png (light painting | kinetic). Throws InputError for a
/// bad model or options, Error when the plan has no lit station.
DemoReport run_demo(const DemoOptions& options);

}  // namespace lightpaint
