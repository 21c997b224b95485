// lightpaint plan MODEL: the display's sweep for a model (skeleton, backbone, path, checks).
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>

#include "cli.hpp"
#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/camera_plan.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/live/rig.hpp"
#include "lightpaint/planning/plan_export.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/plan_image.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/robot/sweep_json.hpp"

namespace lightpaint::cli {
namespace {

struct PlanArgs {
  PlanOptions o;  ///< the flags that are the options as they are (fps, exposure, degree, angles)
  std::string model, display = "ipad-pro-12.9", covariance = "surface", out = "plan.json", image;
  std::string export_file;
  std::string position = "600,0,300", up = "z", heading = "auto";
  std::string robot, mount;  // place the model for this arm and mount (optional)
  CameraFlags camera;        // the camera the plan is for (optional)
  double max_view_angle_deg = 60;
  double size_mm = 200, speed_mm_s = 10, run_up_mm = 20, clearance_mm = 2, fold_safety_mm = 2;
  bool json = false, no_twist = false, no_optimize = false;
  bool position_given = false;  // --robot searches the place when the user names none
};

// The flags as the planner's options, each checked.
PlanOptions plan_options(const PlanArgs& a) {
  PlanOptions o = a.o;
  o.display = display_preset(a.display);
  o.size_m = a.size_mm / 1000;
  o.speed_m_s = a.speed_mm_s / 1000;
  o.optimize_twist = !a.no_twist;
  o.model_position_m = parse_vec3(a.position, "--position") / 1000;
  o.model_up = parse_up(a.up);
  if (a.heading != "auto") {
    const double deg = parse_numbers(a.heading, 1, "--heading", "(auto or degrees)")[0];
    if (!(std::abs(deg) <= 360)) throw InputError("--heading must be auto or within ±360 degrees");
    o.heading_rad = deg * std::numbers::pi / 180;
  }
  o.covariance = a.covariance == "surface" ? CovarianceKind::surface : CovarianceKind::vertices;
  o.run_up_m = a.run_up_mm / 1000;
  o.clearance_m = a.clearance_mm / 1000;
  o.fold_safety_m = a.fold_safety_mm / 1000;
  o.optimize_path = !a.no_optimize;
  o.max_view_angle_rad = a.max_view_angle_deg * std::numbers::pi / 180;
  return o;
}

int run_plan(const PlanArgs& a) {
  const PlanOptions o = plan_options(a);
  if (a.robot.empty() != a.mount.empty())
    throw InputError(
        "--robot and --mount go together: the arm and the display's mount on its "
        "flange (x,y,z mm, rx,ry,rz rad) for which the model is placed");
  if (!a.robot.empty() && a.heading != "auto")
    throw InputError("--robot chooses the heading for the arm: leave --heading out");
  const URArm* arm = a.robot.empty() ? nullptr : &ur_arm(a.robot);
  const Pose mount = arm ? parse_pose_mm(a.mount, "--mount") : Pose::Identity();
  check_output_folder(a.out);  // the files it will write, before the work, not after
  if (!a.image.empty()) {
    check_output_folder(a.image);
    if (std::filesystem::path(a.image).extension() != ".png")
      throw InputError("--image " + a.image + ": the picture is a .png");
  }
  if (!a.export_file.empty()) check_export_path(a.export_file);
  const LoadedModel loaded = load_model(a.model);
  const std::optional<CameraRequest> camera = camera_request(a.camera, arm != nullptr);
  StageProgress bars;
  const PlanProgress progress = [&](const std::string& stage, double f) {
    bars.update("plan: " + stage, static_cast<std::size_t>(f * 1000), 1000);
  };
  Plan plan = camera ? plan_for_camera(loaded.mesh, o, *camera, progress)
                     : plan_sweep(loaded.mesh, o, progress);
  nlohmann::json placement;
  if (arm) {
    Progress bar("plan: placing for the " + arm->name, 1000);
    const Pose before = plan.T_base_model;
    const PlacementChoice h =
        place_for_arm(plan, *arm, mount, o.model_position_m, !a.position_given,
                      [&](int i, int n) { bar.update(static_cast<std::size_t>(1000.0 * i / n)); });
    follow_model(plan, before);
    placement = placement_json(h, arm->name, plan.heading_rad);
    placement["position_searched"] = !a.position_given;
  }
  predict_for_plan(plan, loaded.mesh);
  write_text_file(a.out, plan_to_json(plan, std::filesystem::absolute(a.model).string()));
  if (!a.image.empty())
    write_image(a.image, render_plan(plan, scaled_model(loaded.mesh, plan.scale), 1200, 900));
  if (!a.export_file.empty()) write_scene(a.export_file, plan_export_scene(plan, loaded.mesh));
  if (a.json) {
    nlohmann::json j = plan_summary_json(plan);
    j["model"] = a.model;
    j["plan"] = a.out;
    j["export"] = a.export_file.empty() ? nlohmann::json() : nlohmann::json(a.export_file);
    j["placement"] = placement;
    return print_json(j);
  }
  std::cout << plan_summary_text(plan) << "wrote " << a.out
            << (a.image.empty() ? "" : " and " + a.image)
            << (a.export_file.empty() ? "" : " and " + a.export_file) << " in " << plan.seconds
            << " s\n";
  return 0;
}

}  // namespace

void add_plan(CLI::App& app, Action& run) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Plan the display's sweep for a model (skeleton, backbone, path, checks)");
  cmd->add_option("MODEL", a->model, "model file")->required();
  cmd->add_option("--display", a->display, "ipad-pro-12.9, ipad-pro-13|11 (OLED), tv-50 or WxH mm");
  cmd->add_option("--size", a->size_mm, "the model's longest OBB extent, mm");
  cmd->add_option("--fps", a->o.fps, "display frames per second");
  auto* speed = cmd->add_option("--speed", a->speed_mm_s, "display speed along the lit part, mm/s");
  cmd->add_option("--exposure", a->o.exposure_s, "lit duration in seconds (sets the speed)")
      ->excludes(speed)
      ->default_str("")
      ->check(in_range(0, 3600, true));
  cmd->add_option("--degree", a->o.degree, "degree of the path's polynomial fit");
  cmd->add_option("--covariance", a->covariance,
                  "OBB from the surface (area-weighted) or the vertices")
      ->check(CLI::IsMember({"surface", "vertices"}));
  auto* position = cmd->add_option("--position", a->position,
                                   "where the model's OBB centre goes in the robot base frame, mm "
                                   "(with --robot and without --position: the best of a grid "
                                   "in the arm's reach)");
  cmd->add_option("--heading", a->heading,
                  "the model's turn about the vertical, degrees, or auto: turned so the display "
                  "heads toward the robot's base");
  cmd->add_option("--robot", a->robot,
                  "place the model for this arm (with --mount): the heading at which it does the "
                  "sweep best, every check of lightpaint program included");
  cmd->add_option("--mount", a->mount, "with --robot: T_ee_display as x,y,z (mm),rx,ry,rz (rad)");
  cmd->add_option("--up", a->up,
                  "the model's axis that points up in the robot's frame: x, y, z, -x, -y, -z or "
                  "X,Y,Z (y for y-up files)");
  cmd->add_flag("--kinetic", a->o.kinetic,
                "for kinetic photography (lightpaint kinetic): the shortest straight sweep that "
                "fits the display");
  cmd->add_flag("--no-twist", a->no_twist, "keep the rotation-minimising frame (no display turn)");
  cmd->add_flag("--no-optimize", a->no_optimize,
                "the paper's pipeline only: no path optimisation (candidates still compared)");
  cmd->add_option("--run-up", a->run_up_mm,
                  "straight unlit distance before and after the lit part, mm")
      ->check(in_range(0, 1000));
  cmd->add_option("--clearance", a->clearance_mm, "the end planes clear the model by this, mm")
      ->check(in_range(0, 1000));
  cmd->add_option("--fold-safety", a->fold_safety_mm,
                  "the display planes' crossing line must clear the light by this, mm")
      ->check(in_range(0, 1000));
  cmd->add_option("--prune-angle", a->o.backbone.prune_angle_deg,
                  "end branches further than this off the OBB axis are pruned, degrees")
      ->check(in_range(0, 90));
  cmd->add_option("--extend-angle", a->o.backbone.extend_angle_deg,
                  "unused branches within this of the OBB axis extend the backbone, degrees")
      ->check(in_range(0, 90));
  cmd->add_option("--view", a->camera.view,
                  "plan for this camera: front, three-quarter, side, top");
  cmd->add_option("--camera-pose", a->camera.pose, "plan for a camera here: x,y,z mm,rx,ry,rz rad");
  cmd->add_option("--handeye", a->camera.handeye, "plan for the calibrated camera of handeye.json");
  cmd->add_option("--camera", a->camera.lens, "that camera's lens: camera.json");
  cmd->add_option("--image-size", a->camera.image_size,
                  "or a full-frame camera's image, WxH (50 mm)");
  cmd->add_option("--max-view-angle", a->max_view_angle_deg,
                  "the display must face that camera within this, degrees")
      ->check(in_range(1, 89));
  cmd->add_option("--out", a->out, "plan file to write");
  cmd->add_option("--image", a->image, "also draw the plan to this PNG");
  cmd->add_option("--export", a->export_file,
                  "also the plan as geometry in the base frame: .glb, .ply or .obj (model, path, "
                  "displays, skeleton, backbone)");
  cmd->add_flag("--json", a->json, "print the plan's figures as JSON");
  cmd->callback([a, position, &run] {
    a->position_given = position->count() > 0;
    run = [a] { return run_plan(*a); };
  });
}

}  // namespace lightpaint::cli
