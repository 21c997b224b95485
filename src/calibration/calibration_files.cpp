#include "lightpaint/calibration/calibration_files.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"

namespace lightpaint {

namespace {
using json = nlohmann::json;
namespace fs = std::filesystem;

json read_json(const fs::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open " + what + " " + path.string() + ": check the path");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string() + " is not valid JSON (" + e.what() + ")");
  }
}

const json& field(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(where + ": missing \"" + key + "\"");
  return j.at(key);
}

double number(const json& j, const std::string& where) {
  if (!j.is_number()) throw InputError(where + ": expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(where + ": not a finite number");
  return v;
}

int integer(const json& j, const std::string& where) {
  if (!j.is_number_integer()) throw InputError(where + ": expected a whole number");
  return j.get<int>();
}

std::vector<double> numbers(const json& j, std::size_t count, const std::string& where) {
  if (!j.is_array() || j.size() != count)
    throw InputError(where + ": expected an array of " + std::to_string(count) + " numbers");
  std::vector<double> v;
  for (std::size_t i = 0; i < count; ++i)
    v.push_back(number(j[i], where + "[" + std::to_string(i) + "]"));
  return v;
}

json pose_json(const Pose& T) {
  const auto m = row_major(T);
  return json(std::vector<double>(m.begin(), m.end()));
}

json camera_json(const CameraModel& c) {
  std::vector<double> K;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) K.push_back(c.K(r, col));
  return {{"image_size", {c.width, c.height}},
          {"K", K},
          {"dist", std::vector<double>(c.dist.begin(), c.dist.end())}};
}

json board_json(const Board& b) {
  json j = {{"cols", b.cols}, {"rows", b.rows}, {"square_mm", b.square_m * 1000}};
  if (b.origin_display_m)
    j["origin_display_mm"] = {b.origin_display_m->x() * 1000, b.origin_display_m->y() * 1000};
  return j;
}

// A file's "setup" value (display-on-robot or camera-on-robot); `w` names the file.
Setup setup_of(const json& v, const std::string& w) {
  if (!v.is_string()) throw InputError(w + ": \"setup\" must be a string");
  try {
    return parse_setup(v.get<std::string>());
  } catch (const InputError& e) {
    throw InputError(w + ": " + e.what());
  }
}

// A board object (cols, rows, square_mm, origin_display_mm) of file `w`.
Board board_from_json(const json& b, const std::string& w) {
  Board board;
  board.cols = integer(field(b, "cols", w + ": board"), w + ": board.cols");
  board.rows = integer(field(b, "rows", w + ": board"), w + ": board.rows");
  if (board.cols < 2 || board.rows < 2 || board.cols > 100 || board.rows > 100)
    throw InputError(w + ": board.cols and board.rows must be 2 to 100 inner corners");
  const double square_mm = number(field(b, "square_mm", w + ": board"), w + ": board.square_mm");
  if (!(square_mm > 0)) throw InputError(w + ": board.square_mm must be positive");
  if (square_mm < 1)
    throw InputError(w + ": board.square_mm is " + std::to_string(square_mm) +
                     ": that looks like metres; give the square's size in millimetres");
  if (square_mm > 1000)
    throw InputError(w + ": board.square_mm over a metre is not a chessboard square");
  board.square_m = square_mm / 1000;
  if (b.contains("origin_display_mm")) {
    const auto o = numbers(b["origin_display_mm"], 2, w + ": board.origin_display_mm");
    board.origin_display_m = Vec2d(o[0] / 1000, o[1] / 1000);
  }
  return board;
}

json optional_number(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}
}  // namespace

CameraModel camera_from_json(const json& j, const std::string& w) {
  CameraModel c;
  const auto size = numbers(field(j, "image_size", w), 2, w + ": image_size");
  c.width = static_cast<int>(size[0]);
  c.height = static_cast<int>(size[1]);
  if (c.width != size[0] || c.height != size[1] || c.width < 16 || c.height < 16 ||
      c.width > 100000 || c.height > 100000)
    throw InputError(w + ": image_size must be two whole numbers of pixels (16 to 100000)");
  const auto K = numbers(field(j, "K", w), 9, w + ": K");
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K(r, col) = K[static_cast<std::size_t>(r * 3 + col)];
  if (!(c.K(0, 0) > 0 && c.K(1, 1) > 0) || c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 ||
      c.K(2, 2) != 1)
    throw InputError(w + ": K must be [fx, s, cx, 0, fy, cy, 0, 0, 1] with fx, fy > 0 (pixels)");
  const auto d = numbers(field(j, "dist", w), 5, w + ": dist (k1, k2, p1, p2, k3)");
  for (std::size_t i = 0; i < 5; ++i) c.dist[i] = d[i];
  return c;
}

nlohmann::json camera_model_json(const CameraModel& camera) {
  return camera_json(camera);
}

CameraModel read_camera_file(const fs::path& path) {
  return camera_from_json(read_json(path, "camera file"), path.string());
}

std::string camera_model_to_json(const CameraModel& camera) {
  return camera_json(camera).dump(2) + "\n";
}

std::string camera_to_json(const CameraCalibration& cal, const Board& board) {
  json j = camera_json(cal.camera);
  j["rms_px"] = cal.rms_px;
  j["board"] = board_json(board);
  j["views_used"] = cal.views_used;
  json views = json::array();
  for (const auto& v : cal.views) {
    json e = {{"image", v.name}, {"used", v.used}};
    if (v.used)
      e["rms_px"] = v.rms_px;
    else
      e["reason"] = v.reason;
    views.push_back(e);
  }
  j["views"] = views;
  return j.dump(2) + "\n";
}

// A sample's robot pose: `robot_pose_mm` (x, y, z in millimetres, as the pendant shows it),
// `robot_pose_m` (metres, as the controller reports it) or `robot_pose` (the old name of
// robot_pose_m); the rotation vector in radians in each. Returned in metres.
URPose sample_robot_pose(const json& s, const std::string& where) {
  const bool mm = s.contains("robot_pose_mm"), m = s.contains("robot_pose_m"),
             old = s.contains("robot_pose");
  if (mm + m + old != 1)
    throw InputError(where +
                     ": give the robot's pose once: \"robot_pose_mm\" (millimetres, as "
                     "the pendant shows it) or \"robot_pose_m\" (metres, as the controller "
                     "reports it)" +
                     (mm + m + old > 1 ? ", not both" : ""));
  const std::string key = mm ? "robot_pose_mm" : m ? "robot_pose_m" : "robot_pose";
  const auto p = numbers(s[key], 6, where + "." + key);
  const double reach = std::hypot(p[0], p[1], p[2]);
  if (!mm && reach > 5)
    throw InputError(where + "." + key + " is " + std::to_string(reach) +
                     " from the base: that looks like millimetres; name it robot_pose_mm");
  if (mm && reach < 5)
    throw InputError(where + ".robot_pose_mm is " + std::to_string(reach) +
                     " mm from the base: that looks like metres; name it robot_pose_m");
  if (std::hypot(p[3], p[4], p[5]) > 2 * M_PI + 1e-6)
    throw InputError(where + "." + key +
                     "'s rotation vector is longer than 2 pi: that looks like degrees; UR's "
                     "rotation vector is in radians");
  const double scale = mm ? 1e-3 : 1.0;
  return {p[0] * scale, p[1] * scale, p[2] * scale, p[3], p[4], p[5]};
}

SamplesFile read_samples(const fs::path& path) {
  const json j = read_json(path, "samples file");
  const std::string w = path.string();
  SamplesFile f;
  if (j.contains("setup")) f.setup = setup_of(j["setup"], w);
  f.board = board_from_json(field(j, "board", w), w);
  const json& ss = field(j, "samples", w);
  if (!ss.is_array() || ss.empty()) throw InputError(w + ": samples must be a non-empty array");
  const fs::path folder = path.parent_path();
  for (std::size_t i = 0; i < ss.size(); ++i) {
    const std::string where = w + ": samples[" + std::to_string(i) + "]";
    const json& s = ss[i];
    SampleEntry e;
    e.robot_pose = sample_robot_pose(s, where);
    const bool has_image = s.contains("image"), has_corners = s.contains("corners");
    if (has_image == has_corners)
      throw InputError(where + ": give either \"image\" (a file) or \"corners\" (pixels), not " +
                       (has_image ? "both" : "neither"));
    if (has_image) {
      if (!s["image"].is_string()) throw InputError(where + ".image must be a file name");
      fs::path img = s["image"].get<std::string>();
      e.image = img.is_absolute() ? img : folder / img;
    } else {
      const json& c = s["corners"];
      const auto n = static_cast<std::size_t>(f.board.corner_count());
      if (!c.is_array() || c.size() != n)
        throw InputError(where + ".corners must hold the board's " + std::to_string(n) + " (" +
                         std::to_string(f.board.cols) + " x " + std::to_string(f.board.rows) +
                         ") corners, row by row; got " +
                         (c.is_array() ? std::to_string(c.size()) : "no array"));
      std::vector<Vec2d> corners;
      for (std::size_t k = 0; k < n; ++k) {
        const auto uv = numbers(c[k], 2, where + ".corners[" + std::to_string(k) + "]");
        corners.emplace_back(uv[0], uv[1]);
      }
      e.corners = std::move(corners);
    }
    f.samples.push_back(std::move(e));
  }
  return f;
}

std::string samples_to_json(const SamplesFile& f, const fs::path& folder) {
  json j;
  j["setup"] = std::string(to_string(f.setup));
  j["board"] = board_json(f.board);
  json ss = json::array();
  for (const SampleEntry& e : f.samples) {
    json s = {{"robot_pose_m", std::vector<double>(e.robot_pose.begin(), e.robot_pose.end())}};
    if (e.image) {
      const fs::path rel = e.image->lexically_relative(folder);
      s["image"] = (rel.empty() || *rel.begin() == "..") ? e.image->string() : rel.string();
    } else if (e.corners) {
      json c = json::array();
      for (const Vec2d& p : *e.corners) c.push_back({p.x(), p.y()});
      s["corners"] = c;
    }
    ss.push_back(s);
  }
  j["samples"] = ss;
  return j.dump(1) + "\n";
}

std::vector<HandEyeSample> load_hand_eye_samples(
    const SamplesFile& file, const CameraModel& camera, const std::string& file_name,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<HandEyeSample> out;
  for (std::size_t i = 0; i < file.samples.size(); ++i) {
    const SampleEntry& e = file.samples[i];
    HandEyeSample s;
    s.T_base_ee = pose_from_ur(e.robot_pose);
    if (e.image) {
      s.name = e.image->filename().string();
      const Image img = read_image(*e.image);
      if (img.width != camera.width || img.height != camera.height)
        throw InputError(file_name + ": samples[" + std::to_string(i) + "] image " +
                         e.image->string() + " is " + std::to_string(img.width) + " x " +
                         std::to_string(img.height) + " px but the camera file is for " +
                         std::to_string(camera.width) + " x " + std::to_string(camera.height) +
                         ": use the camera calibration of this camera and resolution");
      Detection d = detect_chessboard(img, file.board.cols, file.board.rows);
      if (d.found()) s.corners = std::move(d.corners);
    } else {
      s.name = "sample " + std::to_string(i + 1);
      s.corners = *e.corners;
    }
    out.push_back(std::move(s));
    if (progress) progress(i + 1, file.samples.size());
  }
  return out;
}

RosTransform ros_transform(const Pose& T) {
  RosTransform out;
  out.translation_m = T.translation();
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  out.quaternion_xyzw = q.coeffs();  // Eigen stores x, y, z, w
  const Vec3d ypr = T.linear().eulerAngles(2, 1, 0);
  out.rpy = Vec3d(ypr[2], ypr[1], ypr[0]);
  return out;
}

std::pair<std::pair<std::string, std::string>, std::pair<std::string, std::string>> ros_frames(
    Setup setup) {
  if (setup == Setup::display_on_robot)
    return {{"tool0", "display"}, {"base", "camera_optical_frame"}};
  return {{"tool0", "camera_optical_frame"}, {"base", "display"}};
}

std::string static_transform_publisher(const Pose& T, const std::string& parent,
                                       const std::string& child) {
  const RosTransform r = ros_transform(T);
  const Vec3d& t = r.translation_m;
  const Eigen::Vector4d& q = r.quaternion_xyzw;
  return format_text(
      "ros2 run tf2_ros static_transform_publisher --x %.6f --y %.6f --z %.6f --qx %.9f "
      "--qy %.9f --qz %.9f --qw %.9f --frame-id %s --child-frame-id %s",
      t.x(), t.y(), t.z(), q[0], q[1], q[2], q[3], parent.c_str(), child.c_str());
}

std::string urdf_joint(const Pose& T, const std::string& parent, const std::string& child) {
  const RosTransform r = ros_transform(T);
  const Vec3d& t = r.translation_m;
  return format_text(
      "<joint name=\"%s_to_%s\" type=\"fixed\">\n  <parent link=\"%s\"/>\n  <child "
      "link=\"%s\"/>\n  <origin xyz=\"%.6f %.6f %.6f\" rpy=\"%.9f %.9f %.9f\"/>\n</joint>",
      parent.c_str(), child.c_str(), parent.c_str(), child.c_str(), t.x(), t.y(), t.z(), r.rpy.x(),
      r.rpy.y(), r.rpy.z());
}

namespace {
json ros_json(const Pose& T, const std::pair<std::string, std::string>& frames) {
  const RosTransform r = ros_transform(T);
  return {
      {"parent", frames.first},
      {"child", frames.second},
      {"translation_m", {r.translation_m.x(), r.translation_m.y(), r.translation_m.z()}},
      {"quaternion_xyzw",
       {r.quaternion_xyzw[0], r.quaternion_xyzw[1], r.quaternion_xyzw[2], r.quaternion_xyzw[3]}},
      {"rpy", {r.rpy.x(), r.rpy.y(), r.rpy.z()}},
      {"static_transform_publisher", static_transform_publisher(T, frames.first, frames.second)},
      {"urdf_joint", urdf_joint(T, frames.first, frames.second)}};
}
}  // namespace

std::string hand_eye_to_json(const HandEyeResult& r, const Board& board) {
  const auto [mounted, fixed] = transform_names(r.setup);
  json j;
  j["setup"] = std::string(to_string(r.setup));
  j["method"] = std::string(to_string(r.method));
  j[mounted] = pose_json(r.T_ee_mounted);
  j[fixed] = pose_json(r.T_base_fixed);
  j["frame"] = r.in_display_frame ? "display" : "board";
  j["board"] = board_json(board);
  j["rms_px"] = r.rms_px;
  j["corner_sigma_px"] = r.corner_sigma_px > 0 ? json(r.corner_sigma_px) : json(nullptr);
  j["rotation_std_deg"] = {{mounted, optional_number(r.rotation_std_deg[0])},
                           {fixed, optional_number(r.rotation_std_deg[1])}};
  j["translation_std_mm"] = {{mounted, optional_number(r.translation_std_mm[0])},
                             {fixed, optional_number(r.translation_std_mm[1])}};
  j["samples_used"] = r.samples_used;
  j["pairs_used"] = r.pairs_used;
  json rejected = json::array(), samples = json::array();
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const auto& s = r.samples[i];
    if (s.used)
      samples.push_back({{"index", i}, {"name", s.name}, {"rms_px", s.rms_px}});
    else
      rejected.push_back({{"index", i}, {"name", s.name}, {"reason", s.reason}});
  }
  j["samples"] = samples;
  j["rejected"] = rejected;
  j["warnings"] = r.warnings;
  const auto [mounted_frames, fixed_frames] = ros_frames(r.setup);
  j["ros"] = {{mounted, ros_json(r.T_ee_mounted, mounted_frames)},
              {fixed, ros_json(r.T_base_fixed, fixed_frames)}};
  return j.dump(2) + "\n";
}

namespace {
// The setup and transforms of a handeye.json (or truth.json) object of file `where`.
HandEyeFile hand_eye_from_json(const json& j, const std::string& where) {
  HandEyeFile f;
  f.setup = setup_of(field(j, "setup", where), where);
  const auto [mounted, fixed] = transform_names(f.setup);
  f.T_ee_mounted =
      pose_from_row_major(numbers(field(j, mounted.c_str(), where), 16, where + ": " + mounted),
                          where + ": " + mounted);
  f.T_base_fixed = pose_from_row_major(
      numbers(field(j, fixed.c_str(), where), 16, where + ": " + fixed), where + ": " + fixed);
  if (j.contains("frame")) f.in_display_frame = j.at("frame") == "display";
  return f;
}
}  // namespace

HandEyeFile read_hand_eye_file(const fs::path& path) {
  return hand_eye_from_json(read_json(path, "hand-eye file"), path.string());
}

StudioScene read_studio_truth(const fs::path& path) {
  const json j = read_json(path, "studio truth file");
  const std::string w = path.string();
  const HandEyeFile cell = hand_eye_from_json(j, w);  // the same setup and transforms
  StudioScene s;
  s.setup = cell.setup;
  s.camera = camera_from_json(field(j, "camera", w), w + ": camera");
  s.board = board_from_json(field(j, "board", w), w);
  if (j.contains("display")) {
    const json& d = j["display"];
    DisplaySpec spec;
    spec.name = d.value("name", "");
    spec.width_px = integer(field(d, "width_px", w + ": display"), w + ": display.width_px");
    spec.height_px = integer(field(d, "height_px", w + ": display"), w + ": display.height_px");
    spec.width_m = number(field(d, "width_mm", w + ": display"), w + ": display.width_mm") / 1000;
    spec.height_m =
        number(field(d, "height_mm", w + ": display"), w + ": display.height_mm") / 1000;
    s.display = spec;
  }
  const bool in_display = cell.in_display_frame && s.board.origin_display_m.has_value();
  const Pose D = in_display ? s.board.T_display_board() : Pose::Identity();
  s.T_ee_board_or_camera =
      s.setup == Setup::display_on_robot ? Pose(cell.T_ee_mounted * D) : cell.T_ee_mounted;
  s.T_base_fixed =
      s.setup == Setup::camera_on_robot ? Pose(cell.T_base_fixed * D) : cell.T_base_fixed;
  return s;
}

std::string studio_truth_to_json(const StudioScene& s) {
  const auto [mounted, fixed] = transform_names(s.setup);
  json j;
  j["setup"] = std::string(to_string(s.setup));
  j[mounted] = pose_json(s.true_mounted());
  j[fixed] = pose_json(s.true_fixed());
  j["frame"] = s.board.origin_display_m ? "display" : "board";
  j["camera"] = camera_json(s.camera);
  j["board"] = board_json(s.board);
  if (s.display)
    j["display"] = {{"name", s.display->name},
                    {"width_px", s.display->width_px},
                    {"height_px", s.display->height_px},
                    {"width_mm", s.display->width_m * 1000},
                    {"height_mm", s.display->height_m * 1000}};
  json poses = json::array();
  for (const Pose& T : s.T_base_ee_true) {
    const auto p = ur_from_pose(T);
    poses.push_back(std::vector<double>(p.begin(), p.end()));
  }
  j["robot_poses_true"] = poses;
  return j.dump(2) + "\n";
}

CameraCalibration calibrate_camera_from_images(
    const std::vector<std::filesystem::path>& images, const Board& board,
    const CameraCalibrationOptions& options,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<CameraView> views;
  int width = 0, height = 0;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Image img = read_image(images[i]);
    if (width == 0) {
      width = img.width;
      height = img.height;
    } else if (img.width != width || img.height != height) {
      throw InputError(images[i].string() + " is " + std::to_string(img.width) + " x " +
                       std::to_string(img.height) + " px, the first image " +
                       std::to_string(width) + " x " + std::to_string(height) +
                       ": calibrate one camera at one resolution at a time");
    }
    views.push_back({images[i].string(), detect_chessboard(img, board.cols, board.rows)});
    if (progress) progress(i + 1, images.size());
  }
  return calibrate_camera(views, board, width, height, options);
}

std::string pattern_text(const Pattern& p, const std::string& board_json) {
  return format_text(
      "%d x %d inner corners, squares of %d px = %.4f mm (%.4f mm across rows)\n"
      "first inner corner at pixel (%d, %d), at (%.4f, %.4f) mm in the display frame\n"
      "show it full screen, without scaling; put this in samples.json:\n  \"board\": %s\n",
      p.board.cols, p.board.rows, p.square_px, p.board.square_m * 1000, p.square_y_m * 1000,
      p.first_corner_px.x(), p.first_corner_px.y(), p.board.origin_display_m->x() * 1000,
      p.board.origin_display_m->y() * 1000, board_json.c_str());
}

std::string pattern_to_json(const Pattern& p, const DisplaySpec& d) {
  const json origin = {p.board.origin_display_m->x() * 1000, p.board.origin_display_m->y() * 1000};
  const json j = {{"display", d.name},
                  {"width_px", d.width_px},
                  {"height_px", d.height_px},
                  {"cols", p.board.cols},
                  {"rows", p.board.rows},
                  {"square_px", p.square_px},
                  {"square_mm", p.board.square_m * 1000},
                  {"square_y_mm", p.square_y_m * 1000},
                  {"first_corner_px", {p.first_corner_px.x(), p.first_corner_px.y()}},
                  {"origin_display_mm", origin},
                  {"board",
                   {{"cols", p.board.cols},
                    {"rows", p.board.rows},
                    {"square_mm", p.board.square_m * 1000},
                    {"origin_display_mm", origin}}}};
  return j.dump(2);
}

namespace {
json ur_json(const Pose& T) {
  const URPose p = ur_from_pose(T);
  return std::vector<double>(p.begin(), p.end());
}

Pose ur_pose_field(const json& j, const std::string& where) {
  const auto v = numbers(j, 6, where + " (UR x, y, z in metres, rx, ry, rz in radians)");
  URPose p{};
  for (std::size_t k = 0; k < 6; ++k) p[k] = v[k];
  if (std::abs(p[0]) > 10 || std::abs(p[1]) > 10 || std::abs(p[2]) > 10)
    throw InputError(where + ": a position over 10 m: the file's robot poses are in metres");
  return pose_from_ur(p);
}
}  // namespace

std::string poses_to_json(const PosesFile& f) {
  json list = json::array();
  for (const Pose& T : f.poses) list.push_back(ur_json(T));
  json j = {{"setup", std::string(to_string(f.setup))}, {"robot_poses_m", list}};
  if (f.T_base_fixed_guess) j["fixed_guess_m"] = ur_json(*f.T_base_fixed_guess);
  if (f.T_ee_mounted_guess) j["mount_guess_m"] = ur_json(*f.T_ee_mounted_guess);
  if (!f.display.empty()) j["display"] = f.display;
  j["board"] = {{"cols", f.cols}, {"rows", f.rows}};
  return j.dump(1) + "\n";
}

PosesFile read_poses_file(const fs::path& path) {
  const json j = read_json(path, "poses file");
  const std::string w = path.string();
  PosesFile f;
  f.setup = setup_of(field(j, "setup", w), w);
  const json& list = field(j, "robot_poses_m", w);
  if (!list.is_array() || list.empty())
    throw InputError(w + ": robot_poses_m must be a non-empty array of UR poses");
  for (std::size_t i = 0; i < list.size(); ++i)
    f.poses.push_back(ur_pose_field(list[i], w + ": robot_poses_m[" + std::to_string(i) + "]"));
  if (j.contains("fixed_guess_m"))
    f.T_base_fixed_guess = ur_pose_field(j["fixed_guess_m"], w + ": fixed_guess_m");
  if (j.contains("mount_guess_m"))
    f.T_ee_mounted_guess = ur_pose_field(j["mount_guess_m"], w + ": mount_guess_m");
  if (j.contains("display")) {
    if (!j["display"].is_string()) throw InputError(w + ": display must be a string");
    f.display = j["display"].get<std::string>();
  }
  if (j.contains("board")) {
    f.cols = integer(field(j["board"], "cols", w + ": board"), w + ": board.cols");
    f.rows = integer(field(j["board"], "rows", w + ": board"), w + ": board.rows");
  }
  return f;
}

void write_studio_folder(const StudioScene& s, const std::filesystem::path& dir, bool corner_sets,
                         std::uint64_t seed,
                         const std::function<void(std::size_t, std::size_t)>& progress) {
  std::filesystem::create_directories(dir);
  SamplesFile f;
  f.setup = s.setup;
  f.board = s.board;
  for (std::size_t i = 0; i < s.T_base_ee.size(); ++i) {
    SampleEntry e;
    e.robot_pose = ur_from_pose(s.T_base_ee[i]);
    if (corner_sets) {
      e.corners = s.corners[i];
    } else {
      char name[32];
      std::snprintf(name, sizeof name, "view%02zu.png", i + 1);
      write_image(dir / name, render_studio_view(s, i, RenderOptions{}, seed));
      e.image = dir / name;
    }
    f.samples.push_back(e);
    if (progress) progress(i + 1, s.T_base_ee.size());
  }
  write_text_file(dir / "samples.json", samples_to_json(f, dir));
  write_text_file(dir / "camera.json", camera_model_to_json(s.camera));
  write_text_file(dir / "truth.json", studio_truth_to_json(s));
}

std::string camera_calibration_text(const CameraCalibration& cal) {
  std::string s;
  s += format_text("%d of %zu views used, RMS reprojection error %.3f px\n", cal.views_used,
                   cal.views.size(), cal.rms_px);
  s += format_text("fx %.2f fy %.2f cx %.2f cy %.2f  k1 %.5f k2 %.5f p1 %.6f p2 %.6f k3 %.5f\n",
                   cal.camera.K(0, 0), cal.camera.K(1, 1), cal.camera.K(0, 2), cal.camera.K(1, 2),
                   cal.camera.dist[0], cal.camera.dist[1], cal.camera.dist[2], cal.camera.dist[3],
                   cal.camera.dist[4]);
  for (const auto& v : cal.views) {
    if (v.used)
      s += format_text("  %-40s %.3f px\n", v.name.c_str(), v.rms_px);
    else
      s += format_text("  %-40s rejected: %s\n", v.name.c_str(), v.reason.c_str());
  }
  return s;
}

std::string hand_eye_text(const HandEyeResult& r, Setup setup, const std::string& method) {
  std::string s;
  const auto [mounted, fixed] = transform_names(setup);
  s += format_text("%s (%s): %d of %zu samples used, %d informative motions, RMS %.3f px\n",
                   std::string(to_string(setup)).c_str(), method.c_str(), r.samples_used,
                   r.samples.size(), r.pairs_used, r.rms_px);
  auto show = [&](const std::string& name, const Pose& T, int k) {
    const auto p = ur_from_pose(T);
    s += format_text("%-15s t = (%.2f, %.2f, %.2f) mm, r = (%.5f, %.5f, %.5f) rad", name.c_str(),
                     p[0] * 1000, p[1] * 1000, p[2] * 1000, p[3], p[4], p[5]);
    if (r.rotation_std_deg[k])
      s += format_text("  +- %.4f deg, %.3f mm", *r.rotation_std_deg[k], *r.translation_std_mm[k]);
    s += "\n";
  };
  show(mounted, r.T_ee_mounted, 0);
  show(fixed, r.T_base_fixed, 1);
  const auto [mf, ff] = ros_frames(setup);
  for (const auto& [T, frames] : {std::pair{r.T_ee_mounted, mf}, std::pair{r.T_base_fixed, ff}}) {
    const RosTransform ros = ros_transform(T);
    s += format_text("%s -> %s: xyz %.6f %.6f %.6f m, quaternion xyzw %.9f %.9f %.9f %.9f\n  %s\n",
                     frames.first.c_str(), frames.second.c_str(), ros.translation_m.x(),
                     ros.translation_m.y(), ros.translation_m.z(), ros.quaternion_xyzw[0],
                     ros.quaternion_xyzw[1], ros.quaternion_xyzw[2], ros.quaternion_xyzw[3],
                     static_transform_publisher(T, frames.first, frames.second).c_str());
  }
  for (const auto& e : r.samples)
    if (!e.used) s += format_text("  rejected %s: %s\n", e.name.c_str(), e.reason.c_str());
  for (const auto& w : r.warnings) s += format_text("warning: %s\n", w.c_str());
  return s;
}

}  // namespace lightpaint
