#pragma once
// Camera files in the formats other tools read and write, beside lightpaint's camera.json:
// OpenCV's FileStorage YAML or XML (the keys OpenCV's calibration sample writes: camera_matrix,
// distortion_coefficients, image_width, image_height) and ROS's camera_info YAML
// (camera_calibration_parsers: image_width, image_height, camera_matrix, distortion_model
// plumb_bob, distortion_coefficients, rectification_matrix, projection_matrix).
#include <filesystem>
#include <string>

#include "lightpaint/calibration/camera_model.hpp"

namespace lightpaint {

enum class CameraFileFormat { lightpaint_json, opencv, ros };

/// "json", "opencv" or "ros".
std::string_view to_string(CameraFileFormat format);
/// Throws InputError naming the three.
CameraFileFormat parse_camera_file_format(std::string_view name);

/// The format a file to write is in, by its name: .json lightpaint's, .xml, .yml and .yaml
/// OpenCV's FileStorage, except names ending in camera_info.yaml (or .yml), which are ROS's.
CameraFileFormat camera_format_for(const std::filesystem::path& path);

/// The file's text in `format` (OpenCV's YAML or XML by the path's extension).
std::string camera_file_text(const CameraModel& camera, CameraFileFormat format,
                             const std::filesystem::path& path, const std::string& camera_name);

/// Reads a camera file in any of the three formats, told apart by content (JSON; YAML with
/// OpenCV's !!opencv-matrix or ROS's rows/cols/data; XML). Throws InputError naming the file and
/// the key for a missing key, a matrix of the wrong size, a distortion model other than
/// plumb_bob (five coefficients; OpenCV's four or five, or more whose extra terms are zero).
CameraModel read_camera_any(const std::filesystem::path& path);

}  // namespace lightpaint
