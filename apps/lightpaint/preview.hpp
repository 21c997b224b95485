#pragma once
// The preview subcommand's arguments and work, shared with the demo.
#include <string>

#include "cli.hpp"
#include "lightpaint/live/photo.hpp"

namespace lightpaint::cli {

struct PreviewArgs {
  std::string plan, out = "photo.png", reference, compare, linear;
  std::string camera, view, camera_pose, image_size;
  double focal_mm = 50;
  std::string mode = "slab", color = "solid";
  double line_width_mm = 0.3;
  bool occlusion = false, uniform = false, kinetic = false, prerendered = false;
  double latency_ms = 0, speed_ripple = 0, ripple_hz = 1.5;
  std::string calib_error, pose_log;
  std::string frame_log;  ///< a shoot's frame log: the photo of what the display showed
  double contrast = 0, peak_nits = 0, ev = 0;
  bool json = false;
};

/// The simulated photo and the options it was made with.
struct Preview {
  PhotoOptions options;
  Photo photo;
};

/// Simulates the photo and writes the requested images (atomically). Throws InputError.
Preview run_preview(const PreviewArgs& args);
/// photo_json() with the plan's and the logs' file names.
nlohmann::json preview_json(const PreviewArgs& args, const Preview& preview);
void add_preview_options(CLI::App* cmd, PreviewArgs& args);

}  // namespace lightpaint::cli
