#pragma once
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "lightpaint/core/image.hpp"

namespace lightpaint {

/// How a video is encoded; the container and codec follow the file's extension: .mp4, .mov and
/// .mkv hold H.264 (High profile, 4:2:0, BT.709, what tablets and phones play), .avi Motion JPEG.
struct VideoOptions {
  int width = 0, height = 0;  ///< pixels; an odd size is padded with one black column or row
  double fps = 60;
  int crf = 18;  ///< H.264's constant rate factor: 0 lossless ... 51; 18 looks lossless
  /// FFmpeg's H.264 encoder to use. Where the installed FFmpeg has none by that name, the video
  /// is MPEG-4 Part 2 instead (FFmpeg's own encoder, always there; desktops play it, tablets may
  /// not at a display's size) and write_video says so.
  std::string h264_encoder = "libx264";
};

/// True if `path` names a video lightpaint writes (.mp4, .mov, .mkv, .avi, any case).
bool is_video_file(const std::filesystem::path& path);

/// Encodes `count` frames, the i-th drawn by `frame(i)` (RGBA, `width x height`), into `path`,
/// atomically: a temporary file beside it, renamed into place once the video is complete.
/// `progress(done)` is called after each frame. Throws InputError for a name that is not a video
/// or a frame of the wrong size, Error if the encoder fails (leaving no partial file). Returns a
/// note for the user when the video is not what was asked for (the MPEG-4 fallback and why),
/// else an empty string.
std::string write_video(const std::filesystem::path& path, const VideoOptions& options,
                        std::size_t count, const std::function<Image(std::size_t)>& frame,
                        const std::function<void(std::size_t done)>& progress = {});

/// write_video() in lightpaint-video, a program of its own beside the running one
/// (io/process.hpp): the caller does not link or load FFmpeg (lightpaint_io, not
/// lightpaint_video). The same contract: InputError for a bad request, Error for a failure, with
/// the reason, no partial file; the same note.
std::string write_video_in_helper(const std::filesystem::path& path, const VideoOptions& options,
                                  std::size_t count, const std::function<Image(std::size_t)>& frame,
                                  const std::function<void(std::size_t done)>& progress = {});

}  // namespace lightpaint
