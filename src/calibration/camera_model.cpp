#include "lightpaint/calibration/camera_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace lightpaint {

CameraModel ideal_camera(int width, int height, double focal_px) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.K << focal_px, 0, (width - 1) / 2.0, 0, focal_px, (height - 1) / 2.0, 0, 0, 1;
  return c;
}

namespace {
std::array<double, 9> row_major_K(const CameraModel& c) {
  std::array<double, 9> k{};
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) k[static_cast<std::size_t>(r * 3 + col)] = c.K(r, col);
  return k;
}

// The distortion map of normalised coordinates, and its Jacobian.
Vec2d distort(const std::array<double, 5>& d, const Vec2d& p, Eigen::Matrix2d* J) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double dradial_dr2 = d[0] + r2 * (2 * d[1] + 3 * r2 * d[4]);
  const Vec2d out(x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x),
                  y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y);
  if (J) {
    (*J)(0, 0) = radial + x * dradial_dr2 * 2 * x + 2 * d[2] * y + d[3] * 6 * x;
    (*J)(0, 1) = x * dradial_dr2 * 2 * y + 2 * d[2] * x + d[3] * 2 * y;
    (*J)(1, 0) = y * dradial_dr2 * 2 * x + d[2] * 2 * x + 2 * d[3] * y;
    (*J)(1, 1) = radial + y * dradial_dr2 * 2 * y + d[2] * 6 * y + 2 * d[3] * x;
  }
  return out;
}
}  // namespace

Vec2d project(const CameraModel& camera, const Vec3d& p_camera) {
  const auto k = row_major_K(camera);
  Vec2d pixel;
  project_point(k.data(), camera.dist.data(), p_camera.data(), pixel.data());
  return pixel;
}

Vec3d unproject(const CameraModel& camera, const Vec2d& pixel) {
  const double fx = camera.K(0, 0), fy = camera.K(1, 1), s = camera.K(0, 1);
  const double cx = camera.K(0, 2), cy = camera.K(1, 2);
  const double yd = (pixel.y() - cy) / fy;
  const Vec2d target((pixel.x() - cx - s * yd) / fx, yd);
  Vec2d p = target;
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix2d J;
    const Vec2d r = distort(camera.dist, p, &J) - target;
    if (r.norm() < 1e-14) break;
    p -= J.lu().solve(r);
  }
  return {p.x(), p.y(), 1.0};
}

namespace {
// Each distorted pixel's place in the ideal image, as a remap table.
cv::Mat ideal_places(int width, int height, const CameraModel& cam) {
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      pixels.emplace_back(static_cast<float>(x), static_cast<float>(y));
  cv::Mat K(3, 3, CV_64F), D(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K(r, c);
  for (int i = 0; i < 5; ++i) D.at<double>(0, i) = cam.dist[static_cast<std::size_t>(i)];
  std::vector<cv::Point2f> ideal;
  cv::undistortPoints(pixels, ideal, K, D, cv::noArray(), K);
  return cv::Mat(height, width, CV_32FC2, ideal.data()).clone();
}
}  // namespace

Image distort_image(const Image& ideal, const CameraModel& camera) {
  const cv::Mat map = ideal_places(ideal.width, ideal.height, camera);
  const cv::Mat in(ideal.height, ideal.width, CV_8UC4,
                   const_cast<std::uint8_t*>(ideal.rgba.data()));
  cv::Mat out;
  cv::remap(in, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  Image img;
  img.width = out.cols;
  img.height = out.rows;
  img.rgba.assign(out.datastart, out.dataend);
  return img;
}

std::vector<std::uint16_t> distort_rgb16(const std::vector<std::uint16_t>& rgb, int width,
                                         int height, const CameraModel& camera) {
  const cv::Mat map = ideal_places(width, height, camera);
  const cv::Mat in(height, width, CV_16UC3, const_cast<std::uint16_t*>(rgb.data()));
  cv::Mat out;
  cv::remap(in, out, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return std::vector<std::uint16_t>(reinterpret_cast<const std::uint16_t*>(out.datastart),
                                    reinterpret_cast<const std::uint16_t*>(out.dataend));
}

}  // namespace lightpaint
