// lightpaint-grab DEVICE OUT.png | --check DEVICE: one photograph from a V4L2/UVC camera through
// OpenCV's VideoCapture, for calibrate capture's v4l2: camera source. A program of its own so that
// lightpaint itself does not load OpenCV's video and image-file libraries (GStreamer, GDAL...,
// a sixth of a second at every start) for the one source that needs them.
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>

int main(int argc, char** argv) {
  const bool check = argc == 3 && std::string(argv[1]) == "--check";
  if (argc != 3) {
    std::fprintf(stderr, "usage: lightpaint-grab DEVICE OUT.png | --check DEVICE\n");
    return 2;
  }
  const std::string device = check ? argv[2] : argv[1];
  cv::VideoCapture cap;
  const bool number = !device.empty() &&
                      device.find_first_not_of("0123456789") == std::string::npos &&
                      device.size() < 6;
  const bool opened =
      number ? cap.open(std::stoi(device), cv::CAP_V4L2) : cap.open(device, cv::CAP_V4L2);
  if (!opened || !cap.isOpened()) {
    std::fprintf(stderr,
                 "cannot open the camera %s (is it plugged in? `v4l2-ctl --list-devices` lists "
                 "them; give its /dev/videoN or number)\n",
                 device.c_str());
    return 2;
  }
  if (check) return 0;
  cv::Mat frame;
  for (int i = 0; i < 5; ++i) cap.grab();  // frames buffered while the arm moved
  if (!cap.read(frame) || frame.empty()) {
    std::fprintf(stderr, "the camera %s gave no frame\n", device.c_str());
    return 1;
  }
  const std::string out = argv[2], tmp = out + ".part.png";
  if (!cv::imwrite(tmp, frame)) {
    std::fprintf(stderr, "cannot write %s\n", out.c_str());
    return 1;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, out, ec);
  if (ec) {
    std::fprintf(stderr, "cannot write %s (%s)\n", out.c_str(), ec.message().c_str());
    return 1;
  }
  return 0;
}
