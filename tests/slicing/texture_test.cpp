#include "lightpaint/slicing/texture.hpp"

#include <gtest/gtest.h>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {
namespace {

// A 2x1 texture: left texel red, right texel blue.
Image red_blue() {
  Image img;
  img.width = 2;
  img.height = 1;
  img.rgba = {255, 0, 0, 255, 0, 0, 255, 255};
  return img;
}

TEST(Texture, contour_points_get_uvs_interpolated_along_the_cut_edge) {
  const Mesh quad = shapes::textured_quad();  // uv == (x, y)
  const Contour c = slice(quad, Plane{Vec3d(1, 0, 0), 0.3});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c.polylines[0].closed);
  const std::uint32_t segments = c.polylines[0].end - c.polylines[0].begin - 1;
  ASSERT_GE(segments, 1u);
  for (std::uint32_t i = 0; i < segments; ++i) {
    const SegmentUV uv = segment_uv(quad, c.sources[i]);
    const Vec3d& a = c.points[i];
    const Vec3d& b = c.points[i + 1];
    EXPECT_NEAR(uv.start.x(), a.x(), 1e-6);
    EXPECT_NEAR(uv.start.y(), a.y(), 1e-6);
    EXPECT_NEAR(uv.end.x(), b.x(), 1e-6);
    EXPECT_NEAR(uv.end.y(), b.y(), 1e-6);
  }
}

TEST(Texture, colours_are_sampled_bilinearly_at_the_interpolated_uv) {
  Mesh quad = shapes::textured_quad();
  quad.set_texture(red_blue());
  // u = 0.5 lies halfway between the texel centres 0.25 and 0.75: purple, half of each texel's
  // sRGB value (the colour is linear light).
  Contour c = slice(quad, Plane{Vec3d(1, 0, 0), 0.5});
  auto colour = segment_color(quad, c.sources[0], 0.5f);
  EXPECT_NEAR(colour[0], srgb_to_linear(0.5f), 1e-3);
  EXPECT_NEAR(colour[2], srgb_to_linear(0.5f), 1e-3);
  // u = 0.25 is the red texel's centre.
  c = slice(quad, Plane{Vec3d(1, 0, 0), 0.25});
  colour = segment_color(quad, c.sources[0], 0.3f);
  EXPECT_NEAR(colour[0], 1.f, 1e-3);
  EXPECT_NEAR(colour[2], 0.f, 1e-3);
}

TEST(Texture, seams_keep_each_triangles_own_uvs) {
  // Two triangles sharing an edge but with different UVs on it (a texture seam).
  Mesh m = shapes::textured_quad();
  for (int k = 3; k < 6; ++k) m.corner_uvs[k] += Vec2f(10, 0);  // second triangle shifted
  const Contour c = slice(m, Plane{Vec3d(0, 1, 0), 0.4});
  ASSERT_EQ(c.size(), 1u);
  bool shifted = false, plain = false;
  for (std::uint32_t i = 0; i + 1 < c.points.size(); ++i) {
    const SegmentUV uv = segment_uv(m, c.sources[i]);
    (uv.start.x() > 5 ? shifted : plain) = true;
  }
  EXPECT_TRUE(shifted);
  EXPECT_TRUE(plain);
}

}  // namespace
}  // namespace lightpaint
