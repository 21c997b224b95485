// The frames of a plan (live/plan_frames.hpp) on a sweep whose answer is known: a 40 mm ball swept
// straight through by the display, whose contour at distance x from the centre is a circle of
// radius sqrt(20^2 - x^2) mm.
#include "lightpaint/live/plan_frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../io/test_files.hpp"
#include "ball_sweep.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/render/display_model.hpp"

namespace lightpaint {
namespace {

// The ball sweep of ball_sweep.hpp (151 lit stations, indices 15-165).
struct Sweep {
  Mesh ball = shapes::uv_sphere(0.02, 96, 48);
  PlanFile plan = test::ball_sweep_plan();
};

TEST(PlanFrames, the_lit_stations_are_the_frames_and_each_is_its_contour) {
  Sweep s;
  PlanFrames frames(s.plan, s.ball, {});
  ASSERT_EQ(frames.size(), 151u);
  EXPECT_EQ(frames.display().width_px, s.plan.display.width_px);
  // Frame 75 is station 90, the ball's equator (x = 0); frame 30 is x = -15 mm: a circle
  // sqrt(20^2 - 15^2) / 20 = 0.661 as long, and so as many lit pixels.
  const std::size_t equator = frames.draw(75).pixels.size();
  const std::size_t off = frames.draw(30).pixels.size();
  EXPECT_NEAR(static_cast<double>(off) / static_cast<double>(equator), std::sqrt(175.0) / 20, 0.03);
  // The same frame the renderer draws for that station.
  DisplayModel display = display_model(s.plan.display.name);
  display.spec = s.plan.display;
  FrameRenderer renderer(s.ball, display, {});
  const Frame direct =
      renderer.render(s.plan.stations[90].T_model_display, &s.plan.stations[89].T_model_display,
                      &s.plan.stations[91].T_model_display);
  EXPECT_EQ(frames.draw(75).pixels, direct.pixels);
  EXPECT_EQ(frames.figures().frames, 3u);
  EXPECT_GT(frames.figures().mean_lit_pixels, 0);
  EXPECT_GE(frames.figures().max_frame_ms, frames.figures().mean_frame_ms);
}

TEST(PlanFrames, a_station_range_includes_its_dark_stations_and_is_checked) {
  Sweep s;
  PlanFramesOptions o;
  o.stations = std::pair<std::size_t, std::size_t>{10, 40};
  PlanFrames range(s.plan, s.ball, o);
  ASSERT_EQ(range.size(), 31u);
  EXPECT_TRUE(range.draw(0).pixels.empty());    // station 10: dark run-up
  EXPECT_FALSE(range.draw(30).pixels.empty());  // station 40: x = -16.7 mm, inside the ball
  o.include_dark = true;
  o.stations.reset();
  EXPECT_EQ(PlanFrames(s.plan, s.ball, o).size(), 181u);
  o.stations = std::pair<std::size_t, std::size_t>{170, 181};
  EXPECT_THROW(PlanFrames(s.plan, s.ball, o), InputError);
  o.stations = std::pair<std::size_t, std::size_t>{20, 10};
  EXPECT_THROW(PlanFrames(s.plan, s.ball, o), InputError);
  for (Station& st : s.plan.stations) st.lit = false;
  EXPECT_THROW(PlanFrames(s.plan, s.ball, {}), InputError);
}

TEST(PlanFrames, pngs_are_numbered_from_one_and_hold_the_frames) {
  Sweep s;
  PlanFramesOptions o;
  o.stations = std::pair<std::size_t, std::size_t>{88, 92};
  PlanFrames frames(s.plan, s.ball, o);
  const auto dir = test::temp_dir("plan-frames") / "new" / "folder";
  std::size_t reported = 0;
  write_frame_pngs(frames, dir, [&](std::size_t done) { reported = done; });
  EXPECT_EQ(reported, 5u);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 5);
  EXPECT_EQ(read_image(dir / "frame_00003.png").rgba, frames.draw(2).to_image().rgba);
  EXPECT_THROW(write_frame_pngs(frames, dir / "frame_00001.png" / "x"), InputError);
}

}  // namespace
}  // namespace lightpaint
