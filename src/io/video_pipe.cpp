// write_video in lightpaint-video (io/process.hpp says why), and the names of videos: what a
// program needs of videos without loading FFmpeg.
#include <cstring>

#include "file_names.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/process.hpp"
#include "lightpaint/io/video.hpp"

namespace lightpaint {

namespace fs = std::filesystem;

bool is_video_file(const fs::path& path) {
  const std::string e = lower_extension(path);
  return e == ".mp4" || e == ".mov" || e == ".mkv" || e == ".avi";
}

std::string write_video_in_helper(const fs::path& path, const VideoOptions& o, std::size_t count,
                                  const std::function<Image(std::size_t)>& frame,
                                  const std::function<void(std::size_t)>& progress) {
  const fs::path helper = sibling_program("lightpaint-video");
  std::string err;
  std::string bad_frame;
  const int status = run_program(
      {helper.string(), path.string(), std::to_string(o.width), std::to_string(o.height),
       std::to_string(o.fps), std::to_string(o.crf), o.h264_encoder, std::to_string(count)},
      err, [&](const std::function<bool(const void*, std::size_t)>& write) {
        for (std::size_t i = 0; i < count; ++i) {
          const Image img = frame(i);
          if (img.width != o.width || img.height != o.height) {
            bad_frame = "a frame of " + std::to_string(img.width) + " x " +
                        std::to_string(img.height) + " pixels for a video of " +
                        std::to_string(o.width) + " x " + std::to_string(o.height);
            return;  // the helper sees its input end early and leaves no file
          }
          if (!write(img.rgba.data(), img.rgba.size())) return;
          if (progress) progress(i + 1);
        }
      });
  if (!bad_frame.empty()) throw InputError(bad_frame);
  if (status == 2) throw InputError(err);
  if (status != 0) throw Error(err.empty() ? "lightpaint-video failed" : err);
  const std::string tag = "note: ";
  const std::size_t at = err.find(tag);
  return at == std::string::npos ? std::string() : err.substr(at + tag.size());
}

}  // namespace lightpaint
