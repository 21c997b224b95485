#include "lightpaint/live/photo.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "lightpaint/core/parse.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/camera_plan.hpp"
#include "lightpaint/live/kinetic.hpp"

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {

// The camera's intrinsics (calibrated, or the full-frame preset) and its pose in the model frame;
// `name` says which.
PinholeCamera photo_camera(const PlanFile& plan, const Mesh& model, const PhotoOptions& o,
                           std::string& name) {
  const bool plan_camera = !o.T_base_camera && plan.camera &&
                           (!o.view || std::string(to_string(*o.view)) == plan.camera->camera.view);
  PinholeCamera camera;
  if (o.camera) {
    camera = pinhole_camera(*o.camera);
  } else {
    const int w = o.width != 0 ? o.width : plan_camera ? plan.camera->camera.width : 1920;
    int h = o.height != 0 ? o.height : 1080;
    if (plan_camera && o.height == 0)  // the plan camera's aspect at the width asked for
      h = static_cast<int>(std::lround(plan.camera->camera.height * static_cast<double>(w) /
                                       plan.camera->camera.width));
    if (w < 16 || h < 16 || w > 16384 || h > 16384)
      throw InputError("the photo (--image-size) must be 16 to 16384 pixels a side, not " +
                       std::to_string(w) + " x " + std::to_string(h));
    if (plan_camera) {
      // The plan camera's lens at the size asked for (a quick look): the same field of view.
      const PlanCamera& pc = plan.camera->camera;
      const double fw = static_cast<double>(w) / pc.width, fh = static_cast<double>(h) / pc.height;
      camera.width = w;
      camera.height = h;
      camera.fx = pc.fx * fw;
      camera.fy = pc.fy * fw;
      camera.cx = (pc.cx + 0.5) * fw - 0.5;
      camera.cy = (pc.cy + 0.5) * fh - 0.5;
    } else {
      if (!(o.focal_mm > 1 && o.focal_mm < 10000))
        throw InputError("the lens's focal length (--focal-mm) must be between 1 and 10000 mm");
      camera = full_frame_camera(w, h, o.focal_mm);
    }
  }
  if (o.T_base_camera) {
    camera.T_model_camera = plan.T_base_model.inverse() * *o.T_base_camera;
    name = "camera-pose";
  } else if (plan_camera) {
    camera.T_model_camera = plan.T_base_model.inverse() * plan.camera->camera.T_base_camera;
    name = "plan camera (" + plan.camera->camera.view + ")";
  } else {
    // Upright in the world: the base's z, in the model frame.
    const View view = o.view.value_or(View::three_quarter);
    place_camera(camera, view, model.positions, plan.stations,
                 plan.T_base_model.linear().transpose() * Vec3d::UnitZ());
    name = std::string(to_string(view));
  }
  return camera;
}

}  // namespace

void check_photo_options(const PhotoOptions& o, bool has_pose_log, bool has_frame_log) {
  if (!has_frame_log) return;
  if (has_pose_log || o.latency.count() != 0 || o.prerendered || o.speed_ripple != 0)
    throw InputError(
        "--frame-log is what happened: leave out --pose-log, --latency-ms, --prerendered and "
        "--speed-ripple (the frame log has the poses and the timing)");
}

Photo simulate_photo(const PlanFile& plan, const Mesh& model, const PhotoOptions& o) {
  check_photo_options(o, !o.pose_log.empty(), !o.frame_log.empty());
  DisplayModel display = display_model(plan.display.name);
  display.spec = plan.display;
  if (o.contrast > 0) display.contrast = o.contrast;
  if (o.peak_nits > 0) display.peak_nits = o.peak_nits;
  Photo r;
  const PinholeCamera camera = photo_camera(plan, model, o, r.view);

  ExposureOptions e;
  const Pose T_model_base = plan.T_base_model.inverse();
  for (const LoggedPose& x : o.pose_log)
    e.pose_log.push_back({x.t_s, T_model_base * x.T_base_tool});
  e.frame = o.frame;
  if (!o.frame_log.empty()) {
    // What the display showed: the frames as the live loop drew them, lit when the display
    // reported them, where the measured poses say the display was.
    LiveScene scene = plan_scene(plan, model, o.frame, false, false);  // the log's poses only
    scene.kinetic = o.kinetic;  // kinetic: the camera's poses, standing for the display's
    scene.display = display;    // with the contrast and brightness asked for
    const LiveLoop loop(scene);
    r.shown = loop.shown_frames(o.frame_log);
    if (r.shown.frames.empty())
      throw InputError(o.frame_log_name + ": no lit frame was shown (" +
                       std::to_string(r.shown.lit_logged) +
                       " lit frames logged): there is no photo to simulate");
    e.shown = r.shown.frames;
    e.pose_log = r.shown.poses;
  }
  e.occlusion = o.occlusion;
  e.uniform_brightness = o.uniform_brightness;
  e.view_compensation = o.view_compensation.value_or(plan.camera.has_value());
  if (plan.camera) e.max_view_angle_rad = plan.camera->max_view_angle_deg * std::numbers::pi / 180;
  e.latency_s = o.latency.count();
  e.prerendered = o.prerendered;
  e.speed_ripple = o.speed_ripple;
  e.ripple_hz = o.ripple_hz;
  e.calib_error_deg = o.calib_error_deg;
  e.calib_error_mm = o.calib_error_mm;
  e.progress = o.progress;
  const Exposure ex = simulate_exposure(model, display, plan.stations, plan.fps, camera, e);

  r.photo = tone_map(ex, o.ev);
  r.reference = ex.reference;
  if (o.linear) r.linear = linear16(ex, o.ev);
  bool distorted = false;
  if (o.camera)
    for (double d : o.camera->dist) distorted = distorted || d != 0;
  if (distorted) {
    r.photo = distort_image(r.photo, *o.camera);
    r.reference = distort_image(r.reference, *o.camera);
    if (!r.linear.empty()) r.linear = distort_rgb16(r.linear, ex.width, ex.height, *o.camera);
  }
  r.width = ex.width;
  r.height = ex.height;
  r.T_base_camera = plan.T_base_model * camera.T_model_camera;
  r.figures = ex.figures;
  return r;
}

ExposureFigures predict_photo(const PlanFile& plan, const Mesh& model) {
  PlanFile quick = plan;
  std::size_t lit = 0;
  for (const Station& s : plan.stations) lit += s.lit;
  const std::size_t k = std::max<std::size_t>(1, (lit + 239) / 240);
  quick.stations.clear();
  std::size_t seen = 0;
  for (const Station& s : plan.stations) {
    if (s.lit && seen++ % k != 0) continue;
    quick.stations.push_back(s);
  }
  quick.fps = plan.fps / static_cast<double>(k);
  PhotoOptions o;
  o.width = 480;  // the plan camera's lens scaled to it (its aspect kept), or a full-frame camera
  o.height = plan.camera ? 0 : 270;
  return simulate_photo(quick, model, o).figures;
}

std::string haze_note(const ExposureFigures& predicted, const std::string& display_name) {
  if (!(predicted.haze > 1)) return {};
  return format_text(
      "the display's black glow will outshine the model in the photo (predicted haze %.2f of "
      "the model's light, %s): use an OLED display (--display ipad-pro-13 or ipad-pro-11: true "
      "black), or draw more light per frame (--mode slab at the shoot, a wider --line-width-mm); "
      "the exposure's length does not change the ratio",
      predicted.haze, display_name.c_str());
}

void predict_for_plan(Plan& plan, const Mesh& model) {
  const ExposureFigures f =
      predict_photo(plan_file_of(plan, "(in memory)"), scaled_model(model, plan.scale));
  plan.predicted_haze = f.haze;
  plan.predicted_silhouette_iou = f.silhouette_iou;
  if (const std::string note = haze_note(f, plan.display.name); !note.empty())
    plan.notes.push_back(note);
}

nlohmann::json photo_json(const Photo& photo, const PhotoOptions& o) {
  const ExposureFigures& f = photo.figures;
  const ShownSweep& shown = photo.shown;
  return {{"view", photo.view},
          {"camera_pose", pose_mm_text(photo.T_base_camera)},
          {"image_size", {photo.width, photo.height}},
          {"mode", std::string(to_string(o.frame.mode))},
          {"occlusion", o.occlusion},
          {"uniform_brightness", o.uniform_brightness},
          {"kinetic", o.kinetic.has_value()},
          {"latency_ms", o.latency.count() * 1e3},
          {"prerendered", o.prerendered},
          {"speed_ripple", o.speed_ripple},
          {"frames", f.frames},
          {"exposure_s", f.exposure_s},
          {"mean_error_mm", f.mean_error_mm},
          {"p95_error_mm", f.p95_error_mm},
          {"max_error_mm", f.max_error_mm},
          {"mean_displacement_mm", f.mean_displacement_mm},
          {"coverage", f.coverage},
          {"haze", f.haze},
          {"brightness_cv", f.brightness_cv},
          {"received_cv", f.received_cv},
          {"view_compensation", f.view_compensated},
          {"view_clipped", f.view_compensated ? nlohmann::json(f.view_clipped) : nlohmann::json()},
          {"largest_view_angle_deg",
           f.view_compensated ? nlohmann::json(f.largest_view_angle_deg) : nlohmann::json()},
          {"silhouette_iou", f.silhouette_iou},
          {"colour", f.colour ? nlohmann::json{{"photo_rgb", f.photo_rgb},
                                               {"surface_rgb", f.surface_rgb},
                                               {"hue_error_deg", f.hue_error_deg},
                                               {"saturation_ratio", f.saturation_ratio}}
                              : nlohmann::json()},
          {"mean_lit_pixels", f.mean_lit_pixels},
          {"reference_spacing_mm", f.reference_spacing_mm},
          {"haze_frames_skipped", f.haze_frames_skipped},
          {"seconds", f.seconds},
          {"shown", o.frame_log.empty()
                        ? nlohmann::json()
                        : nlohmann::json{{"lit_frames_logged", shown.lit_logged},
                                         {"lit_frames_shown", shown.frames.size()},
                                         {"not_shown", shown.never_shown},
                                         {"presented_estimated", shown.presented_estimated},
                                         {"refresh_ms", shown.refresh_s * 1e3},
                                         {"long_holds", shown.long_holds},
                                         {"longest_hold_ms", shown.longest_hold_s * 1e3},
                                         {"poses", shown.poses.size()}}}};
}

std::string photo_summary_text(const Photo& photo, const PhotoOptions& o) {
  const ExposureFigures& f = photo.figures;
  const ShownSweep& shown = photo.shown;
  const std::string& view = photo.view;
  std::string s = format_text(
      "%zu frames (%.1f s exposure), %s view, %d x %d, %s mode%s%s\n"
      "  error to the surface: mean %.3f mm, p95 %.3f mm; displacement %.3f mm\n"
      "  coverage of the visible surface %.4f, silhouette IoU %.4f, brightness CV %.3f, "
      "haze %.3f of the model's light\n"
      "  simulated in %.2f s\n",
      f.frames, f.exposure_s, view.c_str(), photo.width, photo.height,
      std::string(to_string(o.frame.mode)).c_str(), o.occlusion ? ", occlusion" : "",
      o.uniform_brightness ? ", uniform brightness" : "", f.mean_error_mm, f.p95_error_mm,
      f.mean_displacement_mm, f.coverage, f.silhouette_iou, f.brightness_cv, f.haze, f.seconds);
  if (f.colour)
    s += format_text(
        "  colour: hue %.1f degrees from the surface's mean colour, saturation %.2f of its\n",
        f.hue_error_deg, f.saturation_ratio);
  if (!o.frame_log.empty())
    s += format_text(
        "  from %s: %zu lit frames shown of %zu logged (%zu replaced by newer ones before the "
        "display showed them)\n",
        o.frame_log_name.c_str(), shown.frames.size(), shown.lit_logged, shown.never_shown);
  if (!o.frame_log.empty() && shown.long_holds > 0)
    s += format_text(
        "  warning: %zu lit frames stayed up longer than 1.5 refreshes (up to %.0f ms): the "
        "display stalled, which shows as bright lines and gaps\n",
        shown.long_holds, shown.longest_hold_s * 1e3);
  s += format_text("  light received by the camera per unit of visible surface: CV %.3f\n",
                   f.received_cv);
  if (f.view_compensated)
    s += format_text(
        "  view-compensated: %.1f%% of the contours clipped at full value (seen beyond the "
        "limit; up to %.0f degrees)\n",
        f.view_clipped * 100, f.largest_view_angle_deg);
  if (f.haze_frames_skipped > 0)
    s += format_text(
        "  note: %zu frames had the display crossing the camera's plane; their black "
        "level was left out\n",
        f.haze_frames_skipped);
  return s;
}

void check_photo_files(const PhotoFiles& files) {
  const std::pair<const std::filesystem::path*, const char*> named[] = {
      {&files.photo, "--out"},
      {&files.reference, "--reference"},
      {&files.compare, "--compare"},
      {&files.linear, "--linear"}};
  for (const auto& [path, flag] : named) {
    if (path->empty()) continue;
    if (path->extension() != ".png")
      throw InputError(std::string(flag) + " " + path->string() + ": the file must be a .png");
    const std::filesystem::path dir = std::filesystem::absolute(*path).parent_path();
    if (!std::filesystem::is_directory(dir))
      throw InputError(std::string(flag) + " " + path->string() + ": the folder " + dir.string() +
                       " does not exist; create it first");
  }
}

Photo preview_plan(const std::filesystem::path& plan_file, const PhotoOptions& options,
                   const PhotoFiles& files) {
  check_photo_files(files);
  PlanFile plan;
  PhotoOptions o = options;
  if (is_kinetic_file(plan_file)) {
    // Kinetic photography: the rig's lens at the viewpoint's virtual camera.
    if (o.camera || o.T_base_camera || o.view)
      throw InputError(plan_file.string() +
                       " is a kinetic file: its camera is the rig's lens at the viewpoint's "
                       "virtual camera; leave out --camera, --camera-pose and --view (choose "
                       "the viewpoint with --viewpoint)");
    const KineticFile k = read_kinetic(plan_file);
    kinetic_photo_options(k, o.kinetic_viewpoint, o);
    plan = k.plan;
  } else {
    plan = read_plan(plan_file);
  }
  const Mesh model = scaled_model(load_model(plan.model_file).mesh, plan.scale);
  Photo photo = simulate_photo(plan, model, o);
  if (!files.photo.empty()) write_image(files.photo, photo.photo);
  if (!files.reference.empty()) write_image(files.reference, photo.reference);
  if (!files.compare.empty())
    write_image(files.compare, side_by_side(photo.reference, photo.photo));
  if (!files.linear.empty() && !photo.linear.empty())
    write_png16(files.linear, photo.width, photo.height, photo.linear.data());
  return photo;
}

}  // namespace lightpaint
