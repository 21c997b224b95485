// lightpaint preview plan.json: the photo before the shoot, with its fidelity figures (issue 5).
#include <filesystem>

#include "cli.hpp"
#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/live/camera_plan.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "preview.hpp"

namespace lightpaint::cli {

Preview run_preview(const PreviewArgs& a) {
  const PhotoFiles files{a.out, a.reference, a.compare, a.linear};
  check_photo_files(files);
  if (!a.frame_log.empty() && !std::filesystem::is_regular_file(a.frame_log))
    throw InputError("--frame-log " + a.frame_log + ": no such file");
  PhotoOptions o = a.photo;
  const CameraRequest c = read_camera_flags({a.view, a.camera_pose, "", a.camera, a.image_size});
  o.camera = c.camera;
  if (!a.image_size.empty()) o.width = c.width, o.height = c.height;
  o.T_base_camera = c.T_base_camera;
  o.view = c.view;
  o.frame = a.frame.options();
  o.uniform_brightness = a.frame.uniform;
  o.view_compensation = a.frame.compensation();
  o.latency = std::chrono::duration<double, std::milli>(a.latency_ms);
  if (!a.calib_error.empty()) {
    const std::vector<double> e = parse_numbers(a.calib_error, 2, "--calib-error", "DEG,MM");
    o.calib_error_deg = e[0];
    o.calib_error_mm = e[1];
  }
  o.linear = !a.linear.empty();
  o.kinetic_viewpoint = a.viewpoint - 1;
  check_photo_options(o, !a.pose_log.empty(), !a.frame_log.empty());
  if (!a.pose_log.empty()) o.pose_log = read_pose_log(a.pose_log);
  if (!a.frame_log.empty())
    o.frame_log = read_frame_log(a.frame_log), o.frame_log_name = a.frame_log;
  StageProgress bar;
  o.progress = [&](std::size_t done, std::size_t total) { bar.update("exposing", done, total); };
  Photo photo = preview_plan(a.plan, o, files);
  o.progress = nullptr;  // it drew the bar, which ends here
  return {std::move(o), std::move(photo)};
}

nlohmann::json preview_json(const PreviewArgs& a, const Preview& p) {
  nlohmann::json j = photo_json(p.photo, p.options);
  j["plan"] = a.plan;
  j["pose_log"] = a.pose_log;
  j["frame_log"] = a.frame_log;
  return j;
}

void add_preview_options(CLI::App* cmd, PreviewArgs& a) {
  cmd->add_option("--camera", a.camera, "camera.json (intrinsics and distortion)");
  cmd->add_option("--view", a.view, "front, three-quarter (default), side or top");
  cmd->add_option("--camera-pose", a.camera_pose,
                  "T_base_camera as x,y,z (mm),rx,ry,rz (rotation vector, rad), camera z forward");
  cmd->add_option("--image-size", a.image_size, "WIDTHxHEIGHT without --camera (1920x1080)");
  cmd->add_option("--focal-mm", a.photo.focal_mm, "lens on a full-frame sensor, without --camera");
  add_frame_flags(cmd, a.frame);
  cmd->add_flag("--occlusion", a.photo.occlusion,
                "draw only what the camera sees of the solid model");
  cmd->add_option("--viewpoint", a.viewpoint, "a kinetic file's viewpoint, from 1")
      ->check(in_range(1, 12));
  cmd->add_option("--pose-log", a.pose_log,
                  "recorded display (kinetic file: camera) poses, CSV t_s,x_mm,y_mm,z_mm,rx,ry,rz");
  cmd->add_option("--frame-log", a.frame_log,
                  "a shoot's frame log (live --log): the photo of what the display showed; give "
                  "live's --mode/--color/--uniform (the mode is then contour unless given)");
  cmd->add_option("--latency-ms", a.latency_ms, "frames shown this late for their pose")
      ->check(in_range(0, 10000));
  cmd->add_flag("--prerendered", a.photo.prerendered,
                "frames made beforehand at constant speed instead of from the robot's pose");
  cmd->add_option("--speed-ripple", a.photo.speed_ripple, "robot speed variation, a fraction");
  cmd->add_option("--ripple-hz", a.photo.ripple_hz, "frequency of that variation");
  cmd->add_option("--calib-error", a.calib_error, "DEG,MM: the display's mount is off by this");
  cmd->add_option("--contrast", a.photo.contrast,
                  "the display's contrast ratio (default: preset's)")
      ->default_str("");
  cmd->add_option("--peak-nits", a.photo.peak_nits,
                  "the display's white, cd/m² (default: preset's)")
      ->default_str("");
  cmd->add_option("--ev", a.photo.ev, "exposure compensation of the photo, stops")
      ->check(in_range(-20, 20));
  cmd->add_option("--reference", a.reference, "the shaded reference render, .png");
  cmd->add_option("--compare", a.compare, "reference and photo side by side, .png");
  cmd->add_option("--linear", a.linear, "the photo in linear light, 16-bit .png");
}

void add_preview(CLI::App& app, Action& run) {
  auto a = std::make_shared<PreviewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "preview", "The simulated long-exposure photo of a plan, with its fidelity figures");
  cmd->add_option("PLAN", a->plan, "plan.json, or kinetic.json (lightpaint kinetic)")->required();
  cmd->add_option("--out", a->out, "the photo, .png");
  add_preview_options(cmd, *a);
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, cmd, &run] {
    // live's default mode is contour: a frame log's photo is of what live drew.
    if (!a->frame_log.empty() && cmd->count("--mode") == 0) a->frame.mode = "contour";
    run = [a] {
      const Preview p = run_preview(*a);
      if (a->json)
        print_json(preview_json(*a, p));
      else
        std::fputs(photo_summary_text(p.photo, p.options).c_str(), stdout);
      return 0;
    };
  });
}

}  // namespace lightpaint::cli
