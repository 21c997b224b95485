#pragma once
// The preview subcommand's arguments and work, shared with the demo.
#include <string>

#include "cli.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/render/exposure.hpp"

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

struct PreviewResult {
  Pose T_base_camera = Pose::Identity();  ///< where the camera stood (for program --camera-pose)
  ExposureFigures figures;
  std::string view;
  int width = 0, height = 0;
  ShownSweep shown;  ///< with a frame log: what it says was shown
};

/// Simulates the photo and writes the requested images (atomically). Throws InputError.
PreviewResult run_preview(const PreviewArgs& args);
nlohmann::json preview_json(const PreviewArgs& args, const PreviewResult& result);
void print_preview_summary(const PreviewArgs& args, const PreviewResult& result);
void add_preview_options(CLI::App* cmd, PreviewArgs& args);

}  // namespace lightpaint::cli
