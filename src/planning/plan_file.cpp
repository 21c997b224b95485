#include "lightpaint/planning/plan_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "lightpaint/core/display_spec.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"

namespace lightpaint {
namespace {

using json = nlohmann::json;
constexpr double kMm = 1000.0;

json pose_mm(const Pose& T) {
  json a = json::array();
  const Mat4d& m = T.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(c == 3 && r < 3 ? m(r, c) * kMm : m(r, c));
  }
  return a;
}

json vec_mm(const Vec3d& v) {
  return json::array({v.x() * kMm, v.y() * kMm, v.z() * kMm});
}

const char* covariance_name(CovarianceKind k) {
  return k == CovarianceKind::surface ? "surface" : "vertices";
}

}  // namespace

PlanFile plan_file_of(const Plan& p, const std::string& model_file) {
  PlanFile f;
  f.model_file = model_file;
  f.scale = p.scale;
  f.T_base_model = p.T_base_model;
  f.display = p.display;
  f.fps = p.fps;
  f.speed_m_s = p.speed_m_s;
  f.lit_length_m = p.lit_length_m;
  f.stations = p.stations;
  if (p.camera) f.camera = PlanFileCamera{*p.camera, p.view_angle_limit_deg};
  return f;
}

std::string plan_to_json(const Plan& p, const std::string& model_file) {
  json j;
  j["format"] = "lightpaint-plan";
  j["version"] = 1;
  j["units"] = {{"length", "mm"}, {"angle", "deg"}, {"time", "s"}};
  json axes = json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) axes.push_back(p.obb.axes(r, c));
  }
  j["model"] = {{"file", model_file},
                {"scale_mm_per_unit", p.scale * kMm},
                {"T_base_model", pose_mm(p.T_base_model)},
                {"heading_deg", p.heading_rad * 180 / 3.14159265358979323846},
                {"size_mm", 2 * p.obb.half_extent.x() * kMm},
                {"obb",
                 {{"center_mm", vec_mm(p.obb.center)},
                  {"axes", axes},
                  {"extent_mm", vec_mm(p.obb.extent())},
                  {"covariance", covariance_name(p.covariance)}}}};
  j["display"] = {{"name", p.display.name},
                  {"width_px", p.display.width_px},
                  {"height_px", p.display.height_px},
                  {"width_mm", p.display.width_m * kMm},
                  {"height_mm", p.display.height_m * kMm},
                  {"refresh_hz", p.display.refresh_hz},
                  {"outer_width_mm", p.display.outer_width_m() * kMm},
                  {"outer_height_mm", p.display.outer_height_m() * kMm},
                  {"thickness_mm", p.display.thickness_m * kMm}};
  if (p.display.mass_kg > 0) j["display"]["mass_kg"] = p.display.mass_kg;
  const double spacing = p.speed_m_s / p.fps;
  j["timing"] = {{"fps", p.fps},
                 {"speed_mm_s", p.speed_m_s * kMm},
                 {"spacing_mm", spacing * kMm},
                 {"lit_duration_s", p.lit_length_m / p.speed_m_s},
                 {"lit_frames", p.lit_stations},
                 {"empty_lit_frames", p.empty_lit_stations}};
  j["path"] = {{"degree", p.degree_used},
               {"transition_start_mm", p.transition_start_m * kMm},
               {"transition_end_mm", p.transition_end_m * kMm},
               {"max_turn_accel_rad_s2", p.max_turn_accel_rad_s2},
               {"length_mm", p.path_length_m * kMm},
               {"lit_length_mm", p.lit_length_m * kMm},
               {"run_up_mm", p.run_up_m * kMm},
               {"extend_start_mm", p.extend_start_m * kMm},
               {"extend_end_mm", p.extend_end_m * kMm},
               {"twist_deg", p.twist_rad * 180 / 3.14159265358979323846}};
  json stations = json::array();
  for (const Station& st : p.stations) {
    stations.push_back(
        {{"s_mm", st.s * kMm}, {"lit", st.lit}, {"T_model_display", pose_mm(st.T_model_display)}});
  }
  j["stations"] = std::move(stations);
  j["checks"] = {
      {"coverage", p.coverage},
      {"vertex_coverage", p.vertex_coverage},
      {"multiply_swept", p.multiply_swept},
      {"sweep_valid", p.sweep_valid},
      {"min_radius_mm", std::isfinite(p.min_radius_m) ? json(p.min_radius_m * kMm) : json(nullptr)},
      {"lit_half_extent_mm", p.lit_half_extent_m * kMm},
      {"fold_margin_mm",
       std::isfinite(p.fold_margin_m) ? json(p.fold_margin_m * kMm) : json(nullptr)},
      {"fits_display", p.fits_display},
      {"needed_display_fraction", p.needed_display_fraction},
      {"largest_size_mm", p.largest_size_m * kMm},
      {"content_extent_mm", {p.content_extent_m.x() * kMm, p.content_extent_m.y() * kMm}}};
  j["evaluation"] = {
      {"gamma", p.gamma},
      {"display_area_curved_mm2", p.display_area_curved_m2 * kMm * kMm},
      {"display_area_linear_mm2", p.display_area_linear_m2 * kMm * kMm},
      {"obb_face_area_mm2", p.obb_face_area_m2 * kMm * kMm},
      {"predicted_haze", std::isfinite(p.predicted_haze) ? json(p.predicted_haze) : json(nullptr)}};
  j["skeleton"] = {{"points", p.skeleton.points.size()},
                   {"branches", p.branches.branches.size()},
                   {"cycle_breaks", p.branches.cycle_breaks.size()},
                   {"backbone_branches", p.backbone.path.steps.size()},
                   {"pruned_branches", p.backbone.pruned.size()},
                   {"added_branches", p.backbone.added.size()},
                   {"inside_fraction", p.skeleton.inside_fraction},
                   {"proxy_wrapped", p.proxy.wrapped},
                   {"proxy_decimated", p.proxy.decimated}};
  if (p.camera) {
    const PlanCamera& c = *p.camera;
    j["camera"] = {
        {"view", c.view},
        {"T_base_camera", pose_mm(c.T_base_camera)},
        {"width_px", c.width},
        {"height_px", c.height},
        {"fx", c.fx},
        {"fy", c.fy},
        {"cx", c.cx},
        {"cy", c.cy},
        {"max_view_angle_limit_deg", p.view_angle_limit_deg},
        {"max_view_angle_deg", p.max_view_angle_deg},
        {"beyond_view_fraction", p.beyond_view_fraction},
        {"gamma_camera_free",
         std::isfinite(p.gamma_camera_free) ? json(p.gamma_camera_free) : json(nullptr)}};
  }
  j["notes"] = p.notes;
  j["seconds"] = p.seconds;
  try {
    return j.dump(1) + "\n";
  } catch (const nlohmann::json::type_error&) {
    // JSON is UTF-8: a model path that is not cannot be written, nor found again if replaced.
    throw InputError("the model's path " + model_file +
                     " is not valid UTF-8, which a plan file cannot hold: rename the file");
  }
}

namespace {

[[noreturn]] void bad(const std::filesystem::path& path, const std::string& what) {
  throw InputError(path.string() + ": " + what +
                   " (is it a plan.json written by `lightpaint plan`?)");
}

const json& field(const json& j, const char* key, const std::filesystem::path& path,
                  const std::string& where) {
  if (!j.is_object() || !j.contains(key)) bad(path, "missing " + where + key);
  return j.at(key);
}

double number(const json& j, const char* key, const std::filesystem::path& path,
              const std::string& where) {
  const json& v = field(j, key, path, where);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    bad(path, where + key + " is not a number");
  return v.get<double>();
}

Pose pose(const json& a, const std::filesystem::path& path, const std::string& what) {
  if (!a.is_array() || a.size() != 16) bad(path, what + " is not 16 numbers");
  Mat4d m;
  for (int i = 0; i < 16; ++i) {
    if (!a[i].is_number()) bad(path, what + " has a non-number");
    m(i / 4, i % 4) = a[i].get<double>();
  }
  const Mat3d r = m.topLeftCorner<3, 3>();
  if (!m.allFinite() || (r.transpose() * r - Mat3d::Identity()).norm() > 1e-6 ||
      r.determinant() < 0 || (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    bad(path, what + " is not a rigid transform (rotation and translation)");
  }
  Pose T = Pose::Identity();
  T.linear() = r;
  T.translation() = m.topRightCorner<3, 1>() / kMm;
  return T;
}

// The camera the plan was made for (plan_to_json's "camera").
PlanFileCamera read_camera(const json& c, const std::filesystem::path& path) {
  PlanFileCamera r;
  const json& view = field(c, "view", path, "camera.");
  if (!view.is_string()) bad(path, "camera.view is not a string");
  r.camera.view = view.get<std::string>();
  r.camera.T_base_camera =
      pose(field(c, "T_base_camera", path, "camera."), path, "camera.T_base_camera");
  r.camera.width = static_cast<int>(number(c, "width_px", path, "camera."));
  r.camera.height = static_cast<int>(number(c, "height_px", path, "camera."));
  r.camera.fx = number(c, "fx", path, "camera.");
  r.camera.fy = number(c, "fy", path, "camera.");
  r.camera.cx = number(c, "cx", path, "camera.");
  r.camera.cy = number(c, "cy", path, "camera.");
  if (r.camera.width < 16 || r.camera.height < 16 || r.camera.width > 16384 ||
      r.camera.height > 16384 || !(r.camera.fx > 0) || !(r.camera.fy > 0))
    bad(path, "camera: the image must be 16 to 16384 pixels a side and the focal lengths positive");
  r.max_view_angle_deg = number(c, "max_view_angle_limit_deg", path, "camera.");
  if (!(r.max_view_angle_deg > 0 && r.max_view_angle_deg < 90))
    bad(path, "camera.max_view_angle_limit_deg must be between 0 and 90");
  return r;
}

}  // namespace

PlanFile read_plan(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open plan file " + path.string() + ": check the path");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    bad(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "lightpaint-plan")
    bad(path, "not a lightpaint plan");
  if (!j.contains("version") || j["version"] != 1) bad(path, "unsupported plan version");
  PlanFile p;
  const json& model = field(j, "model", path, "");
  const json& file = field(model, "file", path, "model.");
  if (!file.is_string()) bad(path, "model.file is not a string");
  p.model_file = file.get<std::string>();
  p.scale = number(model, "scale_mm_per_unit", path, "model.") / kMm;
  if (!(p.scale > 0)) bad(path, "model.scale_mm_per_unit must be positive");
  p.T_base_model = pose(field(model, "T_base_model", path, "model."), path, "model.T_base_model");
  const json& d = field(j, "display", path, "");
  p.display.name = d.value("name", "custom");
  p.display.width_px = static_cast<int>(number(d, "width_px", path, "display."));
  p.display.height_px = static_cast<int>(number(d, "height_px", path, "display."));
  p.display.width_m = number(d, "width_mm", path, "display.") / kMm;
  p.display.height_m = number(d, "height_mm", path, "display.") / kMm;
  p.display.refresh_hz = number(d, "refresh_hz", path, "display.");
  if (p.display.width_px <= 0 || p.display.height_px <= 0 || !(p.display.width_m > 0) ||
      !(p.display.height_m > 0)) {
    bad(path, "the display's size must be positive");
  }
  // The body around the active area, for the robot's collision check (older plan files do not
  // have it: the active area with a 10 mm bezel, 10 mm thick, as DisplaySpec defaults).
  if (d.contains("outer_width_mm") || d.contains("outer_height_mm") || d.contains("thickness_mm")) {
    p.display.outer_w_m = number(d, "outer_width_mm", path, "display.") / kMm;
    p.display.outer_h_m = number(d, "outer_height_mm", path, "display.") / kMm;
    p.display.thickness_m = number(d, "thickness_mm", path, "display.") / kMm;
    if (!(p.display.outer_w_m >= p.display.width_m) ||
        !(p.display.outer_h_m >= p.display.height_m) || !(p.display.thickness_m > 0) ||
        p.display.outer_w_m > 10 || p.display.outer_h_m > 10 || p.display.thickness_m > 1) {
      bad(path,
          "the display's outer size must hold its active area and its thickness be positive "
          "(display.outer_width_mm, outer_height_mm, thickness_mm; at most 10 m and 1 m)");
    }
  }
  // The device's mass, for the robot's payload (older plan files: the preset's, by name).
  if (d.contains("mass_kg")) {
    p.display.mass_kg = number(d, "mass_kg", path, "display.");
    if (!(p.display.mass_kg > 0 && p.display.mass_kg <= 100))
      bad(path, "display.mass_kg must be more than 0 and at most 100");
  } else {
    try {
      p.display.mass_kg = display_preset(p.display.name).mass_kg;
    } catch (const InputError&) {
      p.display.mass_kg = 0;  // a custom size: unknown
    }
  }
  const json& timing = field(j, "timing", path, "");
  p.fps = number(timing, "fps", path, "timing.");
  p.speed_m_s = number(timing, "speed_mm_s", path, "timing.") / kMm;
  if (!(p.fps > 0) || !(p.speed_m_s > 0))
    bad(path, "timing.fps and timing.speed_mm_s must be positive");
  p.lit_length_m = number(field(j, "path", path, ""), "lit_length_mm", path, "path.") / kMm;
  const json& stations = field(j, "stations", path, "");
  if (!stations.is_array() || stations.empty()) bad(path, "stations must be a non-empty array");
  p.stations.reserve(stations.size());
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const std::string where = "stations[" + std::to_string(i) + "].";
    Station st;
    st.s = number(stations[i], "s_mm", path, where) / kMm;
    const json& lit = field(stations[i], "lit", path, where);
    if (!lit.is_boolean()) bad(path, where + "lit is not true or false");
    st.lit = lit.get<bool>();
    st.T_model_display =
        pose(field(stations[i], "T_model_display", path, where), path, where + "T_model_display");
    if (!p.stations.empty() && !(st.s > p.stations.back().s))
      bad(path, where + "s_mm does not increase");
    p.stations.push_back(st);
  }
  if (j.contains("camera")) p.camera = read_camera(j["camera"], path);
  return p;
}

json plan_summary_json(const Plan& p) {
  auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return {{"gamma", p.gamma},
          {"display_area_curved_mm2", p.display_area_curved_m2 * 1e6},
          {"display_area_linear_mm2", p.display_area_linear_m2 * 1e6},
          {"obb_face_area_mm2", p.obb_face_area_m2 * 1e6},
          {"path_length_mm", p.path_length_m * 1e3},
          {"lit_length_mm", p.lit_length_m * 1e3},
          {"lit_duration_s", p.lit_length_m / p.speed_m_s},
          {"lit_frames", p.lit_stations},
          {"empty_lit_frames", p.empty_lit_stations},
          {"empty_lit_fraction", p.lit_stations ? static_cast<double>(p.empty_lit_stations) /
                                                      static_cast<double>(p.lit_stations)
                                                : 0.0},
          {"max_turn_accel_rad_s2", p.max_turn_accel_rad_s2},
          {"transition_mm", {p.transition_start_m * 1000, p.transition_end_m * 1000}},
          {"heading_deg", p.heading_rad * 180 / std::numbers::pi},
          {"speed_mm_s", p.speed_m_s * 1e3},
          {"stations", p.stations.size()},
          {"coverage", p.coverage},
          {"vertex_coverage", p.vertex_coverage},
          {"multiply_swept", p.multiply_swept},
          {"sweep_valid", p.sweep_valid},
          {"min_radius_mm", finite_or_null(p.min_radius_m * 1e3)},
          {"fold_margin_mm", finite_or_null(p.fold_margin_m * 1e3)},
          {"fits_display", p.fits_display},
          {"needed_display_fraction", p.needed_display_fraction},
          {"largest_size_mm", p.largest_size_m * 1e3},
          {"degree", p.degree_used},
          {"twist_deg", p.twist_rad * 180 / std::numbers::pi},
          {"skeleton_points", p.skeleton.points.size()},
          {"skeleton_inside_fraction", p.skeleton.inside_fraction},
          {"backbone_branches", p.backbone.path.steps.size()},
          {"pruned_branches", p.backbone.pruned.size()},
          {"added_branches", p.backbone.added.size()},
          {"cycle_breaks", p.branches.cycle_breaks.size()},
          {"proxy_wrapped", p.proxy.wrapped},
          {"covariance", p.covariance == CovarianceKind::surface ? "surface" : "vertices"},
          {"camera", p.camera ? json(p.camera->view) : json(nullptr)},
          {"camera_pose", p.camera ? json(pose_mm_text(p.camera->T_base_camera)) : json(nullptr)},
          {"max_view_angle_limit_deg", p.camera ? json(p.view_angle_limit_deg) : json(nullptr)},
          {"max_view_angle_deg", p.camera ? json(p.max_view_angle_deg) : json(nullptr)},
          {"beyond_view_fraction", p.camera ? json(p.beyond_view_fraction) : json(nullptr)},
          {"gamma_camera_free", finite_or_null(p.gamma_camera_free)},
          {"predicted_haze", finite_or_null(p.predicted_haze)},
          {"predicted_silhouette_iou", finite_or_null(p.predicted_silhouette_iou)},
          {"notes", p.notes},
          {"skeleton_seconds", p.skeleton_seconds},
          {"seconds", p.seconds}};
}

std::string plan_summary_text(const Plan& plan) {
  std::ostringstream out;
  out << "planned " << plan.stations.size() << " stations over " << plan.path_length_m * 1e3
      << " mm (lit " << plan.lit_length_m * 1e3 << " mm, " << plan.lit_length_m / plan.speed_m_s
      << " s at " << plan.speed_m_s * 1e3 << " mm/s)\n"
      << "gamma " << plan.gamma << " (display area " << plan.display_area_curved_m2 * 1e6
      << " mm2 curved vs " << plan.display_area_linear_m2 * 1e6 << " mm2 straight)\n"
      << "coverage " << plan.coverage << " of the surface (" << plan.vertex_coverage
      << " of the vertices), sweep " << (plan.sweep_valid ? "valid" : "FOLDS") << ", display "
      << (plan.fits_display ? "fits" : "too small") << " ("
      << static_cast<int>(std::ceil(plan.needed_display_fraction * 100)) << "% used)\n"
      << plan.lit_stations << " lit frames, " << plan.empty_lit_stations
      << " of them empty; the display's turn accelerates at most " << plan.max_turn_accel_rad_s2
      << " rad/s2 (curvature fades " << plan.transition_start_m * 1e3 << " and "
      << plan.transition_end_m * 1e3 << " mm)\n";
  if (plan.camera) {
    out << "camera " << plan.camera->view << ": content seen at up to " << plan.max_view_angle_deg
        << " degrees (limit " << plan.view_angle_limit_deg << "), "
        << plan.beyond_view_fraction * 100 << "% beyond";
    if (std::isfinite(plan.gamma_camera_free))
      out << "; gamma " << plan.gamma << " against " << plan.gamma_camera_free
          << " planned without the camera";
    out << "\n";
  }
  if (std::isfinite(plan.predicted_haze))
    out << "predicted photo (contour mode, as the live display draws by default): haze "
        << plan.predicted_haze << " of the model's light, silhouette IoU "
        << plan.predicted_silhouette_iou << "\n";
  for (const std::string& n : plan.notes) out << "note: " << n << "\n";
  return out.str();
}

}  // namespace lightpaint
