#include "lightpaint/calibration/studio.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "lightpaint/calibration/chessboard.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/random.hpp"

namespace lightpaint {

namespace {
constexpr double kDeg = M_PI / 180.0;

Vec3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  Vec3d v;
  do v = random_vec3(g, rng);
  while (v.norm() < 1e-6);
  return v.normalized();
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  const Vec3d xyz = random_vec3(g, rng);
  const double w = g(rng);
  return Eigen::Quaterniond(w, xyz.x(), xyz.y(), xyz.z()).normalized().toRotationMatrix();
}

// A rotation whose z axis is `forward`, x as near the camera's x as possible (a board facing
// a viewer along `forward`, upright).
Eigen::Matrix3d facing(const Vec3d& forward) {
  const Vec3d z = forward.normalized();
  Vec3d x = Vec3d::UnitX() - z * z.x();
  if (x.norm() < 1e-6) x = Vec3d::UnitY() - z * z.y();
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Vec3d board_centre(const Board& b) {
  return {(b.cols - 1) * b.square_m / 2, (b.rows - 1) * b.square_m / 2, 0};
}

// Every corner inside the image by `margin` pixels, in front of the camera, the board's front
// turned to it.
bool in_view(const CameraModel& cam, const Board& b, const Pose& T_camera_board, double margin) {
  const Vec3d normal = T_camera_board.linear().col(2);
  const Vec3d centre = T_camera_board * board_centre(b);
  if (normal.dot(centre.normalized()) < std::cos(75 * kDeg)) return false;
  for (const Vec3d& p : b.corners()) {
    const Vec3d c = T_camera_board * p;
    if (c.z() < 0.05) return false;
    const Vec2d px = project(cam, c);
    if (px.x() < margin || px.y() < margin || px.x() > cam.width - 1 - margin ||
        px.y() > cam.height - 1 - margin)
      return false;
  }
  return true;
}

Pose exp_pose(const Vec3d& w, const Vec3d& v) {
  Pose T = Pose::Identity();
  T.linear() = rotation_from_vector(w);
  T.translation() = v;
  return T;
}

// The robot pose that puts the board at T_camera_board: A X = Y B (display on the robot) or
// A X B = Y (camera on the robot).
Pose robot_pose(Setup setup, const Pose& X, const Pose& Y, const Pose& B) {
  return setup == Setup::display_on_robot ? Pose(Y * B * X.inverse())
                                          : Pose(Y * B.inverse() * X.inverse());
}
// The board in the camera at robot pose A: B = Y^-1 A X (display on the robot) or
// B = (A X)^-1 Y (camera on the robot), the inverse of robot_pose.
Pose camera_board(Setup setup, const Pose& X, const Pose& Y, const Pose& A) {
  return setup == Setup::display_on_robot ? Pose(Y.inverse() * A * X) : Pose((A * X).inverse() * Y);
}
}  // namespace

std::vector<HandEyeSample> StudioScene::samples() const {
  std::vector<HandEyeSample> s;
  for (std::size_t i = 0; i < T_base_ee.size(); ++i)
    s.push_back({"view " + std::to_string(i + 1), T_base_ee[i], corners[i]});
  return s;
}

Pose StudioScene::true_mounted() const {
  if (setup == Setup::display_on_robot && board.origin_display_m)
    return T_ee_board_or_camera * board.T_display_board().inverse();
  return T_ee_board_or_camera;
}

Pose StudioScene::true_fixed() const {
  if (setup == Setup::camera_on_robot && board.origin_display_m)
    return T_base_fixed * board.T_display_board().inverse();
  return T_base_fixed;
}

StudioScene make_studio_scene(const StudioOptions& o) {
  if (o.poses < 1) throw InputError("a studio scene needs at least 1 pose");
  StudioScene s;
  s.setup = o.setup;
  s.camera = o.camera;
  s.display = o.display;
  s.board = o.display ? make_pattern(*o.display, o.board.cols, o.board.rows).board : o.board;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  // Where the robot holds the mounted device, and where the fixed one stands.
  s.T_ee_board_or_camera.linear() = random_rotation(rng);
  s.T_ee_board_or_camera.translation() = (random_vec3(u01, rng) - Vec3d::Constant(0.5)) * 0.3;
  s.T_base_fixed.linear() = random_rotation(rng);
  s.T_base_fixed.translation() = (random_vec3(u01, rng) - Vec3d(0.5, 0.5, 0)) * 2.0;
  // The cell as it stands, when given (in the frames calibrate_hand_eye() reports).
  const bool in_display = s.board.origin_display_m.has_value();
  if (o.T_ee_mounted)
    s.T_ee_board_or_camera = o.setup == Setup::display_on_robot && in_display
                                 ? *o.T_ee_mounted * s.board.T_display_board()
                                 : *o.T_ee_mounted;
  if (o.T_base_fixed)
    s.T_base_fixed = o.setup == Setup::camera_on_robot && in_display
                         ? *o.T_base_fixed * s.board.T_display_board()
                         : *o.T_base_fixed;

  std::normal_distribution<double> g(0, 1);
  for (int i = 0; i < o.poses; ++i) {
    Pose B = Pose::Identity();
    bool ok = false;
    for (int attempt = 0; attempt < 10000 && !ok; ++attempt) {
      // A point of the central field of view (the middle 60% of the image) at a random distance.
      const Vec2d r = random_vec2(u01, rng);
      const Vec2d px(o.camera.width * (0.2 + 0.6 * r.x()), o.camera.height * (0.2 + 0.6 * r.y()));
      const Vec3d ray = unproject(o.camera, px).normalized();
      const double d = o.min_distance_m + (o.max_distance_m - o.min_distance_m) * u01(rng);
      const double tilt = (o.min_tilt_deg + (o.max_tilt_deg - o.min_tilt_deg) * u01(rng)) * kDeg;
      B.linear() = facing(ray) * rotation_from_vector(random_unit(rng) * tilt);
      B.translation() = ray * d - B.linear() * board_centre(s.board);
      ok = in_view(o.camera, s.board, B, 5);
    }
    if (!ok)
      throw InputError("no view of the board fits the camera's image at " +
                       std::to_string(o.min_distance_m) + "-" + std::to_string(o.max_distance_m) +
                       " m: bring the board closer or use a wider lens");
    s.T_camera_board.push_back(B);
    const Pose A = robot_pose(o.setup, s.T_ee_board_or_camera, s.T_base_fixed, B);
    s.T_base_ee_true.push_back(A);
    const Vec3d w = random_vec3(g, rng) * (o.robot_rotation_noise_deg * kDeg);
    const Vec3d v = random_vec3(g, rng) * (o.robot_translation_noise_mm / 1000);
    s.T_base_ee.push_back(A * exp_pose(w, v));
    std::vector<Vec2d> exact, noisy;
    for (const Vec3d& p : s.board.corners()) {
      const Vec2d c = project(o.camera, B * p);
      exact.push_back(c);
      noisy.push_back(c + random_vec2(g, rng) * o.corner_noise_px);
    }
    s.corners_true.push_back(exact);
    s.corners.push_back(noisy);
  }
  return s;
}

Image render_studio_view(const StudioScene& scene, std::size_t i, const RenderOptions& o,
                         std::uint64_t noise_seed) {
  const CameraModel& cam = scene.camera;
  const Board& b = scene.board;
  const Pose B = scene.T_camera_board.at(i);
  const double sq = b.square_m;
  // The white area in board coordinates: the display's active area, or one square around.
  double x0 = -2 * sq, y0 = -2 * sq, x1 = (b.cols + 1) * sq, y1 = (b.rows + 1) * sq;
  if (scene.display && b.origin_display_m) {
    x0 = -scene.display->width_m / 2 - b.origin_display_m->x();
    x1 = scene.display->width_m / 2 - b.origin_display_m->x();
    y0 = -scene.display->height_m / 2 - b.origin_display_m->y();
    y1 = scene.display->height_m / 2 - b.origin_display_m->y();
  }
  // Only pixels near the display's image are traced.
  double u0 = cam.width, v0 = cam.height, u1 = 0, v1 = 0;
  for (const Vec3d& corner :
       {Vec3d(x0, y0, 0), Vec3d(x1, y0, 0), Vec3d(x0, y1, 0), Vec3d(x1, y1, 0)}) {
    const Vec3d c = B * corner;
    if (c.z() <= 0.01) {
      u0 = v0 = 0;
      u1 = cam.width;
      v1 = cam.height;
      break;
    }
    const Vec2d p = project(cam, c);
    u0 = std::min(u0, p.x());
    v0 = std::min(v0, p.y());
    u1 = std::max(u1, p.x());
    v1 = std::max(v1, p.y());
  }
  // Distortion bends straight edges: pad the box.
  const int pad = 40;
  const int iu0 = std::clamp(static_cast<int>(u0) - pad, 0, cam.width),
            iu1 = std::clamp(static_cast<int>(u1) + pad, 0, cam.width),
            iv0 = std::clamp(static_cast<int>(v0) - pad, 0, cam.height),
            iv1 = std::clamp(static_cast<int>(v1) + pad, 0, cam.height);

  cv::Mat img(cam.height, cam.width, CV_32F, cv::Scalar(o.background));
  const Pose Binv = B.inverse();
  const Vec3d n = Binv.linear().row(2).transpose();  // board plane z = 0: n . (R^T p) + t_z = 0
  const double n0 = Binv.translation().z();
  const int ss = std::max(1, o.supersample);
  // Rays through the pixels' corners, once each; sub-pixel rays interpolate them bilinearly (the
  // distortion map is smooth: the error is far below a thousandth of a pixel).
  const int gw = iu1 - iu0 + 1, gh = iv1 - iv0 + 1;
  std::vector<Vec3d> grid(static_cast<std::size_t>(gw) * gh);
  for (int v = 0; v < gh; ++v)
    for (int u = 0; u < gw; ++u)
      grid[static_cast<std::size_t>(v) * gw + u] =
          unproject(cam, Vec2d(iu0 + u - 0.5, iv0 + v - 0.5));
  for (int v = iv0; v < iv1; ++v)
    for (int u = iu0; u < iu1; ++u) {
      const std::size_t g = static_cast<std::size_t>(v - iv0) * gw + (u - iu0);
      const Vec3d& r00 = grid[g];
      const Vec3d& r10 = grid[g + 1];
      const Vec3d& r01 = grid[g + gw];
      const Vec3d& r11 = grid[g + gw + 1];
      double sum = 0;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const double fx = (sx + 0.5) / ss, fy = (sy + 0.5) / ss;
          const Vec3d ray =
              (1 - fy) * ((1 - fx) * r00 + fx * r10) + fy * ((1 - fx) * r01 + fx * r11);
          const double denom = n.dot(ray);
          double value = o.background;
          if (std::abs(denom) > 1e-12) {
            const double t = -n0 / denom;
            if (t > 0) {
              const Vec3d q = Binv * (ray * t);
              if (q.x() >= x0 && q.x() <= x1 && q.y() >= y0 && q.y() <= y1) {
                value = o.white;
                const int ci = static_cast<int>(std::floor(q.x() / sq)) + 1;
                const int cj = static_cast<int>(std::floor(q.y() / sq)) + 1;
                if (ci >= 0 && ci <= b.cols && cj >= 0 && cj <= b.rows && (ci + cj) % 2 == 0)
                  value = o.black;
              }
            }
          }
          sum += value;
        }
      img.at<float>(v, u) = static_cast<float>(sum / (ss * ss));
    }
  if (o.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), o.blur_sigma_px);
  if (o.noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_32F);
    cv::RNG rng(noise_seed * 7919 + i);
    rng.fill(noise, cv::RNG::NORMAL, 0, o.noise_sigma);
    img += noise;
  }
  Image out;
  out.width = cam.width;
  out.height = cam.height;
  out.rgba.resize(static_cast<std::size_t>(cam.width) * cam.height * 4);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const auto g8 =
          static_cast<std::uint8_t>(std::clamp(std::lround(img.at<float>(v, u)), 0L, 255L));
      auto* p = &out.rgba[(static_cast<std::size_t>(v) * cam.width + u) * 4];
      p[0] = p[1] = p[2] = g8;
      p[3] = 255;
    }
  return out;
}

std::vector<Pose> suggest_calibration_poses(Setup setup, const CameraModel& camera,
                                            const Board& board, const Pose& T_base_fixed_guess,
                                            const Pose& T_ee_mounted_guess, int count,
                                            double near_m, double far_m) {
  if (count < 3)
    throw InputError("a calibration run needs at least 3 poses; asked for " +
                     std::to_string(count));
  if (!(near_m > 0 && far_m >= near_m))
    throw InputError("the distance range must have 0 < near <= far");
  // The mounted guess is for the display frame when the board is placed on it: back to the board.
  Pose X = T_ee_mounted_guess, Y = T_base_fixed_guess;
  if (board.origin_display_m) {
    if (setup == Setup::display_on_robot)
      X = X * board.T_display_board();
    else
      Y = Y * board.T_display_board();
  }
  std::vector<Pose> out;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    // Tilt axes on a golden-angle spiral over the board's plane directions and its normal, so
    // every pair of motions turns about well-separated axes; tilts cycle through 15, 25, 35°.
    const double z = 1 - (i + 0.5) / count;
    const double r = std::sqrt(1 - z * z);
    const Vec3d axis(r * std::cos(golden * i), r * std::sin(golden * i), z * 0.5);
    const double tilt = (15 + 10 * (i % 3)) * kDeg;
    const double d =
        count > 1 ? near_m + (far_m - near_m) * ((i * 7) % count) / (count - 1.0) : near_m;
    bool placed = false;
    // Aim the board at points spread over the central image, nearer the centre if it must be.
    for (double spread = 0.25; spread >= 0 && !placed; spread -= 0.05) {
      const Vec2d px(camera.width * (0.5 + spread * std::cos(2.4 * i)),
                     camera.height * (0.5 + spread * std::sin(2.4 * i)));
      const Vec3d ray = unproject(camera, px).normalized();
      Pose B = Pose::Identity();
      B.linear() = facing(ray) * rotation_from_vector(axis.normalized() * tilt);
      B.translation() = ray * d - B.linear() * board_centre(board);
      if (in_view(camera, board, B, 0.05 * camera.width)) {
        out.push_back(robot_pose(setup, X, Y, B));
        placed = true;
      }
    }
    if (!placed)
      throw InputError("the board does not fit the camera's view at " + std::to_string(d) +
                       " m; suggest poses farther away (--far) or use a wider lens");
  }
  return out;
}

Image studio_view_at(const StudioScene& cell, const Pose& T_base_ee, const RenderOptions& options,
                     std::uint64_t noise_seed, Pose* T_camera_board) {
  StudioScene one;
  one.setup = cell.setup;
  one.camera = cell.camera;
  one.board = cell.board;
  one.display = cell.display;
  one.T_camera_board = {
      camera_board(cell.setup, cell.T_ee_board_or_camera, cell.T_base_fixed, T_base_ee)};
  if (T_camera_board) *T_camera_board = one.T_camera_board[0];
  return render_studio_view(one, 0, options, noise_seed);
}

}  // namespace lightpaint
