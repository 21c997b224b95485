#include "lightpaint/calibration/camera_calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/image_io.hpp"

namespace lightpaint {
namespace {

// OpenCV's sample photographs of a 9 x 6 chessboard (Debian package opencv-doc; scripts/setup
// installs it). left10.jpg does not exist.
std::vector<CameraView> opencv_left_views() {
  const std::filesystem::path dir = "/usr/share/doc/opencv-doc/examples/data";
  std::vector<CameraView> views;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    const Image img = read_image(dir / name);
    views.push_back({name, detect_chessboard(img, 9, 6)});
  }
  return views;
}

Board board_9x6() {
  Board b;
  b.cols = 9;
  b.rows = 6;
  b.square_m = 0.025;
  return b;
}

TEST(CameraCalibration, opencv_sample_photographs_below_half_a_pixel) {
  const auto views = opencv_left_views();
  for (const auto& v : views)
    ASSERT_TRUE(v.detection.found()) << v.name << ": " << v.detection.failure;
  const CameraCalibration c = calibrate_camera(views, board_9x6(), 640, 480);
  EXPECT_LT(c.rms_px, 0.5);
  EXPECT_EQ(c.views_used, 13);
  for (const auto& v : c.views) EXPECT_LT(v.rms_px, 0.5) << v.name;
  // The principal point is near the image centre and the pixels square.
  EXPECT_NEAR(c.camera.K(0, 2), 320, 40);
  EXPECT_NEAR(c.camera.K(1, 2), 240, 40);
  EXPECT_NEAR(c.camera.K(0, 0) / c.camera.K(1, 1), 1.0, 0.01);
}

TEST(CameraCalibration, focal_lengths_stable_within_1_percent_leaving_any_image_out) {
  const auto views = opencv_left_views();
  const CameraCalibration all = calibrate_camera(views, board_9x6(), 640, 480);
  for (std::size_t k = 0; k < views.size(); ++k) {
    auto fewer = views;
    fewer.erase(fewer.begin() + static_cast<long>(k));
    const CameraCalibration c = calibrate_camera(fewer, board_9x6(), 640, 480);
    EXPECT_NEAR(c.camera.K(0, 0) / all.camera.K(0, 0), 1.0, 0.01) << "without " << views[k].name;
    EXPECT_NEAR(c.camera.K(1, 1) / all.camera.K(1, 1), 1.0, 0.01) << "without " << views[k].name;
  }
}

// Synthetic views of a known camera: the answer is known exactly.
std::vector<CameraView> studio_views(const StudioScene& s) {
  std::vector<CameraView> views;
  for (std::size_t i = 0; i < s.corners.size(); ++i)
    views.push_back({"view " + std::to_string(i + 1), Detection{s.corners[i], ""}});
  return views;
}

TEST(CameraCalibration, recovers_a_known_camera_with_distortion) {
  StudioOptions o;
  o.poses = 15;
  o.camera = ideal_camera(1920, 1080, 1400);
  o.camera.dist = {-0.12, 0.05, 0.0005, -0.0003, 0};
  o.corner_noise_px = 0.1;
  o.min_distance_m = 0.4;
  o.max_distance_m = 0.8;
  const StudioScene s = make_studio_scene(o);
  const CameraCalibration c = calibrate_camera(studio_views(s), s.board, 1920, 1080);
  EXPECT_NEAR(c.camera.K(0, 0), 1400, 1400 * 0.005);
  EXPECT_NEAR(c.camera.K(1, 1), 1400, 1400 * 0.005);
  EXPECT_NEAR(c.camera.dist[0], -0.12, 0.01);
  EXPECT_NEAR(c.rms_px, 0.1 * std::sqrt(2.0), 0.02);  // the RMS of 2-D residuals
}

TEST(CameraCalibration, an_outlier_view_is_rejected_with_the_reason) {
  StudioOptions o;
  o.poses = 10;
  o.corner_noise_px = 0.1;
  const StudioScene s = make_studio_scene(o);
  auto views = studio_views(s);
  // View 4's corners belong to a bent board: half of them 3 px off.
  for (std::size_t k = 0; k < views[3].detection.corners.size() / 2; ++k)
    views[3].detection.corners[k].x() += 3;
  const CameraCalibration c = calibrate_camera(views, s.board, 1920, 1080);
  EXPECT_FALSE(c.views[3].used);
  EXPECT_NE(c.views[3].reason.find("outlier"), std::string::npos) << c.views[3].reason;
  EXPECT_EQ(c.views_used, 9);
  EXPECT_LT(c.rms_px, 0.2);
}

TEST(CameraCalibration, fewer_than_three_boards_found_is_refused) {
  StudioOptions o;
  o.poses = 4;
  const StudioScene s = make_studio_scene(o);
  auto views = studio_views(s);
  views[0].detection = Detection{{}, "no chessboard found"};
  views[1].detection = Detection{{}, "no chessboard found"};
  try {
    calibrate_camera(views, s.board, 1920, 1080);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 views"), std::string::npos) << e.what();
  }
}

TEST(CameraModel, unproject_inverts_project_with_distortion) {
  CameraModel c = ideal_camera(1920, 1080, 1400);
  c.dist = {-0.2, 0.08, 0.001, -0.0008, -0.01};
  for (double x : {-0.5, -0.1, 0.0, 0.3, 0.55})
    for (double y : {-0.3, 0.0, 0.2, 0.35}) {
      const Vec3d p(x, y, 1.0);
      const Vec3d q = unproject(c, project(c, p));
      EXPECT_NEAR(q.x(), x, 1e-10);
      EXPECT_NEAR(q.y(), y, 1e-10);
    }
}

TEST(BoardPose, recovers_the_pose_of_exact_corners) {
  StudioOptions o;
  o.poses = 3;
  o.corner_noise_px = 0;
  const StudioScene s = make_studio_scene(o);
  for (std::size_t i = 0; i < 3; ++i) {
    double rms = 1;
    const Pose T = board_pose(s.camera, s.board, s.corners[i], &rms);
    EXPECT_LT((T.translation() - s.T_camera_board[i].translation()).norm(), 1e-9);
    EXPECT_LT(rotation_angle_between(T.linear(), s.T_camera_board[i].linear()), 1e-9);
    EXPECT_LT(rms, 1e-8);
  }
}

TEST(CameraModel, distorting_an_image_moves_each_point_where_the_lens_projects_it) {
  CameraModel cam = ideal_camera(320, 240, 300);
  // A white dot at the ideal (pinhole) image of a ray off-axis.
  const Vec3d ray(0.4, -0.3, 1.0);
  const Vec2d ideal(cam.K(0, 0) * ray.x() / ray.z() + cam.K(0, 2),
                    cam.K(1, 1) * ray.y() / ray.z() + cam.K(1, 2));
  Image img;
  img.width = 320;
  img.height = 240;
  img.rgba.assign(320 * 240 * 4, 0);
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x) {
      const std::size_t i = (static_cast<std::size_t>(std::lround(ideal.y()) + y) * 320 +
                             static_cast<std::size_t>(std::lround(ideal.x()) + x)) *
                            4;
      img.rgba[i] = img.rgba[i + 1] = img.rgba[i + 2] = img.rgba[i + 3] = 255;
    }
  // No distortion: the same image.
  EXPECT_EQ(distort_image(img, cam).rgba, img.rgba);
  // Barrel distortion: the dot lands where the lens model projects the ray.
  cam.dist = {-0.25, 0.05, 0.001, -0.0005, 0};
  const Image out = distort_image(img, cam);
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const double w = out.rgba[(static_cast<std::size_t>(y) * 320 + x) * 4];
      sx += w * x, sy += w * y, sw += w;
    }
  ASSERT_GT(sw, 0);
  const Vec2d expected = project(cam, ray);
  const Vec2d rounded(std::lround(ideal.x()), std::lround(ideal.y()));
  // The dot was drawn at the rounded ideal pixel: allow that rounding, scaled by the lens.
  EXPECT_NEAR(sx / sw, expected.x() + (rounded.x() - ideal.x()), 0.6);
  EXPECT_NEAR(sy / sw, expected.y() + (rounded.y() - ideal.y()), 0.6);
  EXPECT_GT((expected - ideal).norm(), 5);  // the lens moved it visibly
  // 16-bit RGB the same way.
  std::vector<std::uint16_t> rgb(320 * 240 * 3, 0);
  for (std::size_t i = 0; i < 320 * 240; ++i) rgb[3 * i] = img.rgba[4 * i] * 257;
  const std::vector<std::uint16_t> d16 = distort_rgb16(rgb, 320, 240, cam);
  for (std::size_t i = 0; i < 320 * 240; ++i)
    EXPECT_NEAR(d16[3 * i], out.rgba[4 * i] * 257, 257 * 1.5) << i;
}

}  // namespace
}  // namespace lightpaint
