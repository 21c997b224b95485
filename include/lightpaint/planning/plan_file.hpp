#pragma once
// plan.json: the file every later step reads (program, preview, live). Format: docs/plan-format.md.
// Lengths in the file are millimetres; inside the library, metres.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/planning/planner.hpp"

namespace lightpaint {

/// The camera a plan was made for, as read back.
struct PlanFileCamera {
  PlanCamera camera;
  double max_view_angle_deg = 60;  ///< the limit it was planned for
};

/// What a later step needs from a plan.
struct PlanFile {
  std::string model_file;
  double scale = 1;  ///< model file units to metres
  Pose T_base_model = Pose::Identity();
  DisplaySpec display;
  double fps = 60, speed_m_s = 0;
  double lit_length_m = 0;
  std::vector<Station> stations;
  std::optional<PlanFileCamera> camera;  ///< when planned for one (plan --view, --camera-pose)
};

/// What a later step reads of `plan` (as read_plan() would read it back from its file).
PlanFile plan_file_of(const Plan& plan, const std::string& model_file);

/// The plan as JSON text (model_file is recorded as given).
std::string plan_to_json(const Plan& plan, const std::string& model_file);

/// The plan's figures as `lightpaint plan --json` prints them (gamma, display areas in mm^2, path
/// and lit lengths in mm, lit frames, coverage, checks, skeleton and backbone counts, notes,
/// seconds), the keys naming their units; a radius or margin that is infinite is null.
nlohmann::json plan_summary_json(const Plan& plan);

/// The plan for people: stations and lengths, gamma, coverage and the checks, lit and empty
/// frames, the display's turn, the notes.
std::string plan_summary_text(const Plan& plan);

/// Reads plan.json. Throws InputError naming the file and the field for anything missing or
/// malformed (wrong type, a non-rigid transform, stations out of order).
PlanFile read_plan(const std::filesystem::path& path);

}  // namespace lightpaint
