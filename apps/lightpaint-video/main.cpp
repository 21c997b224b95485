// lightpaint-video OUT WIDTH HEIGHT FPS CRF ENCODER COUNT: COUNT frames of WIDTH x HEIGHT RGBA
// bytes from standard input, written as a video by write_video (io/video.hpp). A program of its
// own so that lightpaint itself does not load FFmpeg's hundred libraries at every start
// (io/process.hpp). Exit status 2 for a bad request, 1 for a failure, the reason on stderr; a note
// (the MPEG-4 fallback) on stderr after "note: ".
#include <cstdio>
#include <string>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/video.hpp"

int main(int argc, char** argv) {
  using namespace lightpaint;
  if (argc != 8) {
    std::fprintf(stderr, "usage: lightpaint-video OUT WIDTH HEIGHT FPS CRF ENCODER COUNT\n");
    return 2;
  }
  try {
    VideoOptions o;
    o.width = std::stoi(argv[2]);
    o.height = std::stoi(argv[3]);
    o.fps = std::stod(argv[4]);
    o.crf = std::stoi(argv[5]);
    o.h264_encoder = argv[6];
    const std::size_t count = std::stoul(argv[7]);
    const std::size_t bytes =
        static_cast<std::size_t>(o.width > 0 ? o.width : 0) * (o.height > 0 ? o.height : 0) * 4;
    const std::string note = write_video(argv[1], o, count, [&](std::size_t i) {
      Image img;
      img.width = o.width;
      img.height = o.height;
      img.rgba.resize(bytes);
      if (std::fread(img.rgba.data(), 1, bytes, stdin) != bytes)
        throw Error("the frames ended at frame " + std::to_string(i + 1) + " of " +
                    std::to_string(count) + "; no video was written");
      return img;
    });
    if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
