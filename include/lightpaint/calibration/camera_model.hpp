#pragma once
// A pinhole camera with OpenCV's five-coefficient distortion (k1, k2, p1, p2, k3), the model of
// `camera.json` (docs/calibration-files.md).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

struct CameraModel {
  int width = 0;  ///< image size, pixels
  int height = 0;
  Mat3d K = Mat3d::Identity();   ///< [fx 0 cx; 0 fy cy; 0 0 1], pixels
  std::array<double, 5> dist{};  ///< k1, k2, p1, p2, k3 (OpenCV's order)
};

/// A camera without distortion: `width` x `height` pixels, focal length `focal_px`, principal
/// point at the image centre.
CameraModel ideal_camera(int width, int height, double focal_px);

/// The camera's lens distortion applied to an image made through its ideal pinhole (the same K):
/// each output pixel takes the ideal image at its undistorted place (bilinear, black outside).
Image distort_image(const Image& ideal, const CameraModel& camera);
/// The same for 16-bit RGB (`rgb` holds width x height x 3 values).
std::vector<std::uint16_t> distort_rgb16(const std::vector<std::uint16_t>& rgb, int width,
                                         int height, const CameraModel& camera);

/// Where a point in the camera frame (OpenCV: x right, y down, z forward) lands in the image, in
/// pixels (pixel (0, 0)'s centre at (0, 0), as OpenCV). Templated for automatic differentiation.
template <class T>
void project_point(const double* K_row_major, const double* dist, const T* p_camera, T* pixel) {
  const T x = p_camera[0] / p_camera[2];
  const T y = p_camera[1] / p_camera[2];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (T(dist[0]) + r2 * (T(dist[1]) + r2 * T(dist[4])));
  const T xd = x * radial + T(2 * dist[2]) * x * y + T(dist[3]) * (r2 + T(2) * x * x);
  const T yd = y * radial + T(dist[2]) * (r2 + T(2) * y * y) + T(2 * dist[3]) * x * y;
  pixel[0] = T(K_row_major[0]) * xd + T(K_row_major[1]) * yd + T(K_row_major[2]);
  pixel[1] = T(K_row_major[4]) * yd + T(K_row_major[5]);
}

Vec2d project(const CameraModel& camera, const Vec3d& p_camera);

/// The inverse of project(): the point on the plane z = 1 of the camera frame whose image is
/// `pixel` (distortion undone by Newton iteration, to 1e-12 of normalised coordinates).
Vec3d unproject(const CameraModel& camera, const Vec2d& pixel);

}  // namespace lightpaint
