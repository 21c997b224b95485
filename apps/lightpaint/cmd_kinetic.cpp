// lightpaint kinetic PLAN: the camera's path of a kinetic shoot, its viewpoint chosen for the arm.
#include <iostream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/kinetic.hpp"
#include "lightpaint/robot/obstacles.hpp"

namespace lightpaint::cli {
namespace {
struct KineticArgs {
  KineticOptions o;
  std::string plan, robot = "ur10", handeye, display_pose, mount, views, virtual_pose;
  std::string camera, image_size = "1920x1080", obstacles, out = "kinetic.json";
  SweepFlags sweep;
  double focal_mm = 24, fov_margin_pct = 3, min_distance_mm = 300;
  bool json = false;
};

int run_kinetic(KineticArgs& a) {
  const URArm& arm = ur_arm(a.robot);
  const CameraModel lens = kinetic_lens(a.camera, a.image_size, a.focal_mm);
  const auto pose = [](const std::string& s, const char* f) {
    return s.empty() ? std::nullopt : std::optional<Pose>(parse_pose_mm(s, f));
  };
  KineticRig rig = kinetic_rig(a.handeye, pose(a.display_pose, "--display-pose"),
                               pose(a.mount, "--mount"), lens);
  if (!a.obstacles.empty()) rig.obstacles = read_obstacles(a.obstacles);
  KineticOptions& o = a.o;
  o.views = parse_views(a.views);
  o.T_base_camera_virtual = pose(a.virtual_pose, "--virtual-camera-pose");
  o.fov_margin = a.fov_margin_pct / 100;
  o.min_display_distance_m = a.min_distance_mm / 1000;
  o.sweep = a.sweep.options();
  check_output_folder(a.out);
  const PlanFile plan = read_plan(a.plan);
  const Mesh model = scaled_model(load_model(plan.model_file).mesh, plan.scale);
  StageProgress bar;
  o.progress = [&](int done, int total) {
    bar.update("viewpoints", static_cast<std::size_t>(done), static_cast<std::size_t>(total));
  };
  const KineticPlan k = plan_kinetic(arm, plan, model, rig, o);
  write_text_file(a.out, kinetic_to_json(k, rig, a.plan, arm.name, o.sweep));
  if (a.json) {
    nlohmann::json j = kinetic_json(k, arm);
    j["kinetic_file"] = a.out;
    return print_json(j);
  }
  std::cout << "wrote " << a.out << ": " << kinetic_summary_text(k, arm);
  return 0;
}
}  // namespace

void add_kinetic(CLI::App& app, Action& run) {
  auto a = std::make_shared<KineticArgs>();
  CLI::App* cmd = app.add_subcommand(
      "kinetic",
      "Kinetic photography: the camera's path for a plan, its viewpoint chosen so the "
      "arm can follow it and the fixed display stays in view");
  cmd->add_option("PLAN", a->plan, "plan.json (lightpaint plan) for the fixed display")->required();
  cmd->add_option("--robot", a->robot, "ur3, ur5, ur10, ur3e, ur5e, ur10e, ur16e");
  cmd->add_option("--handeye", a->handeye,
                  "handeye.json from a camera-on-robot calibration (the camera's mount and the "
                  "display's pose)");
  cmd->add_option("--display-pose", a->display_pose,
                  "instead of --handeye: the display's centre and frame, x,y,z mm, rx,ry,rz rad");
  cmd->add_option("--mount", a->mount,
                  "with --display-pose: T_ee_camera, x,y,z mm, rx,ry,rz rad "
                  "(default: 250 mm out along the flange's axis)");
  cmd->add_option("--view", a->views,
                  "honour these views (front, three-quarter, side, top; comma-separated)");
  cmd->add_option("--distance-factor", a->o.distance_factor,
                  "the views' distance, times the distance that frames the model")
      ->check(in_range(1, 10));
  cmd->add_option("--virtual-camera-pose", a->virtual_pose,
                  "honour this virtual camera (plan's base frame), x,y,z mm, rx,ry,rz rad");
  cmd->add_option("--viewpoints", a->o.viewpoints, "how many well-spread viewpoints to choose")
      ->check(in_range(1, 12));
  cmd->add_option("--camera", a->camera, "camera.json: the lens (default: a full-frame camera)");
  cmd->add_option("--image-size", a->image_size, "without --camera: WxH pixels");
  cmd->add_option("--focal-mm", a->focal_mm, "without --camera: the lens, mm (full frame)")
      ->check(in_range(1, 2000, true));
  add_sweep_flags(cmd, a->sweep, "lit duration, s (default: the plan's)");
  cmd->add_option("--fov-margin", a->fov_margin_pct,
                  "the display's corners this far inside the image, % of its size")
      ->check(in_range(0, 40));
  cmd->add_option("--min-display-distance", a->min_distance_mm,
                  "the camera never nearer the screen, mm")
      ->check(in_range(0, 10000));
  cmd->add_option("--max-view-angle", a->o.max_view_angle_deg,
                  "viewpoints that see the display within this angle are preferred, degrees")
      ->check(in_range(0, 89, true));
  cmd->add_option("--obstacles", a->obstacles, "obstacles.json: boxes to keep clear of");
  cmd->add_option("--out", a->out, "kinetic file to write");
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, &run] { run = [a] { return run_kinetic(*a); }; });
}

}  // namespace lightpaint::cli
