#include "lightpaint/render/exposure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/render/model_view.hpp"

namespace lightpaint {
namespace {

// A 60 x 45 mm display at 0.1 mm pixels (the iPad's pitch is 0.096 mm), small so the tests run
// quickly under the sanitizers; or another size.
DisplayModel small_display(const char* size = "60x45") {
  DisplayModel d = display_model("ipad-pro-12.9");
  d.spec = display_preset(size);
  return d;
}

// Stations along +z (display axes = model axes) every `spacing_m` from z0 to z1, all lit.
std::vector<Station> straight_sweep(double z0, double z1, double spacing_m) {
  std::vector<Station> s;
  for (int i = 0;; ++i) {
    const double z = z0 + i * spacing_m;
    if (z > z1 + 1e-12) break;
    Station st;
    st.s = i * spacing_m;
    st.T_model_display = Pose::Identity();
    st.T_model_display.translation() = Vec3d(0, 0, z);
    st.lit = true;
    s.push_back(st);
  }
  return s;
}

PinholeCamera front_camera(const Mesh& m, const std::vector<Station>& s, View view = View::front,
                           int width = 320, int height = 240) {
  PinholeCamera c = full_frame_camera(width, height);
  place_camera(c, view, m.positions, s);
  return c;
}

ExposureOptions quick(FrameMode mode) {
  ExposureOptions o;
  o.frame.mode = mode;
  o.error_samples = 20000;
  o.surface_samples = 100000;
  return o;
}

constexpr double kFps = 60;

TEST(Exposure, a_sphere_in_slab_mode_is_painted_on_its_surface_covered_and_true_to_its_outline) {
  // 80 mm across: the 0.3 mm line's half width beyond the outline is 0.4% of the radius (the
  // photo's outline is that much fatter than the model's, at any camera resolution).
  const double r = 0.04;
  const Mesh sphere = shapes::uv_sphere(r, 64, 128);
  const auto sweep = straight_sweep(-r - 0.001, r + 0.001, 0.0002);  // 12 mm/s at 60 fps
  // At 640 x 480 the outline is 400 pixels across: a pixel at the edge is 0.5% of the area.
  const Exposure e =
      simulate_exposure(sphere, small_display("90x90"), sweep, kFps,
                        front_camera(sphere, sweep, View::front, 640, 480), quick(FrameMode::slab));
  const ExposureFigures& f = e.figures;
  EXPECT_EQ(f.frames, sweep.size());
  EXPECT_NEAR(f.exposure_s, sweep.size() / kFps, 1e-12);
  // Light lies within half the line width (0.15 mm) and a pixel of the surface.
  EXPECT_LE(f.p95_error_mm, 0.2);
  EXPECT_LT(f.mean_error_mm, 0.1);
  EXPECT_EQ(f.mean_displacement_mm, 0);
  EXPECT_GE(f.coverage, 0.9995);
  EXPECT_GE(f.silhouette_iou, 0.98);
  EXPECT_GT(f.haze, 0);
}

TEST(Exposure, a_cube_facing_the_display_has_gaps_in_contour_mode_that_slab_mode_closes) {
  const Mesh cube = shapes::box(Vec3d(-0.03, -0.03, -0.03), Vec3d(0.03, 0.03, 0.03));
  const auto sweep = straight_sweep(-0.0313, 0.0313, 0.0002);
  const PinholeCamera cam = front_camera(cube, sweep, View::three_quarter, 640, 480);
  const Exposure contour =
      simulate_exposure(cube, small_display("90x90"), sweep, kFps, cam, quick(FrameMode::contour));
  const Exposure slab =
      simulate_exposure(cube, small_display("90x90"), sweep, kFps, cam, quick(FrameMode::slab));
  // Seen from three-quarter, about half the visible surface is the face towards the camera,
  // parallel to the display: the contour crosses it in no frame.
  EXPECT_LT(contour.figures.coverage, 0.8);
  EXPECT_GE(slab.figures.coverage, 0.9995);
  EXPECT_GE(slab.figures.silhouette_iou, 0.98);
  EXPECT_LT(contour.figures.silhouette_iou, slab.figures.silhouette_iou);
  EXPECT_LE(slab.figures.p95_error_mm, 0.2);
}

TEST(Exposure, latency_displaces_the_light_by_speed_times_latency) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  const double speed = 0.012;  // m/s
  const auto sweep = straight_sweep(-0.03, 0.03, speed / kFps);
  // Only the middle is lit, so the late poses stay on the path.
  std::vector<Station> s = sweep;
  for (Station& st : s) st.lit = std::abs(st.T_model_display.translation().z()) < 0.014;
  ExposureOptions o = quick(FrameMode::contour);
  o.latency_s = 0.030;
  const Exposure e =
      simulate_exposure(sphere, small_display(), s, kFps, front_camera(sphere, s), o);
  EXPECT_NEAR(e.figures.mean_displacement_mm, speed * 0.030 * 1000, 0.003);  // 0.36 mm
  // The light is off the surface by up to that (less where the surface slopes along z).
  EXPECT_GT(e.figures.p95_error_mm, 0.2);
}

TEST(Exposure, prerendered_frames_drift_with_speed_ripple_and_real_time_ones_do_not) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  std::vector<Station> s = straight_sweep(-0.03, 0.03, 0.0002);
  for (Station& st : s) st.lit = std::abs(st.T_model_display.translation().z()) < 0.014;
  ExposureOptions o = quick(FrameMode::contour);
  o.speed_ripple = 0.1;
  o.ripple_hz = 1;
  const PinholeCamera cam = front_camera(sphere, s);
  const Exposure live = simulate_exposure(sphere, small_display(), s, kFps, cam, o);
  o.prerendered = true;
  const Exposure pre = simulate_exposure(sphere, small_display(), s, kFps, cam, o);
  EXPECT_LT(live.figures.mean_displacement_mm, 1e-9);
  // Ripple of 10% at 1 Hz on 12 mm/s: the robot is ahead by up to 0.1 * 12 / pi = 0.38 mm.
  EXPECT_GT(pre.figures.mean_displacement_mm, 0.1);
  EXPECT_LT(pre.figures.mean_displacement_mm, 0.39);
}

TEST(Exposure, a_pose_log_drives_the_display_and_prerendered_frames_drift_from_it) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  const double speed = 0.012;
  std::vector<Station> s = straight_sweep(-0.03, 0.03, speed / kFps);
  for (Station& st : s) st.lit = std::abs(st.T_model_display.translation().z()) < 0.014;
  // The robot ran 25 ms behind the plan: it reached station i's pose at i / fps + 0.025.
  ExposureOptions o = quick(FrameMode::contour);
  for (std::size_t i = 0; i < s.size(); ++i)
    o.pose_log.push_back({static_cast<double>(i) / kFps + 0.025, s[i].T_model_display});
  o.pose_log.insert(o.pose_log.begin(), {0.0, s[0].T_model_display});
  const PinholeCamera cam = front_camera(sphere, s);
  const Exposure live = simulate_exposure(sphere, small_display(), s, kFps, cam, o);
  EXPECT_LT(live.figures.mean_displacement_mm, 1e-9);  // frames follow the logged poses
  o.prerendered = true;
  const Exposure pre = simulate_exposure(sphere, small_display(), s, kFps, cam, o);
  EXPECT_NEAR(pre.figures.mean_displacement_mm, speed * 0.025 * 1000, 0.003);
  // A log that stops before the lit part ends is refused.
  o.pose_log.resize(o.pose_log.size() / 2);
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, o), InputError);
}

TEST(Exposure, the_frames_shown_expose_the_photo_as_the_plan_would_and_their_lag_displaces_it) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  const double speed = 0.012;
  std::vector<Station> s = straight_sweep(-0.03, 0.03, speed / kFps);
  for (Station& st : s) st.lit = std::abs(st.T_model_display.translation().z()) < 0.014;
  const PinholeCamera cam = front_camera(sphere, s);
  const ExposureOptions plain = quick(FrameMode::slab);
  const Exposure planned = simulate_exposure(sphere, small_display(), s, kFps, cam, plain);

  // What a display showed, to the frame, as planned: lit station i from i / fps for a frame,
  // with the display where the plan put it (the pose log on the same clock, 1000 s later).
  ExposureOptions o = plain;
  const double t0 = 1000;
  for (std::size_t i = 0; i < s.size(); ++i) {
    o.pose_log.push_back({t0 + static_cast<double>(i) / kFps, s[i].T_model_display});
    if (!s[i].lit) continue;
    ShownFrame f;
    f.t_s = t0 + (static_cast<double>(i) - 0.5) / kFps;  // its middle at the station's time
    f.duration_s = 1 / kFps;
    f.T_model_content = s[i].T_model_display;
    f.has_prev = f.has_next = true;
    f.prev = s[i - 1].T_model_display;
    f.next = s[i + 1].T_model_display;
    o.shown.push_back(f);
  }
  const Exposure same = simulate_exposure(sphere, small_display(), s, kFps, cam, o);
  EXPECT_EQ(same.figures.frames, planned.figures.frames);
  EXPECT_NEAR(same.figures.exposure_s, planned.figures.exposure_s, 1e-9);
  EXPECT_LT(same.figures.mean_displacement_mm, 1e-6);
  EXPECT_NEAR(same.figures.coverage, planned.figures.coverage, 1e-9);
  EXPECT_NEAR(same.figures.mean_error_mm, planned.figures.mean_error_mm, 1e-9);
  double diff = 0, total = 0;
  for (std::size_t i = 0; i < planned.light.size(); ++i) {
    diff += std::abs(same.light[i] - planned.light[i]);
    total += planned.light[i];
  }
  EXPECT_LT(diff / total, 1e-6);

  // Every frame shown 30 ms late: the light lands speed x 30 ms ahead of where it was meant,
  // and a frame held twice as long puts twice its light in the photo.
  ExposureOptions late = o;
  for (ShownFrame& f : late.shown) f.t_s += 0.030;
  EXPECT_NEAR(
      simulate_exposure(sphere, small_display(), s, kFps, cam, late).figures.mean_displacement_mm,
      speed * 0.030 * 1000, 0.003);
  ExposureOptions once = o;
  once.shown = {o.shown[o.shown.size() / 2]};  // through the sphere's middle
  ExposureOptions held = once;
  held.shown[0].duration_s = 2 / kFps;
  const Exposure e2 = simulate_exposure(sphere, small_display(), s, kFps, cam, held);
  const Exposure e1 = simulate_exposure(sphere, small_display(), s, kFps, cam, once);
  double l1 = 0, l2 = 0;
  for (std::size_t i = 0; i < e1.light.size(); ++i) l1 += e1.light[i], l2 += e2.light[i];
  EXPECT_GT(l1, 0);
  EXPECT_NEAR(l2 / l1, 2, 0.02);

  // Refused: no poses, poses that do not reach the frames, imperfections on top, disorder.
  ExposureOptions bad = o;
  bad.pose_log.clear();
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, bad), InputError);
  bad = o;
  for (ShownFrame& f : bad.shown) f.t_s += 5;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, bad), InputError);
  bad = o;
  bad.latency_s = 0.01;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, bad), InputError);
  bad = o;
  std::swap(bad.shown[3], bad.shown[4]);
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, bad), InputError);
  bad = o;
  bad.shown[2].duration_s = 0;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, bad), InputError);
}

TEST(Exposure, a_calibration_offset_moves_every_point_of_light_by_that_offset) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  const auto s = straight_sweep(-0.013, 0.013, 0.0002);
  ExposureOptions o = quick(FrameMode::contour);
  o.calib_error_mm = 1.5;
  const Exposure e =
      simulate_exposure(sphere, small_display(), s, kFps, front_camera(sphere, s), o);
  EXPECT_NEAR(e.figures.mean_displacement_mm, 1.5, 1e-6);
}

TEST(Exposure, the_haze_is_the_black_level_and_scales_with_one_over_the_contrast) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  const auto s = straight_sweep(-0.013, 0.013, 0.0004);
  const PinholeCamera cam = front_camera(sphere, s);
  DisplayModel d = small_display();
  d.contrast = 1000;
  const double h1000 =
      simulate_exposure(sphere, d, s, kFps, cam, quick(FrameMode::contour)).figures.haze;
  d.contrast = 500;
  const Exposure e500 = simulate_exposure(sphere, d, s, kFps, cam, quick(FrameMode::contour));
  EXPECT_GT(h1000, 0);
  EXPECT_NEAR(e500.figures.haze / h1000, 2 * 999.0 / 998.0, 0.01);  // white - black changes too
  // Seen face-on from the front, the display's black at the image centre is black x exposure.
  const std::size_t centre = static_cast<std::size_t>(cam.height / 2) * cam.width + cam.width / 2;
  EXPECT_NEAR(e500.haze[centre], d.black_nits() * static_cast<double>(s.size()) / kFps,
              0.02 * d.black_nits() * static_cast<double>(s.size()) / kFps);
}

// A flat annular sector in the x-z plane, radii [r0, r1], angles [a0, a1] about the y axis.
Mesh annular_sector(double r0, double r1, double a0, double a1, int nr, int na) {
  Mesh m;
  for (int j = 0; j <= na; ++j)
    for (int i = 0; i <= nr; ++i) {
      const double r = r0 + (r1 - r0) * i / nr, a = a0 + (a1 - a0) * j / na;
      m.positions.emplace_back(r * std::cos(a), 0, r * std::sin(a));
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nr + 1) + i); };
  for (int j = 0; j < na; ++j)
    for (int i = 0; i < nr; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// A circular arc of radius R about the y axis in the x-z plane: display x radial (outwards), y
// along the model's -y... z along the tangent.
std::vector<Station> arc_sweep(double R, double a0, double a1, double spacing_m) {
  std::vector<Station> s;
  const double da = spacing_m / R;
  for (int i = 0;; ++i) {
    const double a = a0 + i * da;
    if (a > a1) break;
    Station st;
    st.s = i * spacing_m;
    Pose T = Pose::Identity();
    const Vec3d x(std::cos(a), 0, std::sin(a)), z(-std::sin(a), 0, std::cos(a));
    T.linear().col(0) = x;
    T.linear().col(1) = z.cross(x);
    T.linear().col(2) = z;
    T.translation() = R * x;
    st.T_model_display = T;
    st.lit = true;
    s.push_back(st);
  }
  return s;
}

TEST(Exposure, uniform_brightness_evens_out_the_light_of_a_curved_sweep) {
  constexpr double deg = std::numbers::pi / 180;
  const double R = 0.06;
  // The plate spans radii 38 to 82 mm: the inner edge moves at 0.63 of the centre's speed, the
  // outer at 1.37, so without compensation the light per area varies about twofold.
  const Mesh plate = annular_sector(0.038, 0.082, 10 * deg, 50 * deg, 22, 60);
  const auto s = arc_sweep(R, 5 * deg, 55 * deg, 0.0002);
  const PinholeCamera cam = front_camera(plate, s, View::top);
  ExposureOptions o = quick(FrameMode::contour);
  const double plain =
      simulate_exposure(plate, small_display(), s, kFps, cam, o).figures.brightness_cv;
  o.uniform_brightness = true;
  const Exposure u = simulate_exposure(plate, small_display(), s, kFps, cam, o);
  EXPECT_GT(plain, 0.2);
  EXPECT_LT(u.figures.brightness_cv, 0.10);
  EXPECT_NEAR(u.figures.reference_spacing_mm, 0.2 * 0.082 / R, 0.01);
}

TEST(Exposure, occlusion_hides_what_is_behind_the_model) {
  // A big sphere in front of a small one, and a second small one beside, seen from the front.
  Mesh scene = shapes::uv_sphere(0.012, 32, 64);
  auto add = [&](const Mesh& m) {
    const auto base = static_cast<std::uint32_t>(scene.positions.size());
    for (const Vec3d& p : m.positions) scene.positions.push_back(p);
    for (const Triangle& t : m.triangles)
      scene.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  };
  add(shapes::uv_sphere(0.004, 16, 32, Vec3d(0, 0, 0.02)));     // hidden behind
  add(shapes::uv_sphere(0.004, 16, 32, Vec3d(0.02, 0, 0.02)));  // beside: seen
  const auto s = straight_sweep(-0.013, 0.025, 0.0004);
  const PinholeCamera cam = front_camera(scene, s);
  const ModelView view(scene, cam);
  EXPECT_FALSE(view.visible(Vec3d(0, 0, 0.016)));    // the hidden sphere's front pole
  EXPECT_TRUE(view.visible(Vec3d(0.02, 0, 0.016)));  // the seen one's
  EXPECT_TRUE(view.visible(Vec3d(0, 0, -0.012)));    // the big sphere's front pole
  EXPECT_FALSE(view.visible(Vec3d(0, 0, 0.012)));    // its back pole

  FrameRenderer renderer(scene, small_display());
  renderer.set_occlusion(&view);
  Pose T = Pose::Identity();
  T.translation() = Vec3d(0, 0, 0.02);  // through both small spheres' centres
  const Frame f = renderer.render(T);
  const DisplaySpec& d = small_display().spec;
  std::size_t hidden = 0, seen = 0;
  for (const std::uint32_t idx : f.pixels) {
    const double x = (idx % d.width_px + 0.5) * d.width_m / d.width_px - d.width_m / 2;
    (x > 0.01 ? seen : hidden) += 1;
  }
  EXPECT_EQ(hidden, 0u);
  EXPECT_GT(seen, 100u);
}

// A sphere coloured three ways: two materials (the +x half orange, the other blue), vertex
// colours (yellow at the bottom to green at the top), and a planar-mapped texture of magenta and
// orange squares.
std::vector<Mesh> coloured_spheres(double r) {
  const Mesh sphere = shapes::uv_sphere(r, 32, 64);
  std::vector<Mesh> out(3, sphere);
  Mesh& halves = out[0];
  halves.materials.resize(2);
  halves.materials[0].color = {0.9f, 0.25f, 0.02f, 1};
  halves.materials[1].color = {0.02f, 0.1f, 0.8f, 1};
  for (Material& m : halves.materials) m.has_color = true;
  for (const Triangle& t : sphere.triangles) {
    const double x =
        sphere.positions[t[0]].x() + sphere.positions[t[1]].x() + sphere.positions[t[2]].x();
    halves.triangle_materials.push_back(x > 0 ? 0 : 1);
  }
  Mesh& graded = out[1];
  for (const Triangle& t : sphere.triangles)
    for (std::uint32_t v : t) {
      const float f = static_cast<float>(0.5 + 0.5 * sphere.positions[v].y() / r);
      graded.corner_colors.push_back({0.8f * (1 - f), 0.7f, 0.05f, 1});
    }
  Mesh& textured = out[2];
  Image checker;
  checker.width = checker.height = 2;
  checker.rgba = {230, 30, 200, 255, 250, 150, 20, 255, 250, 150, 20, 255, 230, 30, 200, 255};
  textured.set_texture(checker);
  for (const Triangle& t : sphere.triangles)
    for (std::uint32_t v : t)
      textured.corner_uvs.emplace_back(static_cast<float>(sphere.positions[v].x() / r),
                                       static_cast<float>(sphere.positions[v].y() / r));
  return out;
}

TEST(Exposure, the_photo_keeps_the_models_colours) {
  // Painted in the model's colours on an OLED-like display (no black glow to wash them out):
  // the photo's mean hue within 10 degrees of the surface's area-weighted mean colour, its
  // saturation at least 0.8 of the surface's.
  const double r = 0.015;
  const auto s = straight_sweep(-r - 0.001, r + 0.001, 0.0004);
  DisplayModel oled = small_display();
  oled.contrast = 1e6;
  ExposureOptions o = quick(FrameMode::slab);
  o.frame.color = ColorMode::texture;
  for (const Mesh& m : coloured_spheres(r)) {
    const Exposure e = simulate_exposure(m, oled, s, kFps, front_camera(m, s), o);
    const ExposureFigures& f = e.figures;
    ASSERT_TRUE(f.colour);
    const Hsv surface = hsv_of_linear(f.surface_rgb);
    EXPECT_GT(surface.saturation, 0.3);  // a colour with a hue to keep
    EXPECT_LE(f.hue_error_deg, 10) << surface.hue_deg;
    EXPECT_GE(f.saturation_ratio, 0.8);
    EXPECT_LE(f.saturation_ratio, 1.1);
  }
  // In one colour the figures are not asked for.
  o.frame.color = ColorMode::solid;
  const Mesh plain = shapes::uv_sphere(r, 32, 64);
  EXPECT_FALSE(simulate_exposure(plain, oled, s, kFps, front_camera(plain, s), o).figures.colour);
}

TEST(Exposure, refuses_a_sweep_without_lit_stations) {
  const Mesh sphere = shapes::uv_sphere(0.01, 16, 32);
  auto s = straight_sweep(-0.011, 0.011, 0.001);
  const PinholeCamera cam = front_camera(sphere, s);
  for (Station& st : s) st.lit = false;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam), InputError);
}

TEST(Exposure, refuses_a_camera_inside_or_behind_the_model) {
  const Mesh sphere = shapes::uv_sphere(0.01, 16, 32);
  const auto s = straight_sweep(-0.011, 0.011, 0.001);
  PinholeCamera cam = front_camera(sphere, s);
  cam.T_model_camera.translation() = Vec3d(0, 0, 0.002);
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam), InputError);
}

TEST(Exposure, refuses_bad_imperfections) {
  const Mesh sphere = shapes::uv_sphere(0.01, 16, 32);
  const auto s = straight_sweep(-0.011, 0.011, 0.001);
  const PinholeCamera cam = front_camera(sphere, s);
  ExposureOptions o;
  o.latency_s = -0.01;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, o), InputError);
  o = {};
  o.speed_ripple = 1.5;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, o), InputError);
  o = {};
  o.calib_error_deg = 200;
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, kFps, cam, o), InputError);
  EXPECT_THROW(simulate_exposure(sphere, small_display(), s, 0, cam), InputError);
}

TEST(Exposure, the_photo_rolls_off_highlights_and_the_linear_file_keeps_two_stops_above_white) {
  const Mesh sphere = shapes::uv_sphere(0.012, 32, 64);
  const auto s = straight_sweep(-0.013, 0.013, 0.0004);
  const Exposure e = simulate_exposure(sphere, small_display(), s, kFps, front_camera(sphere, s),
                                       quick(FrameMode::slab));
  const Image photo = tone_map(e);
  const auto lin = linear16(e);
  ASSERT_EQ(photo.rgba.size(), static_cast<std::size_t>(e.width) * e.height * 4);
  ASSERT_EQ(lin.size(), static_cast<std::size_t>(e.width) * e.height * 3);
  // Brighter light is never darker in either; the brightest pixel is not clipped in linear.
  std::size_t brightest = 0;
  for (std::size_t i = 0; i < e.haze.size(); ++i)
    if (e.value(i, 0) > e.value(brightest, 0)) brightest = i;
  EXPECT_LT(lin[3 * brightest], 65535);
  for (std::size_t i = 0; i + 1 < e.haze.size(); i += 97) {
    const std::size_t j = i + 1;
    if (e.value(i, 0) < e.value(j, 0)) {
      EXPECT_LE(photo.rgba[4 * i], photo.rgba[4 * j]);
      EXPECT_LE(lin[3 * i], lin[3 * j]);
    }
  }
  EXPECT_GT(e.white(), e.key());
  EXPECT_NEAR(e.white(1), e.white() / 2, 1e-9 * e.white());
}

}  // namespace
}  // namespace lightpaint
