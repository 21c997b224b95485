// The vector frame (what the live display sends a browser) lights the pixels render() lights.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "lightpaint/core/shapes.hpp"
#include "lightpaint/render/frame.hpp"

namespace lightpaint {
namespace {

Pose display_at(const Vec3d& origin, double tilt = 0) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(tilt, Vec3d::UnitX()).toRotationMatrix();
  T.translation() = origin;
  return T;
}

double segment_distance(const Vec2d& c, const Vec2d& a, const Vec2d& b) {
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (c - (a + t * ab)).norm();
}

// What a canvas does with the vector frame, as sets of pixels: the lines stroked with round
// joins (every pixel whose centre is within half the width and half a pixel of a segment, as
// render()'s anti-aliasing reaches) and the polygons filled (centre inside).
std::set<std::uint32_t> stroke(const VectorFrame& v) {
  std::set<std::uint32_t> lit;
  const double reach = 0.5 * v.line_width_px + 0.5;
  auto segment = [&](const Vec2f& fa, const Vec2f& fb) {
    const Vec2d a = fa.cast<double>(), b = fb.cast<double>();
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
    const int x1 =
        std::min(v.width - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
    const int y1 =
        std::min(v.height - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (segment_distance(Vec2d(x + 0.5, y + 0.5), a, b) < reach)
          lit.insert(static_cast<std::uint32_t>(y * v.width + x));
  };
  for (const VectorFrame::Line& l : v.lines) {
    for (std::uint32_t i = l.begin; i + 1 < l.end; ++i) segment(v.points[i], v.points[i + 1]);
    if (l.end - l.begin == 1) segment(v.points[l.begin], v.points[l.begin]);
    if (l.closed && l.end - l.begin > 2) segment(v.points[l.end - 1], v.points[l.begin]);
  }
  for (std::size_t k = 0; k < v.polygons(); ++k) {
    const std::uint32_t b = v.polygon_begin[k], e = v.polygon_begin[k + 1];
    float xmin = 1e9f, xmax = -1e9f, ymin = 1e9f, ymax = -1e9f;
    for (std::uint32_t i = b; i < e; ++i) {
      xmin = std::min(xmin, v.polygon_points[i].x());
      xmax = std::max(xmax, v.polygon_points[i].x());
      ymin = std::min(ymin, v.polygon_points[i].y());
      ymax = std::max(ymax, v.polygon_points[i].y());
    }
    for (int y = std::max(0, static_cast<int>(ymin)); y <= std::min<int>(v.height - 1, ymax); ++y)
      for (int x = std::max(0, static_cast<int>(xmin)); x <= std::min<int>(v.width - 1, xmax);
           ++x) {
        // Even-odd rule at the pixel's centre.
        bool inside = false;
        const float cx = x + 0.5f, cy = y + 0.5f;
        for (std::uint32_t i = b, j = e - 1; i < e; j = i++) {
          const Vec2f& p = v.polygon_points[i];
          const Vec2f& q = v.polygon_points[j];
          if ((p.y() > cy) != (q.y() > cy) &&
              cx < (q.x() - p.x()) * (cy - p.y()) / (q.y() - p.y()) + p.x())
            inside = !inside;
        }
        if (inside) lit.insert(static_cast<std::uint32_t>(y * v.width + x));
      }
  }
  return lit;
}

// |A ∩ B| / |A ∪ B| of the vector frame's pixels and render()'s lit ones (any light at all).
double overlap(const std::set<std::uint32_t>& a, const Frame& f, double min_light = 0) {
  std::set<std::uint32_t> b;
  for (std::size_t k = 0; k < f.pixels.size(); ++k)
    if (f.rgb[k][0] + f.rgb[k][1] + f.rgb[k][2] > min_light) b.insert(f.pixels[k]);
  std::size_t both = 0;
  for (std::uint32_t p : a) both += b.count(p);
  return static_cast<double>(both) / static_cast<double>(a.size() + b.size() - both);
}

TEST(VectorFrame, a_sphere_cut_through_its_centre_is_one_closed_loop_on_the_circle) {
  const double r = 0.05;
  const DisplayModel d = display_model("ipad-pro-12.9");
  FrameRenderer renderer(shapes::uv_sphere(r, 256, 128), d);
  VectorFrame v;
  renderer.render_vector(display_at(Vec3d::Zero()), v);
  ASSERT_EQ(v.lines.size(), 1u);
  EXPECT_TRUE(v.lines[0].closed);
  EXPECT_EQ(v.width, 2732);
  EXPECT_NEAR(v.line_width_px, 0.0003 * d.spec.width_px / d.spec.width_m, 1e-3);
  const double px_per_m = d.spec.width_px / d.spec.width_m;
  for (const Vec2f& p : v.points)
    EXPECT_NEAR(std::hypot(p.x() - 1366, p.y() - 1024), r * px_per_m, 1.0);
  EXPECT_NEAR(v.contour_length_m, 2 * M_PI * r, 2 * M_PI * r * 0.002);
  for (const auto& c : v.rgb) EXPECT_EQ(c, (std::array<float, 3>{1, 1, 1}));
}

TEST(VectorFrame, stroked_it_lights_the_pixels_render_lights) {
  // A sub-pixel-fine sphere (merged runs) and a torus cut at a slant (several loops).
  const DisplayModel d = display_model("ipad-pro-12.9");
  {
    FrameRenderer renderer(shapes::uv_sphere(0.05, 64, 2048), d);
    const Pose T = display_at(Vec3d(0, 0, 0.013), 0.3);
    VectorFrame v;
    renderer.render_vector(T, v);
    const Frame f = renderer.render(T);
    EXPECT_LT(v.points.size(), 2048u / 2) << "sub-pixel segments are merged";
    EXPECT_GT(overlap(stroke(v), f), 0.97);
  }
  {
    FrameRenderer renderer(shapes::torus(0.06, 0.02, 256, 64), d);
    const Pose T = display_at(Vec3d(0, 0.01, 0), M_PI / 2 - 0.2);
    VectorFrame v;
    renderer.render_vector(T, v);
    EXPECT_GE(v.lines.size(), 2u);
    EXPECT_GT(overlap(stroke(v), renderer.render(T)), 0.97);
  }
}

TEST(VectorFrame, normal_colours_travel_with_each_point) {
  FrameOptions o;
  o.color = ColorMode::normal;
  FrameRenderer renderer(shapes::uv_sphere(0.05, 128, 64), display_model("ipad-pro-12.9"), o);
  VectorFrame v;
  renderer.render_vector(display_at(Vec3d::Zero()), v);
  ASSERT_EQ(v.rgb.size(), v.points.size());
  // On the equator the outward normal is (x, y, 0) / r: the colour follows the point.
  for (std::size_t i = 0; i < v.points.size(); ++i) {
    const double nx = (v.points[i].x() - 1366), ny = (v.points[i].y() - 1024);
    const double n = std::hypot(nx, ny);
    EXPECT_NEAR(v.rgb[i][0], 0.5 * (nx / n + 1), 0.05);
    EXPECT_NEAR(v.rgb[i][1], 0.5 * (ny / n + 1), 0.05);
  }
}

TEST(VectorFrame, slab_polygons_fill_what_render_fills) {
  Mesh plate;
  plate.positions = {{-0.01, -0.01, 0.01005},
                     {0.01, -0.01, 0.01005},
                     {0.01, 0.01, 0.01005},
                     {-0.01, 0.01, 0.01005}};
  plate.triangles = {{0, 1, 2}, {0, 2, 3}};
  FrameOptions o;
  o.mode = FrameMode::slab;
  FrameRenderer renderer(plate, display_model("ipad-pro-12.9"), o);
  const Pose prev = display_at(Vec3d(0, 0, 0.0098)), at = display_at(Vec3d(0, 0, 0.01)),
             next = display_at(Vec3d(0, 0, 0.0102));
  VectorFrame v;
  renderer.render_vector(at, v, &prev, &next);
  EXPECT_TRUE(v.lines.empty());
  EXPECT_EQ(v.polygons(), 2u);
  EXPECT_GT(overlap(stroke(v), renderer.render(at, &prev, &next)), 0.99);
}

TEST(VectorFrame, uniform_brightness_dims_each_point_as_render_does) {
  // The turn of FrameRendererUniform: spacing (0.1 + x) / 0.1 x 0.2 mm, reference 0.3 mm.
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
  FrameOptions o;
  o.uniform_spacing_m = 0.0003;
  o.merge_runs = false;
  FrameRenderer renderer(plate, display_model("ipad-pro-12.9"), o);
  VectorFrame v;
  renderer.render_vector(at, v, &prev, &next);
  ASSERT_GE(v.points.size(), 2u);
  const DisplaySpec& d = renderer.display().spec;
  for (std::size_t i = 0; i < v.points.size(); ++i) {
    const double x_m = (v.points[i].x() - d.width_px / 2.0) * d.width_m / d.width_px;
    EXPECT_NEAR(v.rgb[i][0], std::min(1.0, (0.1 + x_m) / 0.1 * 0.0002 / 0.0003), 0.01);
  }
}

TEST(VectorFrame, view_compensation_dims_each_point_as_render_does) {
  // The plate cut along the display's x axis; the camera off to the side, so the line is seen
  // from 30° at one end to 45° at the other: each point's value is gain s / (falloff(θ) cos θ).
  Mesh plate;
  plate.positions = {{-0.05, 0, -0.05}, {0.05, 0, -0.05}, {0.05, 0, 0.05}, {-0.05, 0, 0.05}};
  plate.triangles = {{0, 1, 2}, {0, 2, 3}};
  const Pose prev = display_at(Vec3d(0, 0, 0.0098)), at = display_at(Vec3d(0, 0, 0.01)),
             next = display_at(Vec3d(0, 0, 0.0102));
  const DisplayModel display = display_model("ipad-pro-12.9");
  const Vec3d camera(-0.3, 0.0, -0.35);
  auto worth = [&](const Vec3d& p) {
    const Vec3d v = (p - camera).normalized();
    return display.falloff(v.z()) * v.z() / 0.0002;
  };
  FrameOptions o;
  o.merge_runs = false;
  o.view.camera_m = camera;
  o.view.gain = std::min(worth(Vec3d(-0.05, 0, 0.01)), worth(Vec3d(0.05, 0, 0.01)));
  o.view.spacing_m = 0.0002;
  o.view.max_angle_rad = 1.2;
  FrameRenderer renderer(plate, display, o);
  VectorFrame v;
  renderer.render_vector(at, v, &prev, &next);
  ASSERT_GE(v.points.size(), 2u);
  const DisplaySpec& d = renderer.display().spec;
  auto at_px = [&](double x_px) {
    return Vec3d((x_px - d.width_px / 2.0) * d.width_m / d.width_px, 0, 0.01);
  };
  for (std::size_t i = 0; i < v.points.size(); ++i)
    EXPECT_NEAR(v.rgb[i][0], std::min(1.0, o.view.gain / worth(at_px(v.points[i].x()))), 0.01);
  // render(): the pixels on the line's middle row, fully covered, carry the same values.
  const Frame f = renderer.render(at, &prev, &next);
  std::size_t checked = 0;
  double lo = 1, hi = 0;
  for (std::size_t k = 0; k < f.pixels.size(); ++k) {
    const int x = static_cast<int>(f.pixels[k] % static_cast<std::uint32_t>(d.width_px));
    const int y = static_cast<int>(f.pixels[k] / static_cast<std::uint32_t>(d.width_px));
    const double half_px = 0.05 * d.width_px / d.width_m;  // the line's ends, less the caps
    if (y != d.height_px / 2 || std::abs(x + 0.5 - d.width_px / 2.0) > half_px - 5) continue;
    const double expected = std::min(1.0, o.view.gain / worth(at_px(x + 0.5)));
    EXPECT_NEAR(f.rgb[k][0], expected, 0.01) << x;
    lo = std::min(lo, expected), hi = std::max(hi, expected);
    ++checked;
  }
  EXPECT_GT(checked, 500u);
  EXPECT_LT(lo, 0.8 * hi);  // the compensation varies along the line
}

TEST(VectorFrame, a_plane_that_misses_the_model_sends_nothing) {
  FrameRenderer renderer(shapes::uv_sphere(0.05, 64, 32), display_model("ipad-pro-12.9"));
  VectorFrame v;
  renderer.render_vector(display_at(Vec3d(0, 0, 0.2)), v);
  EXPECT_TRUE(v.points.empty());
  EXPECT_TRUE(v.lines.empty());
  EXPECT_EQ(v.polygons(), 0u);
}

}  // namespace
}  // namespace lightpaint
