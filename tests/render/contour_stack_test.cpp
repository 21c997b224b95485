// The contour stack picture (render/contour_stack.hpp) on contours whose image is known.
#include <gtest/gtest.h>

#include "lightpaint/render/contour_stack.hpp"

namespace lightpaint {
namespace {

Contour square(double z, double half) {
  Contour c;
  c.points = {Vec3d(-half, -half, z), Vec3d(half, -half, z), Vec3d(half, half, z),
              Vec3d(-half, half, z)};
  c.polylines.push_back({0, 4, true});
  return c;
}

TEST(ContourStack, a_square_seen_from_above_is_drawn_on_its_outline_and_nowhere_else) {
  // Looking down z: the square fills 90% of the smaller side, centred.
  const Image img = render_contour_stack({square(0, 0.05)}, 200, 100, Vec3d(0, 0, -1));
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 100);
  auto at = [&](int x, int y) {
    const std::size_t i = 4 * (static_cast<std::size_t>(y) * 200 + x);
    return img.rgba[i] + img.rgba[i + 1] + img.rgba[i + 2];
  };
  // Its outline: 90 px wide around (100, 50), so its left edge near x = 55.
  int lit_on_edge = 0;
  for (int y = 10; y < 90; ++y) lit_on_edge += at(55, y) > 0 || at(56, y) > 0 ? 1 : 0;
  EXPECT_GE(lit_on_edge, 75);
  EXPECT_EQ(at(100, 50), 0);  // inside: dark
  EXPECT_EQ(at(10, 50), 0);   // outside: dark
  EXPECT_EQ(img.rgba[3], 255);
}

TEST(ContourStack, the_first_contour_is_blue_and_the_last_red) {
  const Image img =
      render_contour_stack({square(0, 0.05), square(0.1, 0.02)}, 200, 200, Vec3d(0, 0, -1));
  long red_outer = 0, blue_outer = 0, red_inner = 0, blue_inner = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const std::size_t i = 4 * (static_cast<std::size_t>(y) * 200 + x);
      const bool inner = std::abs(x - 100) < 45 && std::abs(y - 100) < 45;
      (inner ? red_inner : red_outer) += img.rgba[i];
      (inner ? blue_inner : blue_outer) += img.rgba[i + 2];
    }
  EXPECT_GT(blue_outer, red_outer);  // the first (the large square): blue
  EXPECT_GT(red_inner, blue_inner);  // the last (the small one): red
}

TEST(ContourStack, an_empty_stack_is_a_black_picture) {
  const Image img = render_contour_stack({}, 16, 8, Vec3d(1, 0, 0));
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) EXPECT_EQ(img.rgba[i], 0);
}

}  // namespace
}  // namespace lightpaint
