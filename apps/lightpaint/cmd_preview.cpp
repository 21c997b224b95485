// lightpaint preview plan.json: the photo before the shoot, with its fidelity figures (issue 5).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.hpp"
#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/exposure.hpp"
#include "lightpaint/robot/pose_log.hpp"
#include "preview.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;

// Checked before the simulation, so a typo costs no time.
void require_png(const std::string& path, const std::string& flag) {
  if (path.empty()) return;
  if (fs::path(path).extension() != ".png")
    throw InputError(flag + " " + path + ": the file must be a .png");
  const fs::path dir = fs::absolute(path).parent_path();
  if (!fs::is_directory(dir))
    throw InputError(flag + " " + path + ": the folder " + dir.string() +
                     " does not exist; create it first");
}

std::pair<int, int> parse_size(const std::string& text) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t a = 0, b = 0;
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError("--image-size " + text + ": write it as WIDTHxHEIGHT, e.g. 1920x1080");
  }
  if (w < 16 || h < 16 || w > 16384 || h > 16384)
    throw InputError("--image-size " + text + ": each side must be 16 to 16384 pixels");
  return {w, h};
}

cv::Mat to_mat(const Image& img) {
  cv::Mat rgba(img.height, img.width, CV_8UC4, const_cast<std::uint8_t*>(img.rgba.data()));
  return rgba.clone();
}

Image from_mat(const cv::Mat& rgba) {
  Image img;
  img.width = rgba.cols;
  img.height = rgba.rows;
  img.rgba.assign(rgba.datastart, rgba.dataend);
  return img;
}

// docs/preview.md's pose log (robot/pose_log.hpp), in the model frame.
std::vector<TimedPose> read_pose_log_in_model(const std::string& path, const Pose& T_base_model) {
  const Pose T_model_base = T_base_model.inverse();
  std::vector<TimedPose> log;
  for (const LoggedPose& x : read_pose_log(path)) {
    TimedPose p;
    p.t_s = x.t_s;
    p.T_model_display = T_model_base * x.T_base_tool;
    log.push_back(p);
  }
  return log;
}

}  // namespace

PreviewResult run_preview(const PreviewArgs& a) {
  require_png(a.out, "--out");
  require_png(a.reference, "--reference");
  require_png(a.compare, "--compare");
  require_png(a.linear, "--linear");
  if (!a.view.empty() && !a.camera_pose.empty())
    throw InputError("give either --view or --camera-pose, not both");
  if (!(a.latency_ms >= 0 && a.latency_ms < 10000))
    throw InputError("--latency-ms must be between 0 and 10000");
  if (!(a.line_width_mm > 0 && a.line_width_mm <= 50))
    throw InputError("--line-width-mm must be between 0 and 50");
  if (!(std::abs(a.ev) <= 20)) throw InputError("--ev must be between -20 and 20 stops");
  if (!a.frame_log.empty()) {
    if (!a.pose_log.empty() || a.latency_ms != 0 || a.prerendered || a.speed_ripple != 0)
      throw InputError(
          "--frame-log is what happened: leave out --pose-log, --latency-ms, --prerendered and "
          "--speed-ripple (the frame log has the poses and the timing)");
    if (a.kinetic)
      throw InputError(
          "--frame-log with --kinetic: a kinetic shoot's frame log cannot be previewed yet (it "
          "needs the fixed display's and the virtual camera's poses); preview the plan with "
          "--kinetic instead");
    if (!fs::is_regular_file(a.frame_log))
      throw InputError("--frame-log " + a.frame_log + ": no such file");
  }

  const PlanFile plan = read_plan(a.plan);
  LoadedModel loaded = load_model(plan.model_file);
  Mesh& model = loaded.mesh;
  for (Vec3d& p : model.positions) p *= plan.scale;
  DisplayModel display = display_model(plan.display.name);
  display.spec = plan.display;
  if (a.contrast > 0) display.contrast = a.contrast;
  if (a.peak_nits > 0) display.peak_nits = a.peak_nits;

  // The camera: intrinsics from camera.json or a full-frame preset, then its pose.
  PinholeCamera camera;
  CameraModel calibrated;
  bool has_distortion = false;
  if (!a.camera.empty()) {
    calibrated = read_camera_file(a.camera);
    camera.width = calibrated.width;
    camera.height = calibrated.height;
    camera.fx = calibrated.K(0, 0);
    camera.fy = calibrated.K(1, 1);
    camera.cx = calibrated.K(0, 2);
    camera.cy = calibrated.K(1, 2);
    for (double d : calibrated.dist) has_distortion = has_distortion || d != 0;
    if (!a.image_size.empty())
      throw InputError("--image-size: the image size comes from " + a.camera +
                       " (its intrinsics are for that size); leave --image-size out");
  } else {
    const auto [w, h] = a.image_size.empty() ? std::pair{1920, 1080} : parse_size(a.image_size);
    camera = full_frame_camera(w, h, a.focal_mm);
  }
  std::string view_name = "camera-pose";
  if (!a.camera_pose.empty()) {
    const Pose T_base_camera = parse_pose_mm(a.camera_pose, "--camera-pose");
    camera.T_model_camera = plan.T_base_model.inverse() * T_base_camera;
  } else {
    view_name = a.view.empty() ? "three-quarter" : a.view;
    // Upright in the world: the base's z, in the model frame.
    place_camera(camera, parse_view(view_name), model.positions, plan.stations,
                 plan.T_base_model.linear().transpose() * Vec3d::UnitZ());
  }

  ExposureOptions o;
  if (!a.pose_log.empty()) o.pose_log = read_pose_log_in_model(a.pose_log, plan.T_base_model);
  o.frame.mode = parse_frame_mode(a.mode);
  o.frame.color = parse_color_mode(a.color);
  o.frame.line_width_m = a.line_width_mm / 1000;
  PreviewResult r;
  if (!a.frame_log.empty()) {
    // What the display showed: the frames as the live loop drew them, lit when the display
    // reported them, where the measured poses say the display was.
    LiveScene scene;
    scene.model = &model;
    scene.display = display;
    scene.stations = plan.stations;
    scene.T_base_model = plan.T_base_model;
    scene.frame = o.frame;
    const LiveLoop loop(scene);
    r.shown = loop.shown_frames(read_frame_log(a.frame_log));
    if (r.shown.frames.empty())
      throw InputError(a.frame_log + ": no lit frame was shown (" +
                       std::to_string(r.shown.lit_logged) +
                       " lit frames logged): there is no photo to simulate");
    o.shown = r.shown.frames;
    o.pose_log = r.shown.poses;
  }
  o.occlusion = a.occlusion;
  o.uniform_brightness = a.uniform;
  o.kinetic = a.kinetic;
  o.latency_s = a.latency_ms / 1000;
  o.prerendered = a.prerendered;
  o.speed_ripple = a.speed_ripple;
  o.ripple_hz = a.ripple_hz;
  if (!a.calib_error.empty()) {
    const std::vector<double> e = parse_numbers(a.calib_error, 2, "--calib-error", "DEG,MM");
    o.calib_error_deg = e[0];
    o.calib_error_mm = e[1];
  }
  std::size_t lit = 0;
  for (const Station& s : plan.stations) lit += s.lit;
  Progress bar("exposing", lit);
  o.progress = [&](std::size_t done, std::size_t) { bar.update(done); };
  Exposure ex = simulate_exposure(model, display, plan.stations, plan.fps, camera, o);

  Image photo = tone_map(ex, a.ev);
  Image reference = ex.reference;
  std::vector<std::uint16_t> lin =
      a.linear.empty() ? std::vector<std::uint16_t>{} : linear16(ex, a.ev);
  if (has_distortion) {
    photo = distort_image(photo, calibrated);
    reference = distort_image(reference, calibrated);
    if (!lin.empty()) lin = distort_rgb16(lin, ex.width, ex.height, calibrated);
  }
  cv::Mat lin_mat;
  if (!lin.empty()) {
    cv::Mat rgb(ex.height, ex.width, CV_16UC3, lin.data());
    cv::cvtColor(rgb, lin_mat, cv::COLOR_RGB2BGR);
  }
  if (!a.out.empty()) write_image(a.out, photo);
  if (!a.reference.empty()) write_image(a.reference, reference);
  if (!a.compare.empty()) {
    // Reference left, simulated photo right, as the paper's figures.
    cv::Mat side;
    cv::hconcat(to_mat(reference), to_mat(photo), side);
    write_image(a.compare, from_mat(side));
  }
  if (!lin_mat.empty())
    write_atomically(a.linear, [&](const fs::path& tmp) {
      if (!cv::imwrite(tmp.string(), lin_mat)) throw Error("cannot write " + a.linear);
    });

  r.T_base_camera = plan.T_base_model * camera.T_model_camera;
  r.figures = ex.figures;
  r.view = view_name;
  r.width = ex.width;
  r.height = ex.height;
  return r;
}

nlohmann::json preview_json(const PreviewArgs& a, const PreviewResult& r) {
  const ExposureFigures& f = r.figures;
  return {{"plan", a.plan},
          {"view", r.view},
          {"camera_pose", pose_mm_text(r.T_base_camera)},
          {"image_size", {r.width, r.height}},
          {"mode", a.mode},
          {"occlusion", a.occlusion},
          {"uniform_brightness", a.uniform},
          {"kinetic", a.kinetic},
          {"latency_ms", a.latency_ms},
          {"prerendered", a.prerendered},
          {"speed_ripple", a.speed_ripple},
          {"pose_log", a.pose_log},
          {"frame_log", a.frame_log},
          {"frames", f.frames},
          {"exposure_s", f.exposure_s},
          {"mean_error_mm", f.mean_error_mm},
          {"p95_error_mm", f.p95_error_mm},
          {"max_error_mm", f.max_error_mm},
          {"mean_displacement_mm", f.mean_displacement_mm},
          {"coverage", f.coverage},
          {"haze", f.haze},
          {"brightness_cv", f.brightness_cv},
          {"silhouette_iou", f.silhouette_iou},
          {"mean_lit_pixels", f.mean_lit_pixels},
          {"reference_spacing_mm", f.reference_spacing_mm},
          {"haze_frames_skipped", f.haze_frames_skipped},
          {"seconds", f.seconds},
          {"shown", a.frame_log.empty()
                        ? nlohmann::json()
                        : nlohmann::json{{"lit_frames_logged", r.shown.lit_logged},
                                         {"lit_frames_shown", r.shown.frames.size()},
                                         {"not_shown", r.shown.never_shown},
                                         {"presented_estimated", r.shown.presented_estimated},
                                         {"refresh_ms", r.shown.refresh_s * 1e3},
                                         {"long_holds", r.shown.long_holds},
                                         {"longest_hold_ms", r.shown.longest_hold_s * 1e3},
                                         {"poses", r.shown.poses.size()}}}};
}

void print_preview_summary(const PreviewArgs& a, const PreviewResult& r) {
  const ExposureFigures& f = r.figures;
  std::printf(
      "%zu frames (%.1f s exposure), %s view, %d x %d, %s mode%s%s\n"
      "  error to the surface: mean %.3f mm, p95 %.3f mm; displacement %.3f mm\n"
      "  coverage of the visible surface %.4f, silhouette IoU %.4f, brightness CV %.3f, "
      "haze %.3f of the model's light\n"
      "  simulated in %.2f s\n",
      f.frames, f.exposure_s, r.view.c_str(), r.width, r.height, a.mode.c_str(),
      a.occlusion ? ", occlusion" : "", a.uniform ? ", uniform brightness" : "", f.mean_error_mm,
      f.p95_error_mm, f.mean_displacement_mm, f.coverage, f.silhouette_iou, f.brightness_cv, f.haze,
      f.seconds);
  if (!a.frame_log.empty())
    std::printf(
        "  from %s: %zu lit frames shown of %zu logged (%zu replaced by newer ones before the "
        "display showed them)\n",
        a.frame_log.c_str(), r.shown.frames.size(), r.shown.lit_logged, r.shown.never_shown);
  if (!a.frame_log.empty() && r.shown.long_holds > 0)
    std::printf(
        "  warning: %zu lit frames stayed up longer than 1.5 refreshes (up to %.0f ms): the "
        "display stalled, which shows as bright lines and gaps\n",
        r.shown.long_holds, r.shown.longest_hold_s * 1e3);
  if (f.haze_frames_skipped > 0)
    std::printf(
        "  note: %zu frames had the display crossing the camera's plane; their black "
        "level was left out\n",
        f.haze_frames_skipped);
}

void add_preview_options(CLI::App* cmd, PreviewArgs& a) {
  cmd->add_option("--camera", a.camera, "camera.json (intrinsics and distortion)");
  cmd->add_option("--view", a.view, "front, three-quarter (default), side or top");
  cmd->add_option("--camera-pose", a.camera_pose,
                  "T_base_camera as x,y,z (mm),rx,ry,rz (rotation vector, rad), camera z forward");
  cmd->add_option("--image-size", a.image_size, "WIDTHxHEIGHT without --camera (1920x1080)");
  cmd->add_option("--focal-mm", a.focal_mm, "lens on a full-frame sensor, without --camera")
      ->capture_default_str();
  cmd->add_option("--mode", a.mode, "contour or slab")->capture_default_str();
  cmd->add_option("--color", a.color, "solid, texture or normal")->capture_default_str();
  cmd->add_option("--line-width-mm", a.line_width_mm, "contour line width on the display, mm")
      ->capture_default_str();
  cmd->add_flag("--occlusion", a.occlusion, "draw only what the camera sees of the solid model");
  cmd->add_flag("--uniform", a.uniform, "uniform brightness: dim by the local sweep spacing");
  cmd->add_flag("--kinetic", a.kinetic, "kinetic photography: the camera moves, the display stays");
  cmd->add_option("--pose-log", a.pose_log,
                  "recorded display poses, CSV t_s,x_mm,y_mm,z_mm,rx,ry,rz (docs/preview.md)");
  cmd->add_option("--frame-log", a.frame_log,
                  "a shoot's frame log (live --log): the photo of what the display showed; give "
                  "live's --mode/--color/--uniform (the mode is then contour unless given)");
  cmd->add_option("--latency-ms", a.latency_ms, "frames shown this late for their pose")
      ->capture_default_str();
  cmd->add_flag("--prerendered", a.prerendered,
                "frames made beforehand at constant speed instead of from the robot's pose");
  cmd->add_option("--speed-ripple", a.speed_ripple, "robot speed variation, a fraction")
      ->capture_default_str();
  cmd->add_option("--ripple-hz", a.ripple_hz, "frequency of that variation")->capture_default_str();
  cmd->add_option("--calib-error", a.calib_error, "DEG,MM: the display's mount is off by this");
  cmd->add_option("--contrast", a.contrast, "the display's contrast ratio (default: preset's)");
  cmd->add_option("--peak-nits", a.peak_nits, "the display's white, cd/m² (default: preset's)");
  cmd->add_option("--ev", a.ev, "exposure compensation of the photo, stops")->capture_default_str();
  cmd->add_option("--reference", a.reference, "the shaded reference render, .png");
  cmd->add_option("--compare", a.compare, "reference and photo side by side, .png");
  cmd->add_option("--linear", a.linear, "the photo in linear light, 16-bit .png");
}

void add_preview(CLI::App& app, Action& run) {
  auto a = std::make_shared<PreviewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "preview", "The simulated long-exposure photo of a plan, with its fidelity figures");
  cmd->add_option("PLAN", a->plan, "plan.json")->required();
  cmd->add_option("--out", a->out, "the photo, .png")->capture_default_str();
  add_preview_options(cmd, *a);
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, cmd, &run] {
    // live's default mode is contour: a frame log's photo is of what live drew.
    if (!a->frame_log.empty() && cmd->count("--mode") == 0) a->mode = "contour";
    run = [a] {
      const PreviewResult r = run_preview(*a);
      if (a->json)
        print_json(preview_json(*a, r));
      else
        print_preview_summary(*a, r);
      return 0;
    };
  });
}

}  // namespace lightpaint::cli
