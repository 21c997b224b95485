// View compensation (issue 17): the light the camera receives per unit of surface is the same
// whether the display faces the camera or is seen at an angle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/render/exposure.hpp"

namespace lightpaint {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A 20 mm cube at `centre` with its axes those of `R`, and the stations of a straight sweep
// through it along R's z (the display's axes R's), every 0.2 mm, lit, with one unlit station
// before and after so that every lit one has its neighbours.
void cube_and_sweep(const Mat3d& R, const Vec3d& centre, Mesh& scene,
                    std::vector<Station>& stations) {
  const Mesh cube = shapes::box(Vec3d::Constant(-0.01), Vec3d::Constant(0.01));
  const auto base = static_cast<std::uint32_t>(scene.positions.size());
  for (const Vec3d& p : cube.positions) scene.positions.push_back(centre + R * p);
  for (const Triangle& t : cube.triangles)
    scene.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  // From 1.11 mm before the cube to 1.11 mm past it: each face well inside one frame's slab.
  const double step = 0.0002;
  for (int i = 0; i <= 111; ++i) {
    Station st;
    st.s = stations.empty() ? 0 : stations.back().s + step;
    st.lit = i >= 1 && i <= 110;
    st.T_model_display = Pose::Identity();
    st.T_model_display.linear() = R;
    st.T_model_display.translation() = centre + R * Vec3d(0, 0, -0.0111 + i * step);
    stations.push_back(st);
  }
}

// The camera at the origin looking along +z; cube A 20° to its left, its sweep running straight
// away from the camera (the display faces it); cube B 20° to its right at the same distance,
// cube and sweep turned so that the display is seen at `b_angle`.
struct Scene {
  Mesh mesh;
  std::vector<Station> stations;
  PinholeCamera camera = full_frame_camera(640, 480, 24);
};

Scene two_cubes(double b_angle) {
  Scene s;
  auto towards = [](double yaw) { return Mat3d(Eigen::AngleAxisd(yaw, Vec3d::UnitY())); };
  const double D = 0.3;
  const Mat3d A = towards(-20 * kDeg), B = towards(20 * kDeg + b_angle);
  cube_and_sweep(A, towards(-20 * kDeg) * Vec3d(0, 0, D), s.mesh, s.stations);
  cube_and_sweep(B, towards(20 * kDeg) * Vec3d(0, 0, D), s.mesh, s.stations);
  s.camera.T_model_camera = Pose::Identity();
  return s;
}

// The light in the image's left half (cube A) over its right half (cube B).
double left_over_right(const Exposure& ex) {
  double left = 0, right = 0;
  for (int y = 0; y < ex.height; ++y)
    for (int x = 0; x < ex.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * ex.width + x;
      const double v = ex.light[3 * i] + ex.light[3 * i + 1] + ex.light[3 * i + 2];
      (x < ex.width / 2 ? left : right) += v;
    }
  return left / right;
}

ExposureOptions options(bool compensate, double max_angle_deg) {
  ExposureOptions o;
  o.frame.mode = FrameMode::slab;
  o.view_compensation = compensate;
  o.max_view_angle_rad = max_angle_deg * kDeg;
  o.error_samples = 20000;
  o.surface_samples = 100000;
  return o;
}

DisplayModel small_display() {
  DisplayModel d = display_model("ipad-pro-12.9");  // falloff cos^1.2
  d.spec = display_preset("60x45");
  return d;
}

TEST(ViewCompensation, a_surface_seen_at_60_degrees_is_as_bright_as_one_facing_the_camera) {
  const Scene s = two_cubes(60 * kDeg);
  const Exposure plain =
      simulate_exposure(s.mesh, small_display(), s.stations, 60, s.camera, options(false, 70));
  const Exposure even =
      simulate_exposure(s.mesh, small_display(), s.stations, 60, s.camera, options(true, 70));
  // Without: B's light is cos(60°)^1.2 (the falloff) x cos(60°) (its area as the camera sees
  // it) of A's, 1 / 4.6; with, the same.
  EXPECT_NEAR(left_over_right(plain), 1 / std::pow(0.5, 2.2), 0.25);
  EXPECT_NEAR(left_over_right(even), 1.0, 0.05);
  EXPECT_TRUE(even.figures.view_compensated);
  EXPECT_NEAR(even.figures.view_clipped, 0.0, 1e-9);
  EXPECT_NEAR(even.figures.largest_view_angle_deg, 62, 2.5);  // 60° and the cube's perspective
  EXPECT_LT(even.figures.received_cv, plain.figures.received_cv);
}

TEST(ViewCompensation, what_is_seen_beyond_the_limit_clips_and_is_reported) {
  const Scene s = two_cubes(60 * kDeg);
  const Exposure ex =
      simulate_exposure(s.mesh, small_display(), s.stations, 60, s.camera, options(true, 45));
  // The gain is set for A (within 45°): B would need more than the display's full value.
  EXPECT_NEAR(ex.figures.view_clipped, 0.5, 0.1);
  EXPECT_GT(left_over_right(ex), 1.5);
}

TEST(ViewCompensation, a_display_facing_the_camera_everywhere_is_left_at_full_value) {
  const Scene s = two_cubes(0);  // both displays face the camera (20° off its axis)
  const ViewCompensation vc =
      view_compensation(s.mesh, small_display(), s.stations, Vec3d::Zero(), 60 * kDeg);
  EXPECT_NEAR(vc.clipped, 0, 1e-9);
  EXPECT_GT(vc.dimmest, 0.9);  // the best-seen point needs barely less than the worst
  EXPECT_NEAR(vc.spacing_m, 0.0002, 1e-6);
}

TEST(ViewCompensation, refuses_an_angle_out_of_range_and_a_sweep_without_light) {
  const Scene s = two_cubes(0);
  EXPECT_THROW(view_compensation(s.mesh, small_display(), s.stations, Vec3d::Zero(), 0),
               InputError);
  EXPECT_THROW(view_compensation(s.mesh, small_display(), s.stations, Vec3d::Zero(), 90 * kDeg),
               InputError);
  std::vector<Station> dark = s.stations;
  for (Station& st : dark) st.lit = false;
  EXPECT_THROW(view_compensation(s.mesh, small_display(), dark, Vec3d::Zero(), 60 * kDeg),
               InputError);
}

}  // namespace
}  // namespace lightpaint
