#include "lightpaint/render/frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/render/display_model.hpp"

namespace lightpaint {
namespace {

Pose display_at(const Vec3d& origin) {
  Pose T = Pose::Identity();
  T.translation() = origin;
  return T;
}

TEST(FrameRenderer, a_sphere_cut_through_its_centre_lights_a_circle_of_its_radius) {
  const double r = 0.05;
  const Mesh sphere = shapes::uv_sphere(r, 256, 128);
  const DisplayModel d = display_model("ipad-pro-12.9");
  FrameOptions o;
  o.line_width_m = 0.0005;
  FrameRenderer renderer(sphere, d, o);
  const Frame f = renderer.render(display_at(Vec3d::Zero()));
  ASSERT_EQ(f.width, 2732);
  EXPECT_NEAR(f.contour_length_m, 2 * M_PI * r, 2 * M_PI * r * 0.002);
  const double px = d.spec.width_m / d.spec.width_px, py = d.spec.height_m / d.spec.height_px;
  double lit = 0;
  for (std::size_t k = 0; k < f.pixels.size(); ++k) {
    const int x = static_cast<int>(f.pixels[k] % 2732), y = static_cast<int>(f.pixels[k] / 2732);
    const double u = (x + 0.5 - 1366) * px, v = (y + 0.5 - 1024) * py;
    // Every lit pixel is within half the line width and one pixel of the circle.
    EXPECT_LT(std::abs(std::hypot(u, v) - r), 0.5 * o.line_width_m + 1.5 * px);
    lit += f.rgb[k][0];
  }
  // The light drawn is the line's area, in pixels (coverage sums to length x width).
  EXPECT_NEAR(lit * px * py, 2 * M_PI * r * o.line_width_m, 2 * M_PI * r * o.line_width_m * 0.05);
}

TEST(FrameRenderer, merged_runs_light_the_same_pixels_as_every_segment) {
  const Mesh sphere = shapes::uv_sphere(0.05, 64, 2048);  // sub-pixel segments on the equator
  const Pose T = display_at(Vec3d(0, 0, 0.013));
  FrameOptions merged, each;
  each.merge_runs = false;
  const Frame a = FrameRenderer(sphere, display_model("ipad-pro-12.9"), merged).render(T);
  const Frame b = FrameRenderer(sphere, display_model("ipad-pro-12.9"), each).render(T);
  ASSERT_GT(b.pixels.size(), 1000u);
  EXPECT_NEAR(static_cast<double>(a.pixels.size()), static_cast<double>(b.pixels.size()),
              0.01 * static_cast<double>(b.pixels.size()));
  double la = 0, lb = 0;
  for (const auto& c : a.rgb) la += c[0];
  for (const auto& c : b.rgb) lb += c[0];
  EXPECT_NEAR(la, lb, 0.005 * lb);
}

TEST(FrameRenderer, a_plane_that_misses_the_model_lights_nothing) {
  const Mesh sphere = shapes::uv_sphere(0.05, 64, 32);
  FrameRenderer renderer(sphere, display_model("ipad-pro-12.9"));
  const Frame f = renderer.render(display_at(Vec3d(0, 0, 0.2)));
  EXPECT_TRUE(f.pixels.empty());
  EXPECT_EQ(f.contour_points, 0u);
}

TEST(FrameRenderer, consecutive_frames_do_not_leak_into_each_other) {
  const Mesh sphere = shapes::uv_sphere(0.05, 64, 32);
  FrameRenderer renderer(sphere, display_model("ipad-pro-12.9"));
  const Frame a = renderer.render(display_at(Vec3d(0, 0, 0.0)));
  const Frame b = renderer.render(display_at(Vec3d(0, 0, 0.049)));
  const Frame a2 = renderer.render(display_at(Vec3d(0, 0, 0.0)));
  EXPECT_LT(b.pixels.size(), a.pixels.size());
  EXPECT_EQ(a.pixels.size(), a2.pixels.size());
}

TEST(FrameRenderer, normal_colours_point_outwards) {
  const Mesh sphere = shapes::uv_sphere(0.05, 128, 64);
  FrameOptions o;
  o.color = ColorMode::normal;
  FrameRenderer renderer(sphere, display_model("ipad-pro-12.9"), o);
  const Frame f = renderer.render(display_at(Vec3d::Zero()));
  ASSERT_FALSE(f.pixels.empty());
  // A pixel on the right of the circle (+x): its normal is +x, so red is high, green at half.
  std::size_t best = 0;
  for (std::size_t k = 0; k < f.pixels.size(); ++k)
    if (f.pixels[k] % 2732 > f.pixels[best] % 2732) best = k;
  const float cov = std::max({f.rgb[best][0], f.rgb[best][1], f.rgb[best][2]});
  EXPECT_GT(f.rgb[best][0], 0.9f * cov);
}

TEST(FrameRendererInput, texture_colours_without_a_texture_are_refused) {
  FrameOptions o;
  o.color = ColorMode::texture;
  EXPECT_THROW(FrameRenderer(shapes::uv_sphere(0.05, 16, 8), display_model("ipad-pro-12.9"), o),
               InputError);
  EXPECT_THROW(parse_color_mode("rainbow"), InputError);
}

TEST(DisplayModel, black_level_and_falloff) {
  const DisplayModel d = display_model("ipad-pro-12.9");
  EXPECT_DOUBLE_EQ(d.black_nits(), 0.6);
  EXPECT_DOUBLE_EQ(d.falloff(1.0), 1.0);
  EXPECT_DOUBLE_EQ(d.falloff(-0.5), 0.0);  // behind the display
  EXPECT_LT(d.falloff(0.5), 0.5);
}

// A 20 x 20 mm square plate parallel to the display, at depth z.
Mesh plate_at(double z) {
  Mesh m;
  m.positions = {{-0.01, -0.01, z}, {0.01, -0.01, z}, {0.01, 0.01, z}, {-0.01, 0.01, z}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST(FrameRendererSlab, fills_a_face_parallel_to_the_display_inside_its_slab) {
  // The plate at z = 10.05 mm; frames every 0.2 mm at 9.8, 10.0 and 10.2 mm.
  const Mesh plate = plate_at(0.01005);
  const DisplayModel d = display_model("ipad-pro-12.9");
  const Pose prev = display_at(Vec3d(0, 0, 0.0098)), at = display_at(Vec3d(0, 0, 0.01)),
             next = display_at(Vec3d(0, 0, 0.0102));
  FrameOptions contour_options, slab_options;
  slab_options.mode = FrameMode::slab;
  FrameRenderer contour(plate, d, contour_options), slab(plate, d, slab_options);
  EXPECT_TRUE(contour.render(at, &prev, &next).pixels.empty());  // the plane misses the cube
  const Frame f = slab.render(at, &prev, &next);
  double light = 0;
  for (const auto& c : f.rgb) light += c[0];
  const double px = d.spec.width_m / d.spec.width_px, py = d.spec.height_m / d.spec.height_px;
  EXPECT_NEAR(light * px * py, 0.02 * 0.02, 0.02 * 0.02 * 0.01);  // the face's area, lit once
  // The next frame's slab [10.1, 10.3) mm does not hold it again.
  const Pose after = display_at(Vec3d(0, 0, 0.0104));
  EXPECT_TRUE(slab.render(next, &at, &after).pixels.empty());
}

TEST(FrameRendererSlab, a_face_on_the_plane_between_two_frames_is_drawn_by_exactly_one) {
  const Mesh plate = plate_at(0.0101);
  FrameOptions o;
  o.mode = FrameMode::slab;
  FrameRenderer slab(plate, display_model("ipad-pro-12.9"), o);
  const Pose a = display_at(Vec3d(0, 0, 0.0098)), b = display_at(Vec3d(0, 0, 0.01)),
             c = display_at(Vec3d(0, 0, 0.0102)), e = display_at(Vec3d(0, 0, 0.0104));
  const std::size_t first = slab.render(b, &a, &c).pixels.size();
  const std::size_t second = slab.render(c, &b, &e).pixels.size();
  EXPECT_TRUE((first == 0) != (second == 0)) << first << " " << second;
  EXPECT_GT(first + second, 40000u);
}

TEST(FrameRendererUniform, dims_the_inner_side_of_a_turn_by_its_spacing) {
  // A turn about the axis x = -0.1 m (display frame), 0.2 mm per frame at the centre: a point
  // at x moves (0.1 + x) / 0.1 as far. A plate in the plane y = 0 is cut along the x axis.
  Mesh plate;
  plate.positions = {{-0.05, 0, -0.05}, {0.05, 0, -0.05}, {0.05, 0, 0.05}, {-0.05, 0, 0.05}};
  plate.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto turned = [](double angle) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(-angle, Vec3d::UnitY()).toRotationMatrix();
    T.translation() = Vec3d(-0.1, 0, 0) + T.linear() * Vec3d(0.1, 0, 0);
    return T;
  };
  const double step = 0.0002 / 0.1;
  const Pose prev = turned(-step), at = turned(0), next = turned(step);
  EXPECT_NEAR(FrameRenderer::local_spacing(at, &prev, &next, Vec2d(0, 0)), 0.0002, 1e-9);
  EXPECT_NEAR(FrameRenderer::local_spacing(at, &prev, &next, Vec2d(0.05, 0)), 0.0003, 1e-8);
  EXPECT_NEAR(FrameRenderer::local_spacing(at, &prev, &next, Vec2d(-0.05, 0)), 0.0001, 1e-8);
  FrameOptions o;
  o.uniform_spacing_m = 0.0003;
  FrameRenderer r(plate, display_model("ipad-pro-12.9"), o);
  const Frame f = r.render(at, &prev, &next);
  ASSERT_GT(f.pixels.size(), 1000u);
  const DisplaySpec& d = r.display().spec;
  // On the line's centre row, intensity = spacing / 0.3 mm.
  int checked = 0;
  for (std::size_t k = 0; k < f.pixels.size(); ++k) {
    const int x = static_cast<int>(f.pixels[k] % d.width_px),
              y = static_cast<int>(f.pixels[k] / d.width_px);
    if (y != d.height_px / 2 && y != d.height_px / 2 - 1) continue;
    const double u = (x + 0.5) * d.width_m / d.width_px - d.width_m / 2;
    if (std::abs(u) > 0.045) continue;
    EXPECT_NEAR(f.rgb[k][0], (0.1 + u) / 0.15, 0.01) << u;
    ++checked;
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace lightpaint

namespace lightpaint {
namespace {

TEST(DisplayModel, the_oled_ipads_have_their_pixel_pitch_and_no_black_light) {
  // Apple's 264 pixels per inch on both 2024 iPad Pros; an OLED's black emits nothing, an LCD's
  // a thousandth of its white.
  for (const char* name : {"ipad-pro-13", "ipad-pro-11"}) {
    const DisplayModel d = display_model(name);
    EXPECT_NEAR(d.spec.pixel_pitch_m(), 0.0254 / 264, 1e-9) << name;
    EXPECT_GT(d.spec.outer_width_m(), d.spec.width_m) << name;
    EXPECT_EQ(d.black_nits(), 0.0) << name;
    EXPECT_EQ(d.spec.refresh_hz, 120) << name;
  }
  EXPECT_EQ(display_model("ipad-pro-13").spec.width_px, 2752);
  EXPECT_EQ(display_model("ipad-pro-11").spec.height_px, 1668);
  EXPECT_NEAR(display_model("ipad-pro-12.9").black_nits(), 0.6, 1e-12);
}

}  // namespace
}  // namespace lightpaint
