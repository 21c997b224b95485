// The photo of a plan through the library's entry point (live/photo.hpp), on a sweep whose
// answer is known: a ball swept straight through by the display.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ball_sweep.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/live/photo.hpp"

namespace lightpaint {
namespace {

// The ball sweep of ball_sweep.hpp: a 40 mm ball swept straight through.
struct Sweep {
  Mesh ball = shapes::uv_sphere(0.02, 48, 24);
  PlanFile plan = test::ball_sweep_plan();
};

TEST(Photo, a_planned_sweep_paints_the_whole_ball_where_it_is) {
  Sweep s;
  PhotoOptions o;
  o.width = 240;
  o.height = 160;
  o.frame.mode = FrameMode::slab;
  o.linear = true;
  const Photo p = simulate_photo(s.plan, s.ball, o);
  EXPECT_EQ(p.width, 240);
  EXPECT_EQ(p.photo.rgba.size(), 240u * 160u * 4u);
  EXPECT_EQ(p.linear.size(), 240u * 160u * 3u);
  std::size_t lit = 0;
  for (const Station& st : s.plan.stations) lit += st.lit;
  EXPECT_EQ(p.figures.frames, lit);
  EXPECT_GT(p.figures.coverage, 0.95);
  EXPECT_GT(p.figures.silhouette_iou, 0.9);
  EXPECT_LT(p.figures.mean_error_mm, 0.5);
  // The three-quarter view looks at the ball from a distance, in the base frame.
  const Vec3d to_ball = Vec3d(0.6, 0, 0.3) - p.T_base_camera.translation();
  EXPECT_GT(to_ball.normalized().dot(p.T_base_camera.linear().col(2)), 0.95);
}

TEST(Photo, an_oled_display_has_no_black_glow) {
  // The same sweep on the 12.9-inch LCD iPad and on the 13-inch OLED one: the LCD's black is in
  // the photo as haze, the OLED's is not there at all; the model's light is.
  Sweep s;
  PhotoOptions o;
  o.width = 240;
  o.height = 160;
  o.frame.mode = FrameMode::slab;
  const Photo lcd = simulate_photo(s.plan, s.ball, o);
  EXPECT_GT(lcd.figures.haze, 0.01);
  s.plan.display = display_preset("ipad-pro-13");
  const Photo oled = simulate_photo(s.plan, s.ball, o);
  EXPECT_EQ(oled.figures.haze, 0.0);
  EXPECT_GT(oled.figures.coverage, 0.95);
  EXPECT_GT(oled.figures.silhouette_iou, 0.9);
}

TEST(Photo, a_camera_pose_given_is_where_the_camera_stands) {
  Sweep s;
  PhotoOptions o;
  o.width = 160;
  o.height = 120;
  Pose T = Pose::Identity();
  T.translation() = Vec3d(0.6, -0.5, 0.3);  // 0.5 m before the ball, looking along +y
  T.linear() = Eigen::AngleAxisd(-std::numbers::pi / 2, Vec3d::UnitX()).toRotationMatrix();
  o.T_base_camera = T;
  const Photo p = simulate_photo(s.plan, s.ball, o);
  EXPECT_TRUE(p.T_base_camera.isApprox(T, 1e-12));
  // The ball is at the picture's centre: the reference render is lit there and dark at the
  // corners. (Seen edge-on, the display's light falls off: the photo itself is dim from here.)
  auto value = [&](int x, int y) {
    const std::size_t i = 4 * (static_cast<std::size_t>(y) * 160 + x);
    return p.reference.rgba[i] + p.reference.rgba[i + 1] + p.reference.rgba[i + 2];
  };
  EXPECT_GT(value(80, 60), 0);
  EXPECT_EQ(value(2, 2), value(157, 117));
}

TEST(Photo, options_that_contradict_each_other_are_refused) {
  Sweep s;
  PhotoOptions o;
  FrameRecord r;
  o.frame_log.push_back(r);
  o.latency = std::chrono::milliseconds(30);
  EXPECT_THROW(simulate_photo(s.plan, s.ball, o), InputError);
  o.latency = Seconds(0);
  EXPECT_THROW(check_photo_options(o, true, true), InputError);
  EXPECT_NO_THROW(check_photo_options(o, true, false));
  // A picture size or a lens no camera has.
  PhotoOptions tiny;
  tiny.width = 8;
  EXPECT_THROW(simulate_photo(s.plan, s.ball, tiny), InputError);
  tiny.width = -640;
  EXPECT_THROW(simulate_photo(s.plan, s.ball, tiny), InputError);
  PhotoOptions lens;
  lens.focal_mm = 0;
  EXPECT_THROW(simulate_photo(s.plan, s.ball, lens), InputError);
}

}  // namespace
}  // namespace lightpaint
