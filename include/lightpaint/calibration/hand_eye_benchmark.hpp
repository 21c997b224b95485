#pragma once
// Every hand-eye method on the same random synthetic scenes (calibration/studio.hpp), with the
// errors against the known answer side by side: what `lightpaint calibrate bench` runs for the
// README's "Calibration accuracy" tables.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/calibration/hand_eye.hpp"

namespace lightpaint {

struct HandEyeBenchmarkOptions {
  Setup setup = Setup::display_on_robot;
  int scenes = 50;        ///< 1 to 10000 random studios
  int poses = 20;         ///< robot poses per scene, 3 to 500
  double noise_px = 0.3;  ///< Gaussian noise on each detected corner, 0 to 20 px
  /// The robot's pose error, per axis in the tool frame (a UR's repeatability by default).
  double robot_rotation_noise_deg = 0.05, robot_translation_noise_mm = 0.1;
  std::uint64_t seed = 1;  ///< scene k uses seed + k
};

/// One method's medians over the scenes. A method that throws counts as an error and a gross
/// failure; one whose mounted transform is off by over 5 degrees or 50 mm, as a gross failure.
struct HandEyeBenchmarkRow {
  std::string method;  ///< to_string(method), or "bundle-robot-exact": the robot poses as exact
  double mounted_rotation_deg = 0, mounted_translation_mm = 0;
  double fixed_rotation_deg = 0, fixed_translation_mm = 0;
  int gross_failures = 0, errors = 0;
  /// The share of scenes whose mounted error is within three of its reported standard
  /// deviations (rotation and translation both); none when the method reports none.
  std::optional<double> within_3sigma;
  double median_ms = 0;
};

/// Throws InputError for options out of their ranges.
std::vector<HandEyeBenchmarkRow> benchmark_hand_eye(
    const HandEyeBenchmarkOptions& options,
    const std::function<void(int scenes_done)>& progress = {});

/// The benchmark as `lightpaint calibrate bench --json` prints it: scenes, poses, noise_px,
/// robot_noise {rotation_deg, translation_mm}, the names of the mounted and fixed transforms, and
/// per method its medians (mounted_/fixed_ rotation_deg and translation_mm), gross_failures,
/// errors, median_ms and within_3sigma (null for a method without an uncertainty).
/// The benchmark as a Markdown table, one row per method (the README's "Calibration accuracy").
std::string hand_eye_benchmark_table(const std::vector<HandEyeBenchmarkRow>& rows, Setup setup);

nlohmann::json hand_eye_benchmark_json(const std::vector<HandEyeBenchmarkRow>& rows,
                                       const HandEyeBenchmarkOptions& options);

}  // namespace lightpaint
