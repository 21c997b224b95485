#include "lightpaint/calibration/chessboard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lightpaint/calibration/camera_calibration.hpp"
#include "lightpaint/calibration/hand_eye.hpp"
#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::uint8_t grey(const Image& img, int x, int y) {
  return img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4];
}

TEST(Pattern, ipad_squares_are_whole_pixels_and_the_size_follows_from_the_pitch) {
  const DisplaySpec d = display_preset("ipad-pro-12.9");
  const Pattern p = make_pattern(d, 9, 6);
  EXPECT_EQ(p.image.width, 2732);
  EXPECT_EQ(p.image.height, 2048);
  // 10 + 2 squares across 2732 px, 7 + 2 down 2048 px: 227 px either way.
  EXPECT_EQ(p.square_px, 227);
  EXPECT_NEAR(p.board.square_m, 227 * 0.2629 / 2732, 1e-12);
  EXPECT_NEAR(p.square_y_m, 227 * 0.1971 / 2048, 1e-12);
  const int x0 = (2732 - 10 * 227) / 2, y0 = (2048 - 7 * 227) / 2;
  EXPECT_EQ(p.first_corner_px, Eigen::Vector2i(x0 + 227, y0 + 227));
  // The square beyond the first corner is black, its neighbours white; the margin is white.
  EXPECT_EQ(grey(p.image, x0 + 100, y0 + 100), 0);
  EXPECT_EQ(grey(p.image, x0 + 227 + 100, y0 + 100), 255);
  EXPECT_EQ(grey(p.image, x0 + 100, y0 + 227 + 100), 255);
  EXPECT_EQ(grey(p.image, x0 - 5, y0 + 5), 255);
  // Exact edges: the pixel columns either side of the first corner's column differ.
  EXPECT_EQ(grey(p.image, x0 + 226, y0 + 10), 0);
  EXPECT_EQ(grey(p.image, x0 + 227, y0 + 10), 255);
  // The first corner in the display frame (origin at the centre, pixel-edge coordinates).
  EXPECT_NEAR(p.board.origin_display_m->x(), (x0 + 227 - 1366) * 0.2629 / 2732, 1e-12);
  EXPECT_NEAR(p.board.origin_display_m->y(), (y0 + 227 - 1024) * 0.1971 / 2048, 1e-12);
}

TEST(Pattern, a_board_that_looks_the_same_turned_is_refused) {
  EXPECT_THROW(make_pattern(display_preset("ipad-pro-12.9"), 8, 6), InputError);
  EXPECT_THROW(make_pattern(display_preset("ipad-pro-12.9"), 7, 7), InputError);
}

TEST(Pattern, too_many_corners_for_the_display_is_refused) {
  EXPECT_THROW(make_pattern(display_preset("ipad-pro-12.9"), 199, 100), InputError);
  EXPECT_THROW(make_pattern(display_preset("ipad-pro-12.9"), 1, 6), InputError);
}

StudioScene display_scene(int poses, std::uint64_t seed) {
  StudioOptions o;
  o.poses = poses;
  o.seed = seed;
  o.display = display_preset("ipad-pro-12.9");
  o.corner_noise_px = 0;
  return make_studio_scene(o);
}

TEST(Detection, finds_the_rendered_corners_to_a_tenth_of_a_pixel_in_order) {
  const StudioScene s = display_scene(6, 11);
  for (std::size_t i = 0; i < 6; ++i) {
    const Detection d = detect_chessboard(render_studio_view(s, i), s.board.cols, s.board.rows);
    ASSERT_TRUE(d.found()) << d.failure;
    std::vector<double> err;
    for (std::size_t k = 0; k < d.corners.size(); ++k)
      err.push_back((d.corners[k] - s.corners_true[i][k]).norm());
    std::sort(err.begin(), err.end());
    EXPECT_LT(err[err.size() / 2], 0.1) << "view " << i;
    EXPECT_LT(err.back(), 0.5) << "view " << i;  // order right: no corner swapped
  }
}

TEST(Detection, a_board_seen_upside_down_keeps_its_corner_order) {
  StudioScene s = display_scene(1, 12);
  // Turn the board by 180 degrees about its centre, in its plane.
  Pose C = Pose::Identity();
  C.translation() = Vec3d((s.board.cols - 1) * s.board.square_m / 2,
                          (s.board.rows - 1) * s.board.square_m / 2, 0);
  Pose half = Pose::Identity();
  half.linear() = rotation_from_vector(Vec3d(0, 0, M_PI));
  s.T_camera_board[0] = s.T_camera_board[0] * C * half * C.inverse();
  s.corners_true[0].clear();
  for (const Vec3d& p : s.board.corners())
    s.corners_true[0].push_back(project(s.camera, s.T_camera_board[0] * p));
  const Detection d = detect_chessboard(render_studio_view(s, 0), s.board.cols, s.board.rows);
  ASSERT_TRUE(d.found()) << d.failure;
  EXPECT_LT((d.corners.front() - s.corners_true[0].front()).norm(), 0.5);
  EXPECT_LT((d.corners.back() - s.corners_true[0].back()).norm(), 0.5);
}

TEST(Detection, an_image_without_a_board_says_so) {
  Image blank;
  blank.width = 640;
  blank.height = 480;
  blank.rgba.assign(640 * 480 * 4, 128);
  const Detection d = detect_chessboard(blank, 9, 6);
  EXPECT_FALSE(d.found());
  EXPECT_NE(d.failure.find("no 9 x 6 chessboard"), std::string::npos);
}

// Photographs -> corners -> camera -> hand-eye, against the studio's ground truth.
TEST(StudioEndToEnd, photographs_to_hand_eye_within_bounds) {
  for (lightpaint::Setup setup : {Setup::display_on_robot, Setup::camera_on_robot}) {
    StudioOptions o;
    o.setup = setup;
    o.poses = 10;
    o.seed = 21;
    o.display = display_preset("ipad-pro-12.9");
    o.camera.dist = {-0.08, 0.02, 0, 0, 0};
    const StudioScene s = make_studio_scene(o);
    std::vector<CameraView> views;
    std::vector<HandEyeSample> samples;
    for (std::size_t i = 0; i < s.T_base_ee.size(); ++i) {
      Detection d = detect_chessboard(render_studio_view(s, i), s.board.cols, s.board.rows);
      ASSERT_TRUE(d.found()) << d.failure;
      samples.push_back({"view " + std::to_string(i), s.T_base_ee[i], d.corners});
      views.push_back({"view " + std::to_string(i), d});
    }
    const CameraCalibration cam = calibrate_camera(views, s.board, s.camera.width, s.camera.height);
    EXPECT_LT(cam.rms_px, 0.2);
    EXPECT_NEAR(cam.camera.K(0, 0) / 1400, 1.0, 0.01);
    const HandEyeResult r = calibrate_hand_eye(setup, s.board, cam.camera, samples);
    EXPECT_TRUE(r.in_display_frame);
    const double rot =
        rotation_angle_between(r.T_ee_mounted.linear(), s.true_mounted().linear()) / kDeg;
    const double trans =
        (r.T_ee_mounted.translation() - s.true_mounted().translation()).norm() * 1000;
    EXPECT_LT(rot, 0.15) << to_string(setup);
    EXPECT_LT(trans, setup == Setup::display_on_robot ? 1.0 : 3.0) << to_string(setup);
  }
}

}  // namespace
}  // namespace lightpaint
