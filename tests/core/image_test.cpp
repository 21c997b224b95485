#include "lightpaint/core/image.hpp"

#include <gtest/gtest.h>

namespace lightpaint {
namespace {

Image two_by_two() {
  // Rows top to bottom: black, red / green, white.
  Image img;
  img.width = 2;
  img.height = 2;
  img.rgba = {0, 0, 0, 255, 255, 0, 0, 255, 0, 255, 0, 255, 255, 255, 255, 255};
  return img;
}

TEST(Image, samples_texel_centres_exactly_with_v_up) {
  const Image img = two_by_two();
  const auto top_left = img.sample(0.25f, 0.75f);  // v = 0.75 is the top row
  EXPECT_FLOAT_EQ(top_left[0], 0.f);
  const auto top_right = img.sample(0.75f, 0.75f);
  EXPECT_FLOAT_EQ(top_right[0], 1.f);
  EXPECT_FLOAT_EQ(top_right[1], 0.f);
  const auto bottom_left = img.sample(0.25f, 0.25f);
  EXPECT_FLOAT_EQ(bottom_left[1], 1.f);
}

TEST(Image, interpolates_bilinearly_between_texels) {
  const auto c = two_by_two().sample(0.5f, 0.5f);  // the average of all four
  EXPECT_NEAR(c[0], 0.5f, 1e-6);
  EXPECT_NEAR(c[1], 0.5f, 1e-6);
  EXPECT_NEAR(c[2], 0.25f, 1e-6);
}

}  // namespace
}  // namespace lightpaint
