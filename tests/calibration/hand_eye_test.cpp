#include "lightpaint/calibration/hand_eye.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

constexpr double kDeg = M_PI / 180.0;

double rot_err_deg(const Pose& a, const Pose& b) {
  return rotation_angle_between(a.linear(), b.linear()) / kDeg;
}
double trans_err_mm(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() * 1000;
}

StudioScene noise_free(Setup setup, int poses, std::uint64_t seed, bool placed) {
  StudioOptions o;
  o.setup = setup;
  o.poses = poses;
  o.seed = seed;
  o.corner_noise_px = 0;
  o.robot_rotation_noise_deg = 0;
  o.robot_translation_noise_mm = 0;
  if (placed) o.display = display_preset("ipad-pro-12.9");
  return make_studio_scene(o);
}

class EveryMethod : public ::testing::TestWithParam<std::tuple<Setup, HandEyeMethod>> {};

TEST_P(EveryMethod, recovers_noise_free_transforms_to_1e9) {
  const auto [setup, method] = GetParam();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const StudioScene s = noise_free(setup, 10, seed, seed == 2);
    HandEyeOptions o;
    o.method = method;
    const HandEyeResult r = calibrate_hand_eye(setup, s.board, s.camera, s.samples(), o);
    EXPECT_LT(rot_err_deg(r.T_ee_mounted, s.true_mounted()) * kDeg, 1e-9) << "seed " << seed;
    EXPECT_LT(trans_err_mm(r.T_ee_mounted, s.true_mounted()) / 1000, 1e-9) << "seed " << seed;
    EXPECT_LT(rot_err_deg(r.T_base_fixed, s.true_fixed()) * kDeg, 1e-9) << "seed " << seed;
    EXPECT_LT(trans_err_mm(r.T_base_fixed, s.true_fixed()) / 1000, 1e-9) << "seed " << seed;
    EXPECT_LT(r.rms_px, 1e-6);
    EXPECT_EQ(r.samples_used, 10);
    EXPECT_EQ(r.in_display_frame, seed == 2);
  }
}

INSTANTIATE_TEST_SUITE_P(
    HandEye, EveryMethod,
    ::testing::Combine(::testing::Values(Setup::display_on_robot, Setup::camera_on_robot),
                       ::testing::ValuesIn(all_hand_eye_methods())),
    [](const auto& param_info) {
      std::string name = std::string(to_string(std::get<0>(param_info.param))) + "_" +
                         std::string(to_string(std::get<1>(param_info.param)));
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

}  // namespace
}  // namespace lightpaint
