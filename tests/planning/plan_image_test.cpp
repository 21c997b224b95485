// The plan's picture (planning/plan_image.hpp): the model, its skeleton and the path drawn where
// they are.
#include <gtest/gtest.h>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/planning/plan_image.hpp"

namespace lightpaint {
namespace {

TEST(PlanImage, draws_the_model_and_the_path_inside_the_picture) {
  PlanOptions o;
  o.proxy.max_triangles = 2000;
  o.optimize_evaluations = 10;
  const Mesh tube = shapes::tube({Vec3d(-100, 0, 0), Vec3d(100, 0, 0)}, 15, 24);
  const Plan plan = plan_sweep(tube, o);
  const Image img = render_plan(plan, scaled_model(tube, plan.scale), 400, 300);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  ASSERT_EQ(img.rgba.size(), 400u * 300u * 4u);
  // Something is drawn, in the middle band (the tube along the picture's width), and the
  // corners stay the background.
  long middle = 0, corners = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 400; ++x) {
      const std::size_t i = 4 * (static_cast<std::size_t>(y) * 400 + x);
      const int v = img.rgba[i] + img.rgba[i + 1] + img.rgba[i + 2];
      if (std::abs(y - 150) < 30 && std::abs(x - 200) < 150) middle += v;
      if ((x < 5 || x >= 395) && (y < 5 || y >= 295)) corners += v;
    }
  const std::size_t c0 = 0;
  const int background = img.rgba[c0] + img.rgba[c0 + 1] + img.rgba[c0 + 2];
  EXPECT_EQ(corners, 100L * background);
  EXPECT_NE(middle, 60L * 300 * background);
}

}  // namespace
}  // namespace lightpaint
