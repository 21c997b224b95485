// The live loop in real time on a sweep whose answers are known: a sphere cut by a display moving
// straight through it at 20 mm/s, poses at 500 Hz, a simulated 60 Hz display.
#include "lightpaint/live/live_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/live/shoot.hpp"
#include "lightpaint/live/wire.hpp"
#include "lightpaint/render/camera.hpp"

namespace lightpaint {
namespace {

// Stations every 1/3 mm along x from -30 to +30 mm (20 mm/s at 60 fps), the display's normal
// along x; lit from -25 to +25 mm.
std::vector<Station> straight_stations() {
  std::vector<Station> out;
  for (int i = 0; i <= 180; ++i) {
    Station st;
    st.s = i * 0.06 / 180;
    st.T_model_display = Pose::Identity();
    st.T_model_display.linear() =
        Eigen::AngleAxisd(std::numbers::pi / 2, Vec3d::UnitY()).toRotationMatrix();
    st.T_model_display.translation() = Vec3d(-0.03 + st.s, 0, 0);
    st.lit = std::abs(st.T_model_display.translation().x()) <= 0.025 + 1e-12;
    out.push_back(st);
  }
  return out;
}

struct Fixture {
  Mesh sphere = shapes::uv_sphere(0.02, 64, 32);
  LiveScene scene;
  Fixture() {
    scene.model = &sphere;
    scene.display = display_model("ipad-pro-12.9");
    scene.stations = straight_stations();
  }
};

// The sweep at 20 mm/s, poses at 500 Hz arriving 50 ms late, on a simulated 60 Hz display.
LiveSummary run_delayed(LiveLoop& loop, bool predict) {
  ScheduledStreamOptions so;
  so.delay = std::chrono::milliseconds(50);
  ScheduledStream stream(
      plan_speed_source(loop.path(), 0.020, loop.lit_start(), loop.lit_end(), 500), so);
  SimulatedDisplay display(60, std::chrono::milliseconds(2));
  LiveOptions o;
  o.auto_latency = true;
  o.predict = predict;
  return loop.run(stream, display, o);
}

TEST(LiveLoop, prediction_cancels_50_ms_of_delay_at_20_mm_per_s) {
  Fixture f;
  LiveLoop loop(f.scene);
  const LiveSummary with = run_delayed(loop, true);
  const LiveSummary without = run_delayed(loop, false);
  ASSERT_GT(with.presented, 100u);
  // Uncompensated, the light lands 50 ms (1 mm) + the display's own latency behind.
  EXPECT_GT(without.mean_displacement_mm, 1.0);
  EXPECT_LE(with.mean_displacement_mm, 0.1) << "without: " << without.mean_displacement_mm;
  EXPECT_EQ(with.stale_lit, 0u);
  // Lit from -25 to +25 mm only (2.5 s of the 3 s), and every lit frame made in well under 2 ms.
  EXPECT_NEAR(static_cast<double>(with.lit) / static_cast<double>(with.frames), 50.0 / 60, 0.03);
  EXPECT_LT(with.ready_ms.p50, 2.0);
  EXPECT_NEAR(with.photon_ms.p50, 50 + with.display_latency_ms, 17);
}

TEST(LiveLoop, the_photo_of_the_frame_log_shows_the_light_where_it_belongs_with_prediction) {
  Fixture f;
  LiveLoop loop(f.scene);
  PinholeCamera camera = full_frame_camera(320, 240);
  place_camera(camera, View::three_quarter, f.sphere.positions, f.scene.stations);
  auto photo = [&](bool predict) {
    const LiveSummary sum = run_delayed(loop, predict);
    const ShownSweep shown = loop.shown_frames(loop.records());
    // Every refresh of the lit 2.5 s shows one frame, for one refresh.
    EXPECT_NEAR(static_cast<double>(shown.frames.size()), 2.5 * 60, 3);
    EXPECT_EQ(shown.lit_logged, sum.lit);
    double lit_s = 0;
    for (const ShownFrame& s : shown.frames) {
      lit_s += s.duration_s;
      EXPECT_NEAR(s.duration_s, 1.0 / 60, 0.004);
    }
    EXPECT_NEAR(lit_s, 2.5, 0.05);
    ExposureOptions eo;
    eo.error_samples = 20000;
    eo.surface_samples = 50000;
    eo.shown = shown.frames;
    eo.pose_log = shown.poses;
    return simulate_exposure(f.sphere, f.scene.display, f.scene.stations, 60, camera, eo).figures;
  };
  const ExposureFigures with = photo(true), without = photo(false);
  // 50 ms at 20 mm/s is 1 mm, plus the display's own latency and half a refresh.
  EXPECT_GT(without.mean_displacement_mm, 1.0);
  EXPECT_LE(with.mean_displacement_mm, 0.1) << "without: " << without.mean_displacement_mm;
  EXPECT_LT(with.mean_error_mm, 0.2);
  EXPECT_GT(with.coverage, without.coverage);
}

// A schedule along the straight path with the samples between t0 and t1 missing (a stream that
// stops and comes back), the program lit throughout.
ScheduledSource with_gap(const ToolPath& path, double t0, double t1) {
  std::vector<LivePose> samples;
  for (int i = 0; i < 1000; ++i) {
    const double t = i / 500.0;
    if (t > t0 && t < t1) continue;
    LivePose p;
    p.t_s = t;
    p.T_base_tool = path.at(0.005 + 0.02 * t);
    p.program_lit = true;
    p.running = true;
    samples.push_back(p);
  }
  return ScheduledSource(samples);
}

TEST(LiveLoop, a_stream_that_stops_is_dark_within_a_frame_and_lit_again_when_it_returns) {
  Fixture f;
  LiveLoop loop(f.scene);
  ScheduledStream stream(with_gap(loop.path(), 0.8, 1.2));
  SimulatedDisplay display(60, std::chrono::milliseconds(2));
  std::vector<std::pair<GateState, std::string>> changes;
  LiveOptions o;
  o.on_state = [&](double, GateState s, const std::string& why) { changes.emplace_back(s, why); };
  const LiveSummary sum = loop.run(stream, display, o);
  EXPECT_EQ(sum.stale_lit, 0u);
  // The last lit frame before the gap, the first dark one after it.
  const std::vector<FrameRecord>& r = loop.records();
  std::size_t k = 0;
  while (k < r.size() && !(r[k].state == GateState::lit && r[k].pose_t_s >= 0.8 - 1e-9)) ++k;
  ASSERT_LT(k + 1, r.size());
  const FrameRecord& last_lit = r[k];
  const FrameRecord& dark = r[k + 1];
  EXPECT_EQ(dark.state, GateState::stale);
  // Dark within one 60 Hz frame of the last pose's arrival, unless this computer held the loop
  // up (a virtual machine stops threads for 10-30 ms now and then): then by that much more.
  const double allowance = sum.late_wakes > 0 ? sum.max_late_wake_ms / 1e3 : 0;
  EXPECT_LT(dark.ready_host_s - last_lit.arrival_host_s, 1.0 / 60 + allowance);
  // And lit again with the first pose after the gap, without a restart.
  std::size_t j = k + 1;
  while (j < r.size() && r[j].state != GateState::lit) ++j;
  ASSERT_LT(j, r.size());
  EXPECT_NEAR(r[j].pose_t_s, 1.2, 0.003);
  bool saw_stale = false;
  for (const auto& [s, why] : changes)
    saw_stale |= s == GateState::stale && why.find("old") != std::string::npos;
  EXPECT_TRUE(saw_stale);
}

TEST(LiveLoop, dark_while_the_program_says_dark_or_the_arm_stops) {
  Fixture f;
  LiveLoop loop(f.scene);
  std::vector<LivePose> samples;
  for (int i = 0; i < 300; ++i) {
    LivePose p;
    p.t_s = i / 500.0;
    p.T_base_tool = loop.path().at(0.02 + 0.02 * p.t_s);
    p.program_lit = i >= 100;  // dark for the first 0.2 s
    p.running = i < 200;       // a protective stop at 0.4 s
    samples.push_back(p);
  }
  ScheduledStream stream{ScheduledSource(samples)};
  SimulatedDisplay display(60, std::chrono::milliseconds(2));
  loop.run(stream, display, LiveOptions{});
  for (const FrameRecord& r : loop.records()) {
    if (r.pose_t_s < 0.2 - 1e-9) {
      EXPECT_EQ(r.state, GateState::program_dark) << r.pose_t_s;
    }
    if (r.pose_t_s > 0.4 - 1e-9) {
      EXPECT_EQ(r.state, GateState::not_running) << r.pose_t_s;
    }
    if (r.pose_t_s > 0.21 && r.pose_t_s < 0.39) {
      EXPECT_EQ(r.state, GateState::lit) << r.pose_t_s;
    }
  }
}

TEST(LiveLoop, kinetic_the_fixed_display_shows_the_plane_the_moving_camera_stands_for) {
  // The display fixed 0.8 m in front of the base, the virtual camera 0.5 m from the model: the
  // camera rides the kinetic path, and the frames cut the sphere where the light painting would.
  Fixture f;
  LiveScene::Kinetic k;
  k.T_base_display_fixed.translation() = Vec3d(0.8, 0, 0.5);
  k.T_base_camera_virtual.linear() =
      Eigen::AngleAxisd(-std::numbers::pi / 2, Vec3d::UnitY()).toRotationMatrix();
  k.T_base_camera_virtual.translation() = Vec3d(0.5, 0, 0);
  f.scene.kinetic = k;
  LiveLoop loop(f.scene);
  // The camera's path stands for the stations' display poses, station by station.
  for (std::size_t i = 0; i < f.scene.stations.size(); i += 30) {
    const Pose c = kinetic_content_pose(loop.path().at(f.scene.stations[i].s), f.scene.T_base_model,
                                        k.T_base_display_fixed, k.T_base_camera_virtual);
    EXPECT_LT((c.translation() - f.scene.stations[i].T_model_display.translation()).norm(), 1e-9);
    EXPECT_LT(rotation_angle_between(c.linear(), f.scene.stations[i].T_model_display.linear()),
              1e-9);
  }
  ScheduledStream stream(
      plan_speed_source(loop.path(), 0.06, loop.lit_start(), loop.lit_end(), 500));
  SimulatedDisplay display(60, std::chrono::milliseconds(2));
  const LiveSummary sum = loop.run(stream, display, LiveOptions{});
  ASSERT_GT(sum.lit, 300u);
  std::size_t inside = 0, outside = 0;
  for (const FrameRecord& r : loop.records()) {
    if (r.state != GateState::lit) continue;
    const double x = -0.03 + r.s_predicted_m;  // the display plane's place along the model's x
    if (std::abs(x) < 0.019) {
      EXPECT_GT(r.crossings, 0u) << x;
      ++inside;
    } else if (std::abs(x) > 0.021) {
      EXPECT_EQ(r.crossings, 0u) << x;
      ++outside;
    }
  }
  EXPECT_GT(inside, 100u);
  EXPECT_GT(outside, 10u);
}

TEST(Wire, a_frame_survives_the_round_trip_in_eighths_of_a_pixel) {
  Fixture f;
  FrameOptions o;
  o.color = ColorMode::normal;
  FrameRenderer renderer(f.sphere, f.scene.display, o);
  VectorFrame v;
  Pose T = Pose::Identity();
  renderer.render_vector(T, v);
  ASSERT_GT(v.points.size(), 10u);
  WireHeader h;
  h.sequence = 42;
  h.lit = true;
  h.pose_host_ms = 1234.5;
  h.ready_host_ms = 1236.25;
  std::vector<std::uint8_t> bytes;
  encode_frame(h, v, bytes);
  EXPECT_EQ(bytes.size(), 52 + 4 * v.lines.size() + 7 * v.points.size());
  const DecodedFrame d = decode_frame(bytes.data(), bytes.size());
  EXPECT_EQ(d.header.sequence, 42u);
  EXPECT_TRUE(d.header.lit);
  EXPECT_TRUE(d.per_point_colour);
  EXPECT_EQ(d.header.ready_host_ms, 1236.25);
  ASSERT_EQ(d.frame.points.size(), v.points.size());
  for (std::size_t i = 0; i < v.points.size(); ++i) {
    EXPECT_NEAR(d.frame.points[i].x(), v.points[i].x(), 1 / 16.0 + 1e-6);
    EXPECT_NEAR(d.frame.rgb[i][0], srgb_byte(v.rgb[i][0]) / 255.f, 1e-6);
  }
  EXPECT_EQ(d.frame.lines.size(), v.lines.size());
  EXPECT_EQ(d.frame.lines[0].closed, v.lines[0].closed);
  // A dark frame is its header alone; a solid colour costs no bytes per point.
  h.lit = false;
  encode_frame(h, v, bytes);
  EXPECT_EQ(bytes.size(), 52u);
  FrameRenderer solid(f.sphere, f.scene.display);
  solid.render_vector(T, v);
  h.lit = true;
  encode_frame(h, v, bytes);
  EXPECT_EQ(bytes.size(), 52 + 4 * v.lines.size() + 4 * v.points.size());
}

TEST(Wire, malformed_messages_are_refused) {
  std::vector<std::uint8_t> bytes;
  VectorFrame v;
  v.width = 100;
  v.height = 100;
  v.points = {{1, 1}, {50, 50}};
  v.rgb = {{1, 1, 1}, {1, 1, 1}};
  v.lines = {{0, 2, false}};
  encode_frame(WireHeader{1, true, 0, 0}, v, bytes);
  EXPECT_NO_THROW(decode_frame(bytes.data(), bytes.size()));
  EXPECT_THROW(decode_frame(bytes.data(), bytes.size() - 1), InputError);
  EXPECT_THROW(decode_frame(bytes.data(), 20), InputError);
  bytes[0] ^= 1;
  EXPECT_THROW(decode_frame(bytes.data(), bytes.size()), InputError);
  v.width = 5000;
  EXPECT_THROW(encode_frame(WireHeader{}, v, bytes), InputError);
}

TEST(FrameLog, written_and_read_back_and_bad_lines_named) {
  Fixture f;
  LiveLoop loop(f.scene);
  ScheduledStream stream(
      plan_speed_source(loop.path(), 0.06, loop.lit_start(), loop.lit_end(), 500));
  SimulatedDisplay display(60, std::chrono::milliseconds(2));
  loop.run(stream, display, LiveOptions{});
  const auto dir = std::filesystem::temp_directory_path() / "lightpaint-framelog-test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "frames.csv").string();
  write_frame_log(path, loop.records());
  const std::vector<FrameRecord> back = read_frame_log(path);
  ASSERT_EQ(back.size(), loop.records().size());
  for (std::size_t i = 0; i < back.size(); i += 97) {
    const FrameRecord& a = loop.records()[i];
    EXPECT_EQ(back[i].sequence, a.sequence);
    EXPECT_EQ(back[i].state, a.state);
    EXPECT_NEAR(back[i].s_predicted_m, a.s_predicted_m, 1e-7);
    EXPECT_NEAR((back[i].T_predicted.translation() - a.T_predicted.translation()).norm(), 0, 1e-6);
    EXPECT_EQ(std::isnan(back[i].presented_host_s), std::isnan(a.presented_host_s));
  }
  std::ofstream(dir / "bad.csv") << "sequence,pose_t_s\n1,2,3\n";
  try {
    read_frame_log((dir / "bad.csv").string());
    FAIL() << "a bad frame log was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_frame_log((dir / "missing.csv").string()), InputError);
}

TEST(Shoot, the_run_up_lasts_as_long_as_the_programs_servo_steps_before_the_light) {
  const std::string step = "  servoj([0,0,0,0,0,0], t=0.0020, lookahead_time=0.1, gain=300)\n";
  std::string script =
      "def s():\n  write_output_integer_register(24, 0)\n  movej([0,0,0,0,0,0])\n"
      "  write_output_integer_register(24, 1)\n";
  for (int i = 0; i < 250; ++i) script += step;
  script += "  write_output_integer_register(24, 2)\n" + step + step + "end\n";
  ASSERT_TRUE(run_up_seconds(script));
  EXPECT_NEAR(*run_up_seconds(script), 0.5, 1e-9);
  // No markers (movep, a dry run): unknown.
  EXPECT_FALSE(run_up_seconds("def s():\n  movep(p[0,0,0,0,0,0])\nend\n"));
  EXPECT_FALSE(
      run_up_seconds("def s():\n  write_output_integer_register(24, 3)\n" + step + "end\n"));
  // The header that every program of lightpaint's has (spline, stream: no servoj lines).
  EXPECT_NEAR(*run_up_seconds("def s():\n  # lightpaint timing: run_up_s=1.250000 lit_s=20\n"
                              "  lp_s = lp_seg(lp_s, 1.25, [0,0,0,0,0,0], [0,0,0,0,0,0], "
                              "[0,0,0,0,0,0])\nend\n"),
              1.25, 1e-12);
}

}  // namespace
}  // namespace lightpaint
