#pragma once
// The preview subcommand's arguments and work, shared with the demo.
#include <string>

#include "cli.hpp"
#include "lightpaint/live/photo.hpp"

namespace lightpaint::cli {

struct PreviewArgs {
  std::string plan, out = "photo.png", reference, compare, linear;
  PhotoOptions photo;  ///< the flags that are the options as they are
  FrameFlags frame{.mode = "slab"};
  std::string camera, view, camera_pose, image_size;
  double latency_ms = 0;
  std::size_t viewpoint = 1;  ///< a kinetic file's, from 1
  std::string calib_error, pose_log;
  std::string frame_log;  ///< a shoot's frame log: the photo of what the display showed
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
