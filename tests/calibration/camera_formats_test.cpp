#include "lightpaint/calibration/camera_formats.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <random>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  std::random_device rd;
  const fs::path d = fs::temp_directory_path() / ("lightpaint-camfmt-" + std::to_string(rd()));
  fs::create_directories(d);
  return d;
}

CameraModel distorted_camera() {
  CameraModel c = ideal_camera(1920, 1080, 1400);
  c.K(0, 0) = 1401.25;
  c.K(1, 1) = 1399.5;
  c.K(0, 2) = 961.3;
  c.K(1, 2) = 537.9;
  c.dist = {-0.11, 0.052, 0.0012, -0.0007, -0.013};
  return c;
}

void expect_same(const CameraModel& a, const CameraModel& b, const std::string& what) {
  EXPECT_EQ(a.width, b.width) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_LT((a.K - b.K).norm(), 1e-9) << what;
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(a.dist[i], b.dist[i], 1e-12) << what << " " << i;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

TEST(CameraFormats, each_format_round_trips) {
  const fs::path dir = temp_dir();
  const CameraModel c = distorted_camera();
  for (const char* name :
       {"camera.json", "camera.yml", "camera.yaml", "camera.xml", "left_camera_info.yaml"}) {
    const fs::path p = dir / name;
    write(p, camera_file_text(c, camera_format_for(p), p, "left"));
    expect_same(read_camera_any(p), c, name);
  }
  EXPECT_EQ(camera_format_for("a/camera_info.yaml"), CameraFileFormat::ros);
  EXPECT_EQ(camera_format_for("a/b.XML"), CameraFileFormat::opencv);
  EXPECT_THROW(camera_format_for("camera.txt"), InputError);
}

TEST(CameraFormats, opencvs_own_reader_reads_ours_and_we_read_opencvs) {
  const fs::path dir = temp_dir();
  const CameraModel c = distorted_camera();
  for (const char* name : {"ours.yml", "ours.xml"}) {
    const fs::path p = dir / name;
    write(p, camera_file_text(c, CameraFileFormat::opencv, p, "camera"));
    cv::FileStorage fs(p.string(), cv::FileStorage::READ);
    ASSERT_TRUE(fs.isOpened()) << name;
    cv::Mat K, D;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    EXPECT_EQ(static_cast<int>(fs["image_width"]), 1920);
    EXPECT_EQ(static_cast<int>(fs["image_height"]), 1080);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(K.at<double>(r, k), c.K(r, k)) << name;
    for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(D.at<double>(i), c.dist[i]) << name;
  }
  // As OpenCV's calibration sample writes it (its other keys beside), with four coefficients,
  // and with eight whose rational terms are zero.
  for (const int n : {4, 5, 8}) {
    const fs::path p = dir / ("sample" + std::to_string(n) + ".xml");
    cv::FileStorage fs(p.string(), cv::FileStorage::WRITE);
    cv::Mat K =
        (cv::Mat_<double>(3, 3) << c.K(0, 0), 0, c.K(0, 2), 0, c.K(1, 1), c.K(1, 2), 0, 0, 1);
    cv::Mat D = cv::Mat::zeros(n, 1, CV_64F);
    for (int i = 0; i < std::min(n, 5); ++i) D.at<double>(i) = c.dist[i];
    fs << "calibration_time"
       << "Wed Dec 23 2026"
       << "nr_of_frames" << 20 << "image_width" << 1920 << "image_height" << 1080 << "board_width"
       << 9 << "board_height" << 6 << "square_size" << 25.0 << "flags" << 0 << "camera_matrix" << K
       << "distortion_coefficients" << D << "avg_reprojection_error" << 0.21;
    fs.release();
    CameraModel want = c;
    if (n == 4) want.dist[4] = 0;
    expect_same(read_camera_any(p), want, p.string());
  }
}

TEST(CameraFormats, a_ros_camera_info_as_ros_writes_it) {
  const fs::path dir = temp_dir();
  write(dir / "camera_info.yaml",
        "image_width: 640\nimage_height: 480\ncamera_name: narrow_stereo\ncamera_matrix:\n"
        "  rows: 3\n  cols: 3\n  data: [430.2, 0, 306.5, 0, 430.9, 240.1, 0, 0, 1]\n"
        "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
        "  data: [-0.34, 0.12, 0.001, -0.0005, 0]\nrectification_matrix:\n  rows: 3\n  cols: 3\n"
        "  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\nprojection_matrix:\n  rows: 3\n  cols: 4\n"
        "  data: [430.2, 0, 306.5, 0, 0, 430.9, 240.1, 0, 0, 0, 1, 0]\n");
  const CameraModel c = read_camera_any(dir / "camera_info.yaml");
  EXPECT_EQ(c.width, 640);
  EXPECT_DOUBLE_EQ(c.K(0, 0), 430.2);
  EXPECT_DOUBLE_EQ(c.K(1, 2), 240.1);
  EXPECT_DOUBLE_EQ(c.dist[0], -0.34);
  EXPECT_DOUBLE_EQ(c.dist[3], -0.0005);
}

TEST(CameraFormatsInput, each_malformed_file_is_a_clear_error) {
  const fs::path dir = temp_dir();
  const std::string ros_head =
      "image_width: 640\nimage_height: 480\ncamera_matrix:\n  rows: 3\n"
      "  cols: 3\n  data: [430, 0, 320, 0, 430, 240, 0, 0, 1]\n";
  struct Case {
    std::string name, text, says;
  };
  const Case cases[] = {
      {"rational_camera_info.yaml",
       ros_head + "distortion_model: rational_polynomial\ndistortion_coefficients:\n  rows: 1\n"
                  "  cols: 8\n  data: [0.1, 0, 0, 0, 0, 0.2, 0, 0]\n",
       "rational_polynomial"},
      {"short_camera_info.yaml",
       ros_head + "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
                  "  data: [0.1, 0]\n",
       "rows x cols"},
      {"nodist_camera_info.yaml", ros_head, "distortion_coefficients"},
      {"nosize.yml",
       "%YAML:1.0\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
       "   data: [ 1., 0., 1., 0., 1., 1., 0., 0., 1. ]\n",
       "image_width"},
      {"notk.xml",
       "<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>640</image_width>\n"
       "<image_height>480</image_height>\n</opencv_storage>\n",
       "camera_matrix"},
      {"broken.yml", "%YAML:1.0\nimage_width: [1, 2\n", "YAML or XML"},
      {"empty.yml", "  \n", "empty"},
  };
  for (const Case& c : cases) {
    write(dir / c.name, c.text);
    try {
      read_camera_any(dir / c.name);
      ADD_FAILURE() << c.name << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos)
          << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_camera_any(dir / "missing.yml"), InputError);
}

}  // namespace
}  // namespace lightpaint
