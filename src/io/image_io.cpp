#include "lightpaint/io/image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"

namespace lightpaint {
namespace {

Image from_mat(const cv::Mat& decoded) {
  Image img;
  if (decoded.empty()) return img;
  cv::Mat rgba;
  cv::Mat eight;
  if (decoded.depth() != CV_8U) {
    decoded.convertTo(eight, CV_8U, decoded.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  } else {
    eight = decoded;
  }
  switch (eight.channels()) {
    case 1:
      cv::cvtColor(eight, rgba, cv::COLOR_GRAY2RGBA);
      break;
    case 3:
      cv::cvtColor(eight, rgba, cv::COLOR_BGR2RGBA);
      break;
    case 4:
      cv::cvtColor(eight, rgba, cv::COLOR_BGRA2RGBA);
      break;
    default:
      return img;
  }
  img.width = rgba.cols;
  img.height = rgba.rows;
  img.rgba.assign(rgba.datastart, rgba.dataend);
  return img;
}

}  // namespace

Image read_image(const std::filesystem::path& path) {
  const cv::Mat m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (m.empty()) {
    throw InputError("cannot read image '" + path.string() +
                     "': missing, or not an image format OpenCV decodes (PNG, JPEG, ...)");
  }
  return from_mat(m);
}

Image decode_image(const void* data, std::size_t size) {
  if (size == 0 || size > (std::size_t{1} << 31)) return {};
  const cv::Mat buf(1, static_cast<int>(size), CV_8U, const_cast<void*>(data));
  try {
    return from_mat(cv::imdecode(buf, cv::IMREAD_UNCHANGED));
  } catch (const cv::Exception&) {
    return {};
  }
}

void write_image(const std::filesystem::path& path, const Image& image) {
  if (image.empty()) throw Error("write_image: the image is empty");
  const cv::Mat rgba(image.height, image.width, CV_8UC4,
                     const_cast<std::uint8_t*>(image.rgba.data()));
  cv::Mat bgra;
  cv::cvtColor(rgba, bgra, cv::COLOR_RGBA2BGRA);
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    bool ok = false;
    try {
      ok = cv::imwrite(tmp.string(), bgra);
    } catch (const cv::Exception& e) {
      throw InputError("cannot write image '" + path.string() + "': " + e.what());
    }
    if (!ok) {
      throw InputError("cannot write image '" + path.string() +
                       "': use a .png or .jpg name in a writable folder");
    }
  });
}

}  // namespace lightpaint
