#include "lightpaint/calibration/camera_formats.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/text.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open camera file " + path.string() + ": check the path");
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::string numbers(const double* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += format_text(i ? ", %.17g" : "%.17g", v[i]);
  return s;
}

std::string ros_text(const CameraModel& c, const std::string& name) {
  const double K[9] = {c.K(0, 0), c.K(0, 1), c.K(0, 2), 0, c.K(1, 1), c.K(1, 2), 0, 0, 1};
  const double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double P[12] = {c.K(0, 0), c.K(0, 1), c.K(0, 2), 0, 0, c.K(1, 1), c.K(1, 2), 0, 0, 0, 1, 0};
  auto matrix = [](const char* key, int rows, int cols, const double* v) {
    return format_text("%s:\n  rows: %d\n  cols: %d\n  data: [%s]\n", key, rows, cols,
                       numbers(v, rows * cols).c_str());
  };
  return format_text("image_width: %d\nimage_height: %d\ncamera_name: %s\n", c.width, c.height,
                     name.c_str()) +
         matrix("camera_matrix", 3, 3, K) + "distortion_model: plumb_bob\n" +
         matrix("distortion_coefficients", 1, 5, c.dist.data()) +
         matrix("rectification_matrix", 3, 3, R) + matrix("projection_matrix", 3, 4, P);
}

std::string opencv_text(const CameraModel& c, const fs::path& path) {
  const bool xml = lower(path.extension().string()) == ".xml";
  cv::FileStorage fs(xml ? ".xml" : ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  cv::Mat K(3, 3, CV_64F), D(5, 1, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) K.at<double>(r, k) = c.K(r, k);
  for (int i = 0; i < 5; ++i) D.at<double>(i) = c.dist[static_cast<std::size_t>(i)];
  fs << "image_width" << c.width << "image_height" << c.height << "camera_matrix" << K
     << "distortion_coefficients" << D;
  return fs.releaseAndGetString();
}

// The n numbers of a ROS matrix (rows, cols, data) or an OpenCV matrix node.
std::vector<double> matrix(const cv::FileNode& node, const std::string& where) {
  if (node.empty()) throw InputError(where + ": missing");
  std::vector<double> v;
  if (node.isMap() && !node["data"].empty() && node["dt"].empty()) {  // ROS
    for (const auto& x : node["data"]) v.push_back(static_cast<double>(x));
    const int rows = static_cast<int>(node["rows"]), cols = static_cast<int>(node["cols"]);
    if (rows * cols != static_cast<int>(v.size()))
      throw InputError(where + format_text(": rows x cols is %d x %d but data holds %zu numbers",
                                           rows, cols, v.size()));
    return v;
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
  }
  if (m.empty()) throw InputError(where + ": not a matrix");
  m.convertTo(m, CV_64F);
  for (int i = 0; i < static_cast<int>(m.total()); ++i) v.push_back(m.at<double>(i));
  return v;
}

CameraModel from_file_storage(const std::string& text, const std::string& w, bool ros) {
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    // OpenCV's parser puts "(LINE): what" where the function's name goes, and the other way.
    std::string why = e.func.rfind('(', 0) == 0 ? e.func : e.err;
    if (why.rfind('(', 0) == 0 && why.find("): ") != std::string::npos)
      why = "line " + why.substr(1, why.find("): ") - 1) + ": " + why.substr(why.find("): ") + 3);
    throw InputError(w + ": cannot be read as YAML or XML (" + why + ")");
  }
  if (!fs.isOpened()) throw InputError(w + ": cannot be read as YAML or XML");
  CameraModel c;
  const cv::FileNode width = fs["image_width"], height = fs["image_height"];
  if (width.empty() || height.empty())
    throw InputError(w + ": missing image_width or image_height");
  c.width = static_cast<int>(width);
  c.height = static_cast<int>(height);
  if (c.width < 16 || c.height < 16 || c.width > 100000 || c.height > 100000)
    throw InputError(w + ": image_width and image_height must be 16 to 100000 pixels");
  const std::vector<double> K = matrix(fs["camera_matrix"], w + ": camera_matrix");
  if (K.size() != 9) throw InputError(w + ": camera_matrix must be 3 x 3");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.K(r, k) = K[static_cast<std::size_t>(3 * r + k)];
  if (!(c.K(0, 0) > 0 && c.K(1, 1) > 0) || c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 ||
      c.K(2, 2) != 1)
    throw InputError(w + ": camera_matrix must be [fx, s, cx; 0, fy, cy; 0, 0, 1], fx, fy > 0");
  if (ros) {
    const std::string model = static_cast<std::string>(fs["distortion_model"]);
    if (!model.empty() && model != "plumb_bob")
      throw InputError(w + ": distortion_model " + model +
                       " is not supported: lightpaint's lens model is plumb_bob (k1, k2, p1, p2, "
                       "k3); calibrate the camera with it");
  }
  const std::vector<double> D =
      matrix(fs["distortion_coefficients"], w + ": distortion_coefficients");
  if (D.size() < 4)
    throw InputError(w + ": distortion_coefficients must hold k1, k2, p1, p2 (and k3)");
  for (std::size_t i = 5; i < D.size(); ++i)
    if (D[i] != 0)
      throw InputError(w + format_text(": distortion coefficient %zu is %g: the rational and thin "
                                       "prism models are not supported (k1, k2, p1, p2, k3 only)",
                                       i + 1, D[i]));
  for (std::size_t i = 0; i < 5; ++i) c.dist[i] = i < D.size() ? D[i] : 0;
  for (double v : D)
    if (!std::isfinite(v)) throw InputError(w + ": a distortion coefficient is not finite");
  return c;
}

}  // namespace

std::string_view to_string(CameraFileFormat f) {
  return f == CameraFileFormat::lightpaint_json ? "json"
         : f == CameraFileFormat::opencv        ? "opencv"
                                                : "ros";
}

CameraFileFormat parse_camera_file_format(std::string_view name) {
  if (name == "json") return CameraFileFormat::lightpaint_json;
  if (name == "opencv") return CameraFileFormat::opencv;
  if (name == "ros") return CameraFileFormat::ros;
  throw InputError("unknown camera file format '" + std::string(name) +
                   "': use json, opencv or ros");
}

CameraFileFormat camera_format_for(const fs::path& path) {
  const std::string name = lower(path.filename().string()), ext = lower(path.extension().string());
  if (ext == ".json") return CameraFileFormat::lightpaint_json;
  const auto ends = [&](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends("camera_info.yaml") || ends("camera_info.yml")) return CameraFileFormat::ros;
  if (ext == ".xml" || ext == ".yml" || ext == ".yaml") return CameraFileFormat::opencv;
  throw InputError("camera file " + path.string() +
                   ": name it .json (lightpaint), .yml, .yaml or .xml (OpenCV) or "
                   "camera_info.yaml (ROS)");
}

std::string camera_file_text(const CameraModel& camera, CameraFileFormat format,
                             const fs::path& path, const std::string& camera_name) {
  switch (format) {
    case CameraFileFormat::lightpaint_json:
      return camera_model_to_json(camera);
    case CameraFileFormat::opencv:
      return opencv_text(camera, path);
    case CameraFileFormat::ros:
      return ros_text(camera, camera_name);
  }
  return {};
}

CameraModel read_camera_any(const fs::path& path) {
  const std::string text = slurp(path);
  std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw InputError("camera file " + path.string() + " is empty");
  if (text[first] == '{') return read_camera_file(path);
  const std::string w = path.string();
  if (text[first] == '<') return from_file_storage(text, w, false);
  // YAML: OpenCV's begins with %YAML:1.0 and tags its matrices; ROS's has neither.
  const bool opencv =
      text.find("!!opencv-matrix") != std::string::npos || text.rfind("%YAML", first) == first;
  return from_file_storage(opencv ? text : "%YAML:1.0\n" + text, w, !opencv);
}

}  // namespace lightpaint
