#include "lightpaint/calibration/camera_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
std::vector<cv::Point3f> object_points(const Board& board) {
  std::vector<cv::Point3f> p;
  for (const Vec3d& c : board.corners())
    p.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.f);
  return p;
}

std::vector<cv::Point2f> image_points(const std::vector<Vec2d>& corners) {
  std::vector<cv::Point2f> p;
  p.reserve(corners.size());
  for (const Vec2d& c : corners)
    p.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  return p;
}

cv::Mat camera_matrix(const CameraModel& c) {
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) K.at<double>(r, col) = c.K(r, col);
  return K;
}

cv::Mat dist_coeffs(const CameraModel& c) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = c.dist[static_cast<std::size_t>(i)];
  return d;
}

Pose pose_from_rt(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R.at<double>(r, c);
    T.translation()(r) = tvec.at<double>(r);
  }
  return T;
}

double rms_of(const CameraModel& camera, const Board& board, const Pose& T_camera_board,
              const std::vector<Vec2d>& corners) {
  const auto object = board.corners();
  double sum = 0;
  for (std::size_t i = 0; i < object.size(); ++i)
    sum += (project(camera, T_camera_board * object[i]) - corners[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(object.size()));
}
}  // namespace

Pose board_pose(const CameraModel& camera, const Board& board, const std::vector<Vec2d>& corners,
                double* rms_px) {
  if (corners.size() != static_cast<std::size_t>(board.corner_count()))
    throw InputError("a board view needs " + std::to_string(board.corner_count()) +
                     " corners, got " + std::to_string(corners.size()));
  // Double precision throughout: float points would limit the pose to about 1e-7.
  std::vector<cv::Point3d> object;
  for (const Vec3d& c : board.corners()) object.emplace_back(c.x(), c.y(), c.z());
  std::vector<cv::Point2d> image;
  for (const Vec2d& c : corners) image.emplace_back(c.x(), c.y());
  cv::Mat rvec, tvec;
  const cv::Mat K = camera_matrix(camera), dist = dist_coeffs(camera);
  // IPPE is exact for a plane and has no local minima to fall into; the iterative pass then
  // minimises the reprojection error from there.
  cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE);
  cv::solvePnP(object, image, K, dist, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  const Pose T = pose_from_rt(rvec, tvec);
  if (rms_px) *rms_px = rms_of(camera, board, T, corners);
  return T;
}

CameraCalibration calibrate_camera(const std::vector<CameraView>& views, const Board& board,
                                   int image_width, int image_height,
                                   const CameraCalibrationOptions& options) {
  CameraCalibration out;
  out.views.resize(views.size());
  std::vector<std::size_t> active;
  for (std::size_t i = 0; i < views.size(); ++i) {
    out.views[i].name = views[i].name;
    if (!views[i].detection.found())
      out.views[i].reason = views[i].detection.failure;
    else if (views[i].detection.corners.size() != static_cast<std::size_t>(board.corner_count()))
      out.views[i].reason = "wrong number of corners";
    else
      active.push_back(i);
  }
  const auto object = object_points(board);
  int flags = 0;
  if (!options.estimate_k3) flags |= cv::CALIB_FIX_K3;
  if (!options.estimate_tangential) flags |= cv::CALIB_ZERO_TANGENT_DIST;

  while (true) {
    if (active.size() < 3)
      throw InputError("camera calibration needs at least 3 views with the board found; " +
                       std::to_string(active.size()) + " of " + std::to_string(views.size()) +
                       " usable. Take more photographs, with the whole board in view");
    std::vector<std::vector<cv::Point3f>> obj(active.size(), object);
    std::vector<std::vector<cv::Point2f>> img;
    for (std::size_t i : active) img.push_back(image_points(views[i].detection.corners));
    cv::Mat K, dist;
    std::vector<cv::Mat> rvecs, tvecs;
    cv::calibrateCamera(
        obj, img, cv::Size(image_width, image_height), K, dist, rvecs, tvecs, flags,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    CameraModel cam;
    cam.width = image_width;
    cam.height = image_height;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) cam.K(r, c) = K.at<double>(r, c);
    for (int i = 0; i < 5; ++i) cam.dist[static_cast<std::size_t>(i)] = dist.at<double>(0, i);

    std::vector<double> rms(active.size());
    double sum = 0;
    for (std::size_t k = 0; k < active.size(); ++k) {
      const Pose T = pose_from_rt(rvecs[k], tvecs[k]);
      rms[k] = rms_of(cam, board, T, views[active[k]].detection.corners);
      sum += rms[k] * rms[k];
      out.views[active[k]].T_camera_board = T;
    }
    std::vector<double> sorted = rms;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    const double median = sorted[sorted.size() / 2];
    const auto worst = std::max_element(rms.begin(), rms.end());
    const double limit = std::max(options.outlier_factor * median, options.outlier_min_px);
    if (*worst > limit && active.size() > 3) {
      const std::size_t k = static_cast<std::size_t>(worst - rms.begin());
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "outlier: %.2f px RMS, over %.1f x the median view's (%.2f px)", *worst,
                    options.outlier_factor, median);
      out.views[active[k]].reason = buf;
      active.erase(active.begin() + static_cast<long>(k));
      continue;
    }
    out.camera = cam;
    out.rms_px = std::sqrt(sum / static_cast<double>(active.size()));
    out.views_used = static_cast<int>(active.size());
    for (std::size_t k = 0; k < active.size(); ++k) {
      out.views[active[k]].used = true;
      out.views[active[k]].rms_px = rms[k];
    }
    return out;
  }
}

}  // namespace lightpaint
