// The hand-eye benchmark (calibration/hand_eye_benchmark.hpp): on noise-free scenes every method
// recovers the studio's known transforms, so its medians are zero up to rounding.
#include "lightpaint/calibration/hand_eye_benchmark.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

TEST(HandEyeBenchmark, noise_free_scenes_give_every_method_the_exact_answer) {
  HandEyeBenchmarkOptions o;
  o.scenes = 2;
  o.poses = 8;
  o.noise_px = 0;
  o.robot_rotation_noise_deg = o.robot_translation_noise_mm = 0;
  int last = 0;
  const auto rows = benchmark_hand_eye(o, [&](int done) { last = done; });
  EXPECT_EQ(last, 2);
  ASSERT_EQ(rows.size(), all_hand_eye_methods().size() + 1);
  bool exact_variant = false;
  for (const HandEyeBenchmarkRow& r : rows) {
    exact_variant |= r.method == "bundle-robot-exact";
    EXPECT_EQ(r.errors, 0) << r.method;
    EXPECT_EQ(r.gross_failures, 0) << r.method;
    EXPECT_LT(r.mounted_rotation_deg, 1e-4) << r.method;
    EXPECT_LT(r.mounted_translation_mm, 1e-3) << r.method;
    EXPECT_LT(r.fixed_rotation_deg, 1e-4) << r.method;
    EXPECT_LT(r.fixed_translation_mm, 1e-3) << r.method;
    EXPECT_GT(r.median_ms, 0) << r.method;
  }
  EXPECT_TRUE(exact_variant);
}

TEST(HandEyeBenchmark, with_noise_the_errors_grow_and_the_bundle_reports_its_sigma) {
  HandEyeBenchmarkOptions o;
  o.scenes = 3;
  o.poses = 12;
  o.noise_px = 1;
  o.setup = Setup::camera_on_robot;
  const auto rows = benchmark_hand_eye(o);
  const auto bundle = std::find_if(
      rows.begin(), rows.end(), [](const HandEyeBenchmarkRow& r) { return r.method == "bundle"; });
  ASSERT_NE(bundle, rows.end());
  EXPECT_GT(bundle->mounted_translation_mm, 1e-3);  // noise costs something
  EXPECT_LT(bundle->mounted_translation_mm, 5);     // and not much
  ASSERT_TRUE(bundle->within_3sigma.has_value());
  EXPECT_GE(*bundle->within_3sigma, 0.0);
  EXPECT_LE(*bundle->within_3sigma, 1.0);
}

TEST(HandEyeBenchmark, options_out_of_range_are_refused) {
  HandEyeBenchmarkOptions o;
  o.scenes = 0;
  EXPECT_THROW(benchmark_hand_eye(o), InputError);
  o = {};
  o.poses = 2;
  EXPECT_THROW(benchmark_hand_eye(o), InputError);
  o = {};
  o.noise_px = -1;
  EXPECT_THROW(benchmark_hand_eye(o), InputError);
  o = {};
  o.robot_translation_noise_mm = std::nan("");
  EXPECT_THROW(benchmark_hand_eye(o), InputError);
}

}  // namespace
}  // namespace lightpaint
