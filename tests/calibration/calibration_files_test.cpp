#include "lightpaint/calibration/calibration_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/image_io.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path temp_dir() {
  std::random_device rd;
  const fs::path d = fs::temp_directory_path() / ("lightpaint-calfiles-" + std::to_string(rd()));
  fs::create_directories(d);
  return d;
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}

json good_samples() {
  json corners = json::array();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) corners.push_back({100.0 + 20 * c, 100.0 + 20 * r});
  return {{"setup", "display-on-robot"},
          {"board", {{"cols", 9}, {"rows", 6}, {"square_mm", 25.0}}},
          {"samples",
           {{{"robot_pose", {0.5, 0.1, 0.3, 0.0, 3.14, 0.0}}, {"corners", corners}},
            {{"robot_pose", {0.5, 0.1, 0.3, 0.0, 3.0, 0.1}}, {"image", "img02.png"}}}}};
}

std::string error_reading(const json& j) {
  const fs::path d = temp_dir();
  try {
    read_samples(write(d, "samples.json", j.dump()));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SamplesFile, reads_the_documented_format) {
  const fs::path d = temp_dir();
  const SamplesFile f = read_samples(write(d, "samples.json", good_samples().dump()));
  EXPECT_EQ(f.setup, Setup::display_on_robot);
  EXPECT_EQ(f.board.cols, 9);
  EXPECT_DOUBLE_EQ(f.board.square_m, 0.025);
  ASSERT_EQ(f.samples.size(), 2u);
  ASSERT_TRUE(f.samples[0].corners);
  EXPECT_EQ(f.samples[0].corners->size(), 54u);
  EXPECT_DOUBLE_EQ((*f.samples[0].corners)[10].x(), 120.0);  // row 1, column 1
  ASSERT_TRUE(f.samples[1].image);
  EXPECT_EQ(*f.samples[1].image, d / "img02.png");  // relative to the file's folder
  // And back: what samples_to_json writes reads the same.
  const SamplesFile g = read_samples(write(d, "again.json", samples_to_json(f, d)));
  EXPECT_EQ(*g.samples[1].image, d / "img02.png");
  EXPECT_EQ(g.samples[0].robot_pose, f.samples[0].robot_pose);
}

TEST(SamplesFile, board_placement_on_the_display_is_read) {
  json j = good_samples();
  j["board"]["origin_display_mm"] = {-87.4, -54.6};
  const fs::path d = temp_dir();
  const SamplesFile f = read_samples(write(d, "s.json", j.dump()));
  ASSERT_TRUE(f.board.origin_display_m);
  EXPECT_NEAR(f.board.origin_display_m->x(), -0.0874, 1e-12);
}

TEST(SamplesFileInput, not_json) {
  const fs::path d = temp_dir();
  EXPECT_THROW(read_samples(write(d, "s.json", "{\"board\": ")), InputError);
}

TEST(SamplesFileInput, missing_file) {
  EXPECT_THROW(read_samples("/nonexistent/samples.json"), InputError);
}

TEST(SamplesFileInput, missing_board) {
  json j = good_samples();
  j.erase("board");
  EXPECT_NE(error_reading(j).find("missing \"board\""), std::string::npos);
}

TEST(SamplesFileInput, square_size_in_metres) {
  json j = good_samples();
  j["board"]["square_mm"] = 0.025;
  EXPECT_NE(error_reading(j).find("looks like metres"), std::string::npos);
}

TEST(SamplesFileInput, robot_pose_in_millimetres) {
  json j = good_samples();
  j["samples"][0]["robot_pose"] = {500, 100, 300, 0, 3.14, 0};
  EXPECT_NE(error_reading(j).find("looks like millimetres"), std::string::npos);
}

// The unit is in the key: millimetres as the pendant shows them, metres as the controller reports
// them (and the old key, robot_pose, as metres); the same pose either way.
TEST(SamplesFile, robot_pose_in_millimetres_or_metres_by_its_key) {
  const fs::path d = temp_dir();
  json j = good_samples();
  j["samples"][0].erase("robot_pose");
  j["samples"][0]["robot_pose_mm"] = {500, 100, 300, 0, 3.14, 0};
  j["samples"][1].erase("robot_pose");
  j["samples"][1]["robot_pose_m"] = {0.5, 0.1, 0.3, 0, 3.0, 0.1};
  const SamplesFile f = read_samples(write(d, "samples.json", j.dump()));
  const URPose want{0.5, 0.1, 0.3, 0, 3.14, 0};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(f.samples[0].robot_pose[k], want[k], 1e-12);
  EXPECT_DOUBLE_EQ(f.samples[1].robot_pose[2], 0.3);
  // Written back with the unit in the key.
  const json back = json::parse(samples_to_json(f, d));
  EXPECT_TRUE(back["samples"][0].contains("robot_pose_m"));
  EXPECT_FALSE(back["samples"][0].contains("robot_pose"));
}

TEST(SamplesFileInput, robot_pose_unit_contradicting_its_key_or_given_twice) {
  json j = good_samples();
  j["samples"][0].erase("robot_pose");
  j["samples"][0]["robot_pose_mm"] = {0.5, 0.1, 0.3, 0, 3.14, 0};
  EXPECT_NE(error_reading(j).find("looks like metres"), std::string::npos);
  j["samples"][0]["robot_pose_m"] = {0.5, 0.1, 0.3, 0, 3.14, 0};
  EXPECT_NE(error_reading(j).find("not both"), std::string::npos);
  j["samples"][0].erase("robot_pose_mm");
  j["samples"][0].erase("robot_pose_m");
  EXPECT_NE(error_reading(j).find("robot_pose_mm"), std::string::npos);  // none: say how
}

TEST(SamplesFileInput, robot_rotation_in_degrees) {
  json j = good_samples();
  j["samples"][0]["robot_pose"] = {0.5, 0.1, 0.3, 0, 180, 0};
  EXPECT_NE(error_reading(j).find("looks like degrees"), std::string::npos);
}

TEST(SamplesFileInput, robot_pose_with_five_numbers) {
  json j = good_samples();
  j["samples"][0]["robot_pose"] = {0.5, 0.1, 0.3, 0, 3.14};
  EXPECT_NE(error_reading(j).find("samples[0].robot_pose"), std::string::npos);
}

TEST(SamplesFileInput, wrong_corner_count) {
  json j = good_samples();
  j["samples"][0]["corners"].erase(0);
  EXPECT_NE(error_reading(j).find("54 (9 x 6) corners"), std::string::npos);
}

TEST(SamplesFileInput, neither_image_nor_corners) {
  json j = good_samples();
  j["samples"][0].erase("corners");
  EXPECT_NE(error_reading(j).find("neither"), std::string::npos);
}

TEST(SamplesFileInput, unknown_setup) {
  json j = good_samples();
  j["setup"] = "display-on-camera";
  EXPECT_NE(error_reading(j).find("unknown setup"), std::string::npos);
}

json good_camera() {
  return {{"image_size", {640, 480}},
          {"K", {500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0}},
          {"dist", {0.0, 0.0, 0.0, 0.0, 0.0}}};
}

TEST(CameraFile, reads_the_documented_format_and_round_trips) {
  const fs::path d = temp_dir();
  const CameraModel c = read_camera_file(write(d, "camera.json", good_camera().dump()));
  EXPECT_EQ(c.width, 640);
  EXPECT_DOUBLE_EQ(c.K(0, 2), 320);
  const CameraModel again = read_camera_file(write(d, "again.json", camera_model_to_json(c)));
  EXPECT_EQ(again.K, c.K);
}

TEST(CameraFileInput, bad_intrinsic_matrix) {
  const fs::path d = temp_dir();
  json j = good_camera();
  j["K"][8] = 0.0;
  EXPECT_THROW(read_camera_file(write(d, "c.json", j.dump())), InputError);
  j = good_camera();
  j["K"] = {500.0, 0.0, 320.0};
  EXPECT_THROW(read_camera_file(write(d, "c.json", j.dump())), InputError);
}

TEST(CameraFileInput, camera_that_does_not_match_the_image_size) {
  const fs::path d = temp_dir();
  Image img;
  img.width = 320;
  img.height = 240;
  img.rgba.assign(320 * 240 * 4, 200);
  write_image(d / "img02.png", img);
  const SamplesFile f = read_samples(write(d, "samples.json", good_samples().dump()));
  const CameraModel c = read_camera_file(write(d, "camera.json", good_camera().dump()));
  try {
    load_hand_eye_samples(f, c, "samples.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320 x 240 px but the camera file is for 640 x 480"),
              std::string::npos)
        << e.what();
  }
}

TEST(HandEyeFile, has_the_documented_keys) {
  StudioOptions o;
  o.poses = 8;
  o.display = display_preset("ipad-pro-12.9");
  const StudioScene s = make_studio_scene(o);
  const HandEyeResult r = calibrate_hand_eye(s.setup, s.board, s.camera, s.samples());
  const json j = json::parse(hand_eye_to_json(r, s.board));
  for (const char* key : {"T_ee_display", "T_base_camera", "rms_px", "rotation_std_deg",
                          "translation_std_mm", "samples_used", "rejected", "warnings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["T_ee_display"].size(), 16u);
  EXPECT_EQ(j["frame"], "display");
  EXPECT_EQ(j["samples_used"], 8);
  EXPECT_TRUE(j["rotation_std_deg"]["T_ee_display"].is_number());
  // The transform reads back as a rigid transform.
  const auto m = j["T_ee_display"].get<std::vector<double>>();
  const Pose T = pose_from_row_major(m, "T_ee_display");
  EXPECT_LT((T.matrix() - r.T_ee_mounted.matrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace lightpaint

namespace lightpaint {
namespace {

TEST(RosTransform, quaternion_and_urdf_rpy_give_back_the_transform) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  for (int i = 0; i < 200; ++i) {
    Pose T = Pose::Identity();
    T.linear() = rotation_from_vector(Vec3d(u(rng), u(rng), u(rng)) * 0.55);
    T.translation() = Vec3d(u(rng), u(rng), u(rng));
    const RosTransform r = ros_transform(T);
    EXPECT_GE(r.quaternion_xyzw[3], 0);
    const Eigen::Quaterniond q(r.quaternion_xyzw[3], r.quaternion_xyzw[0], r.quaternion_xyzw[1],
                               r.quaternion_xyzw[2]);
    EXPECT_NEAR(q.norm(), 1, 1e-12);
    EXPECT_LT((q.toRotationMatrix() - T.linear()).norm(), 1e-9);
    // URDF: fixed axes x, then y, then z.
    const Mat3d R = (Eigen::AngleAxisd(r.rpy.z(), Vec3d::UnitZ()) *
                     Eigen::AngleAxisd(r.rpy.y(), Vec3d::UnitY()) *
                     Eigen::AngleAxisd(r.rpy.x(), Vec3d::UnitX()))
                        .toRotationMatrix();
    EXPECT_LT((R - T.linear()).norm(), 1e-9);
    EXPECT_LT((r.translation_m - T.translation()).norm(), 1e-15);
  }
  // A turn of 90 degrees about z, 1 m along x: the numbers a ROS user would type.
  Pose T = Pose::Identity();
  T.linear() = rotation_from_vector(Vec3d(0, 0, 1.5707963267948966));
  T.translation() = Vec3d(1, 0, 0);
  EXPECT_EQ(static_transform_publisher(T, "base", "camera_optical_frame"),
            "ros2 run tf2_ros static_transform_publisher --x 1.000000 --y 0.000000 --z 0.000000 "
            "--qx 0.000000000 --qy 0.000000000 --qz 0.707106781 --qw 0.707106781 --frame-id base "
            "--child-frame-id camera_optical_frame");
  const std::string joint = urdf_joint(T, "tool0", "display");
  EXPECT_NE(joint.find("<parent link=\"tool0\"/>"), std::string::npos) << joint;
  EXPECT_NE(joint.find("xyz=\"1.000000 0.000000 0.000000\""), std::string::npos) << joint;
  EXPECT_NE(joint.find(" 1.570796327\"/>"), std::string::npos) << joint;  // the yaw
}

}  // namespace
}  // namespace lightpaint
