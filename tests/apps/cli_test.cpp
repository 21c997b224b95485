// The lightpaint program as a user runs it: exit codes, JSON keys, messages, output files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "cli_util.hpp"
#include "lightpaint/planning/plan_file.hpp"

namespace {

const std::string kDragon = std::string(LIGHTPAINT_TEST_DATA) + "/ChineseDragon-10kv.off";
const std::string kTriceratops = std::string(LIGHTPAINT_TEST_DATA) + "/triceratops.off";

TEST(CliInfo, json_has_the_documented_keys_and_counts) {
  const Result r = run("info " + kDragon + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 10000);
  EXPECT_EQ(j["triangles"], 19994);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["closed"], false);  // the dragon has two tiny holes
  EXPECT_EQ(j["boundary_edges"], 6);
  for (const char* key : {"bbox_min", "bbox_max", "non_manifold_edges", "degenerate_triangles",
                          "has_uv", "has_texture", "has_vertex_colors", "has_colors",
                          "texture_sizes", "materials", "textures", "mean_surface_color"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(CliInfo, missing_model_exits_2_with_a_message) {
  const Result r = run("info /nonexistent.obj");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
}

TEST(CliInfo, a_file_name_that_is_not_utf8_is_reported_not_crashed_on) {
  const fs::path dir = temp_dir("info-latin1");
  const fs::path model = dir / "dino\xe9.off";  // Latin-1, not UTF-8
  fs::copy_file(kTriceratops, model);
  const Result r = run("info '" + model.string() + "' --json");
  EXPECT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // valid JSON: the byte replaced
  EXPECT_GT(j["triangles"].get<int>(), 0);
  // A plan cannot record such a path (JSON is UTF-8): refused, with what to do.
  const Result p = run("plan '" + model.string() + "' --out " + (dir / "plan.json").string());
  EXPECT_EQ(p.code, 2) << p.err;
  EXPECT_NE(p.err.find("rename the file"), std::string::npos) << p.err;
  EXPECT_FALSE(fs::exists(dir / "plan.json"));
}

TEST(Cli, version_and_no_subcommand) {
  Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("lightpaint 0.", 0), 0u) << r.out;
  r = run("");
  EXPECT_EQ(r.code, 2);
}

TEST(CliSlice, json_contour_of_the_dragon) {
  const Result r = run("slice " + kDragon + " --normal 0,0,1 --offset -980 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GT(j["polylines"].size(), 0u);
  double length = 0;
  for (const auto& p : j["polylines"]) {
    EXPECT_TRUE(p["closed"].get<bool>());
    for (const auto& q : p["points"]) EXPECT_NEAR(q[2].get<double>(), -980.0, 1e-9);
    length += p["length"].get<double>();
  }
  EXPECT_NEAR(length, j["length"].get<double>(), 1e-9 * length);
  EXPECT_GT(j["segments"].get<int>(), 0);
  EXPECT_GE(j["triangles_crossed"].get<int>(), j["segments"].get<int>());
}

TEST(CliSlice, all_methods_report_the_same_length) {
  double first = -1;
  for (const char* m : {"traversal", "octree", "bvh"}) {
    const Result r =
        run("slice " + kTriceratops + " --normal 1,2,3 --offset 0.1 --json --method " + m);
    ASSERT_EQ(r.code, 0) << r.err;
    const double len = nlohmann::json::parse(r.out)["length"].get<double>();
    if (first < 0) first = len;
    EXPECT_EQ(len, first) << m;
  }
}

TEST(CliSlice, writes_svg) {
  const fs::path svg = temp_dir("svg") / "cut.svg";
  const Result r = run("slice " + kDragon + " --normal 0,1,0 --offset 0 --svg " + svg.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string s = slurp(svg);
  EXPECT_NE(s.find("<svg"), std::string::npos);
  EXPECT_NE(s.find("<polygon"), std::string::npos);
}

// A unit quad whose UVs equal (x, y), textured by a 2x1 PPM: left red, right blue.
fs::path textured_quad() {
  const fs::path dir = temp_dir("textured");
  std::ofstream(dir / "tex.ppm", std::ios::binary) << "P6\n2 1\n255\n"
                                                   << std::string("\xff\x00\x00\x00\x00\xff", 6);
  std::ofstream(dir / "quad.mtl") << "newmtl paint\nmap_Kd tex.ppm\n";
  std::ofstream(dir / "quad.obj") << "mtllib quad.mtl\nusemtl paint\n"
                                     "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
  return dir / "quad.obj";
}

TEST(CliSlice, colors_of_a_textured_model_come_from_its_texture) {
  const Result r =
      run("slice " + textured_quad().string() + " --normal 1,0,0 --offset 0.25 --json --colors");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["polylines"].size(), 1u);
  const auto& p = j["polylines"][0];
  EXPECT_FALSE(p["closed"].get<bool>());
  ASSERT_GE(p["segment_colors"].size(), 1u);
  for (const auto& c : p["segment_colors"]) {  // u = 0.25: the red texel's centre
    EXPECT_NEAR(c[0].get<double>(), 1.0, 1e-3);
    EXPECT_NEAR(c[2].get<double>(), 0.0, 1e-3);
  }
  for (const auto& uv : p["segment_uvs"]) EXPECT_NEAR(uv[0][0].get<double>(), 0.25, 1e-6);
}

TEST(CliSlice, colors_of_vertex_and_material_colours_are_printed_as_srgb) {
  // A PLY quad painted sRGB (200, 100, 50) at every vertex, and an OBJ quad of Kd (linear)
  // 0.5 0.5 0.5 beside a texture-less material: each segment's colour is the file's colour.
  const fs::path dir = temp_dir("colours");
  std::ofstream(dir / "v.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                  "property float y\nproperty float z\nproperty uchar red\n"
                                  "property uchar green\nproperty uchar blue\nelement face 1\n"
                                  "property list uchar int vertex_indices\nend_header\n"
                                  "0 0 0 200 100 50\n1 0 0 200 100 50\n1 1 0 200 100 50\n"
                                  "0 1 0 200 100 50\n4 0 1 2 3\n";
  std::ofstream(dir / "m.mtl") << "newmtl grey\nKd 0.5 0.5 0.5\n";
  std::ofstream(dir / "m.obj") << "mtllib m.mtl\nusemtl grey\nv 0 0 0\nv 1 0 0\nv 1 1 0\n"
                                  "v 0 1 0\nf 1 2 3 4\n";
  struct Case {
    std::string file;
    double r, g, b;
  };
  const double grey = 0.7353569;  // linear 0.5 as sRGB
  for (const Case& c :
       {Case{"v.ply", 200 / 255.0, 100 / 255.0, 50 / 255.0}, Case{"m.obj", grey, grey, grey}}) {
    const Result r =
        run("slice " + (dir / c.file).string() + " --normal 1,0,0 --offset 0.5 --json --colors");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["polylines"].size(), 1u) << c.file;
    for (const auto& col : j["polylines"][0]["segment_colors"]) {
      EXPECT_NEAR(col[0].get<double>(), c.r, 2e-3) << c.file;
      EXPECT_NEAR(col[1].get<double>(), c.g, 2e-3) << c.file;
      EXPECT_NEAR(col[2].get<double>(), c.b, 2e-3) << c.file;
    }
  }
  // info names the material, its colour and the mean surface colour.
  const Result info = run("info " + (dir / "m.obj").string());
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("grey: colour 188,188,188, 2 triangles"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("mean surface colour 188,188,188"), std::string::npos) << info.out;
}

TEST(CliSlice, colors_without_a_texture_exits_2) {
  const Result r = run("slice " + kDragon + " --json --colors");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("has no colours"), std::string::npos) << r.err;
}

TEST(CliSlice, bad_normal_exits_2) {
  const Result r = run("slice " + kDragon + " --normal 0,0 --offset 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--normal"), std::string::npos) << r.err;
}

TEST(CliSlice, zero_normal_exits_2) {
  const Result r = run("slice " + kDragon + " --normal 0,0,0 --offset 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("zero"), std::string::npos) << r.err;
}

TEST(CliSlice, unknown_method_exits_2) {
  const Result r = run("slice " + kDragon + " --method quick");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("auto, bvh, octree or traversal"), std::string::npos) << r.err;
}

TEST(CliSlice, octree_level_without_octree_exits_2) {
  EXPECT_EQ(run("slice " + kDragon + " --octree-level 2").code, 2);
}

TEST(CliSlice, svg_into_missing_folder_exits_2_and_writes_nothing) {
  const Result r = run("slice " + kDragon + " --svg /nonexistent-dir/cut.svg");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists("/nonexistent-dir"));
}

TEST(Cli, unknown_flag_exits_2) {
  EXPECT_EQ(run("info " + kDragon + " --bogus").code, 2);
}

TEST(Cli, no_subcommand_exits_2) {
  EXPECT_EQ(run("").code, 2);
}

TEST(Cli, help_exits_0) {
  EXPECT_EQ(run("slice --help").code, 0);
}

TEST(CliSliceBench, json_reports_every_method) {
  const Result r = run("slice-bench " + kTriceratops + " --planes 10 --repeat 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], 5660);
  for (const char* m : {"traversal", "octree", "bvh"}) {
    ASSERT_TRUE(j["methods"].contains(m)) << m;
    EXPECT_GT(j["methods"][m]["memory_mb"].get<double>(), 0.0) << m;
    for (const char* k : {"build_ms", "mean_ms", "median_ms"}) {
      EXPECT_GE(j["methods"][m][k].get<double>(), 0.0) << m << " " << k;
    }
  }
  EXPECT_EQ(j["methods"]["octree"]["level"], 4);
  EXPECT_NEAR(j["frame_budget_ms"].get<double>(), 1000.0 / 60, 1e-9);
  EXPECT_TRUE(j["methods"]["bvh"]["realtime"].get<bool>());  // 5.6k triangles: microseconds
  EXPECT_LT(j["max_relative_length_difference"].get<double>(), 1e-12);
}

TEST(CliSliceBench, planes_file_and_sweep) {
  const fs::path planes = temp_dir("planes") / "planes.txt";
  std::ofstream(planes) << "# nx ny nz d\n0 0 1 -980\n0 1 0 0\n";
  Result r = run("slice-bench " + kDragon + " --planes-file " + planes.string() +
                 " --repeat 1 --methods bvh --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["planes"], 2);
  r = run("slice-bench " + kTriceratops + " --sweep --repeat 1 --methods bvh,traversal --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["plane_source"], "sweep");
  EXPECT_GT(nlohmann::json::parse(r.out)["planes"].get<int>(), 100);
}

TEST(CliSliceBench, bad_fps_exits_2) {
  EXPECT_EQ(run("slice-bench " + kTriceratops + " --fps 0").code, 2);
}

TEST(CliSliceBench, bad_planes_file_line_exits_2_naming_the_line) {
  const fs::path planes = temp_dir("badplanes") / "planes.txt";
  std::ofstream(planes) << "0 0 1 0\n0 0 one 0\n";
  const Result r = run("slice-bench " + kDragon + " --planes-file " + planes.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("planes.txt:2"), std::string::npos) << r.err;
}

TEST(CliSliceBench, octree_study_reports_each_level) {
  const Result r = run("slice-bench " + kTriceratops +
                       " --planes 5 --repeat 1 --methods octree "
                       "--octree-study --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto levels = nlohmann::json::parse(r.out)["methods"]["octree"]["levels"];
  EXPECT_EQ(levels.size(), 8u);
}

TEST(CliDemo, writes_the_contour_stack_and_report) {
  const fs::path out = temp_dir("demo");
  const Result r = run("demo --planes 40 --image-size 480x270 --out " + out.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::file_size(out / "contour_stack.png") > 1000);
  const auto j = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(j["planes"], 40);
  EXPECT_GT(j["closed_loops"].get<int>(), 40);
  // The demo plans the sweep and slices at its stations.
  EXPECT_EQ(j["plan"]["coverage"], 1.0);
  EXPECT_EQ(j["plan"]["sweep_valid"], true);
  EXPECT_LE(j["plan"]["gamma"].get<double>(), 1.0);
  EXPECT_TRUE(fs::file_size(out / "plan.png") > 1000);
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "plan.json"))["format"], "lightpaint-plan");
  // Display frames, and the simulated photo in both modes beside the reference render.
  EXPECT_GT(j["frames"]["count"].get<int>(), 500);
  for (const char* f : {"frame_25.png", "frame_50.png", "frame_75.png", "photo.png",
                        "photo_contour.png", "reference.png", "compare.png"})
    EXPECT_GT(fs::file_size(out / f), 1000u) << f;
  EXPECT_LE(j["preview"]["p95_error_mm"].get<double>(), 0.2);
  EXPECT_EQ(j["preview"]["coverage"].get<double>(), 1.0);
  EXPECT_LT(j["preview_contour"]["coverage"].get<double>(), 1.0);
  // The outline from three-quarter depends on how far the planned path turns the display from
  // the camera (issue 17), so it is checked on the demo's plan itself.
  EXPECT_GT(j["preview"]["silhouette_iou"].get<double>(), 0.95);
}

}  // namespace

namespace {

TEST(CliPlan, json_has_the_documented_keys_and_the_plan_file_is_written) {
  const fs::path dir = temp_dir("plan");
  const fs::path out = dir / "plan.json", image = dir / "plan.png";
  const Result r = run("plan " + kTriceratops + " --speed 30 --out " + out.string() + " --image " +
                       image.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"gamma", "display_area_curved_mm2", "display_area_linear_mm2",
                          "path_length_mm", "stations", "coverage", "sweep_valid", "fits_display",
                          "skeleton_points", "backbone_branches", "seconds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["coverage"], 1.0);
  EXPECT_EQ(j["sweep_valid"], true);
  EXPECT_LE(j["gamma"].get<double>(), 1.0);
  const auto plan = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(plan["format"], "lightpaint-plan");
  EXPECT_EQ(plan["stations"].size(), j["stations"].get<std::size_t>());
  EXPECT_EQ(plan["stations"][0]["T_model_display"].size(), 16u);
  EXPECT_EQ(plan["display"]["width_px"], 2732);
  EXPECT_GT(fs::file_size(image), 1000u);
  fs::remove_all(dir);
}

TEST(CliPlan, up_turns_a_y_up_model_upright_in_the_robot_frame) {
  const fs::path dir = temp_dir("planup");
  const fs::path out = dir / "plan.json";
  const Result r =
      run("plan " + kTriceratops + " --speed 30 --no-optimize --up y --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto T = nlohmann::json::parse(slurp(out))["model"]["T_base_model"];
  ASSERT_EQ(T.size(), 16u);
  // Row-major: the model's +y (the second column of the rotation) is the base's +z.
  EXPECT_NEAR(T[1].get<double>(), 0, 1e-12);
  EXPECT_NEAR(T[5].get<double>(), 0, 1e-12);
  EXPECT_NEAR(T[9].get<double>(), 1, 1e-12);
  fs::remove_all(dir);
}

TEST(CliPlan, bad_input_exits_with_status_2_and_writes_nothing) {
  const fs::path dir = temp_dir("planbad");
  const fs::path out = dir / "plan.json";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"plan /no/such/model.off --out " + out.string(), "no/such"},
      {"plan " + kTriceratops + " --display ipad --out " + out.string(), "unknown display"},
      {"plan " + kTriceratops + " --size -5 --out " + out.string(), "size"},
      {"plan " + kTriceratops + " --covariance mean --out " + out.string(), "covariance"},
      {"plan " + kTriceratops + " --speed 10 --exposure 5 --out " + out.string(), "exclude"},
      {"plan " + kTriceratops + " --fps 0 --out " + out.string(), "frame rate"},
      {"plan " + kTriceratops + " --up w --out " + out.string(), "--up must be x, y, z"},
      {"plan " + kTriceratops + " --up 0,0,0 --out " + out.string(), "non-zero direction"},
      {"plan " + kTriceratops + " --up 1,2 --out " + out.string(), "three finite numbers"},
      // Output files checked before the work: a picture that is not a PNG, a missing folder.
      {"plan " + kTriceratops + " --image " + (dir / "p.gif").string() + " --out " + out.string(),
       "the picture is a .png"},
      {"plan " + kTriceratops + " --out " + (dir / "no" / "plan.json").string(), "does not exist"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  fs::remove_all(dir);
}

TEST(CliPlan, a_plan_for_a_camera_is_previewed_and_drawn_for_it) {
  const fs::path dir = temp_dir("plancamera");
  const std::string plan = (dir / "plan.json").string();
  const Result r = run("plan " + kTriceratops + " --speed 30 --view side --image-size 480x270 " +
                       "--out " + plan + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["camera"], "side");
  EXPECT_LE(j["max_view_angle_deg"].get<double>(), 60.0 + 1e-6);
  EXPECT_EQ(j["beyond_view_fraction"], 0.0);
  EXPECT_TRUE(j["gamma_camera_free"].is_number());
  EXPECT_TRUE(j["predicted_haze"].is_number());
  const Result p = run("preview " + plan + " --out " + (dir / "photo.png").string() + " --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const auto pj = nlohmann::json::parse(p.out);
  EXPECT_EQ(pj["view"], "plan camera (side)");
  EXPECT_EQ(pj["view_compensation"], true);
  EXPECT_EQ(pj["image_size"][0], 480);
  EXPECT_GT(pj["silhouette_iou"].get<double>(), 0.95);
  const Result off = run("preview " + plan + " --compensate off --out " +
                         (dir / "photo.png").string() + " --json");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(nlohmann::json::parse(off.out)["view_compensation"], false);
  const Result f =
      run("frames " + plan + " --stations 40:41 --out " + (dir / "f").string() + " --json");
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(nlohmann::json::parse(f.out)["view_compensation"], true);
  fs::remove_all(dir);
}

TEST(CliPlan, a_camera_given_wrong_exits_2_with_what_to_change) {
  const fs::path dir = temp_dir("plancamerabad");
  const std::string out = (dir / "plan.json").string();
  const std::string plan = "plan " + kTriceratops + " --speed 30 --out " + out + " ";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {plan + "--view sideways", "unknown view"},
      {plan + "--view top --camera-pose 0,0,0,0,0,0", "one way"},
      {plan + "--image-size 640x480", "give where it stands too"},
      {plan + "--max-view-angle 95 --view top", "--max-view-angle"},
      {plan + "--camera-pose 600,0,300,0,0,0", "inside the model"},
      {plan + "--camera-pose 1,2,3", "--camera-pose"},
      // 0.5 m before the model's centre along the base's x, looking away from it.
      {plan + "--camera-pose 100,0,300,0,-1.5708,0", "does not see the model"},
      {plan + "--handeye /no/such/handeye.json", "handeye.json"},
      {plan + "--view top --camera /no/such/camera.json", "camera.json"},
      {plan + "--camera-pose 100,0,300,0,1.5708,0 --robot ur10e --mount 0,0,40,0,0,0",
       "--robot turns the model"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  // Compensation asked of a plan made without a camera.
  ASSERT_EQ(run(plan).code, 0);
  const Result f = run("frames " + out + " --compensate on --out " + (dir / "f").string());
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.err.find("view compensation needs the camera"), std::string::npos) << f.err;
  fs::remove_all(dir);
}

TEST(CliCalibrate, pattern_reports_whole_pixel_squares_and_their_size) {
  const fs::path dir = temp_dir("pattern");
  const Result r = run("calibrate pattern --display ipad-pro-12.9 --out " +
                       (dir / "board.png").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["square_px"], 227);
  EXPECT_NEAR(j["square_mm"].get<double>(), 227 * 262.9 / 2732, 1e-9);
  EXPECT_EQ(j["board"]["cols"], 9);
  EXPECT_TRUE(j["board"].contains("origin_display_mm"));
  EXPECT_TRUE(fs::exists(dir / "board.png"));
  fs::remove_all(dir);
}

double rotation_error_deg(const nlohmann::json& a, const nlohmann::json& b) {
  double trace = 0;  // of A^T B over the rotation parts (row-major 4x4)
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) trace += a[r * 4 + c].get<double>() * b[r * 4 + c].get<double>();
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0)) * 180 / M_PI;
}

double translation_error_mm(const nlohmann::json& a, const nlohmann::json& b) {
  double s = 0;
  for (int r = 0; r < 3; ++r)
    s += std::pow(a[r * 4 + 3].get<double>() - b[r * 4 + 3].get<double>(), 2);
  return std::sqrt(s) * 1000;
}

TEST(CliCalibrate, studio_photographs_through_hand_eye_match_the_truth) {
  const fs::path dir = temp_dir("studio");
  Result r = run("calibrate studio --poses 8 --seed 5 --out " + dir.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "view08.png"));
  r = run("calibrate hand-eye --samples " + (dir / "samples.json").string() + " --camera " +
          (dir / "camera.json").string() + " --out " + (dir / "handeye.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"T_ee_display", "T_base_camera", "rms_px", "rotation_std_deg",
                          "translation_std_mm", "samples_used", "rejected"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["samples_used"], 8);
  EXPECT_EQ(j["frame"], "display");
  const auto truth = nlohmann::json::parse(slurp(dir / "truth.json"));
  EXPECT_LT(rotation_error_deg(j["T_ee_display"], truth["T_ee_display"]), 0.1);
  EXPECT_LT(translation_error_mm(j["T_ee_display"], truth["T_ee_display"]), 1.0);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "handeye.json"))["T_ee_display"], j["T_ee_display"]);
  fs::remove_all(dir);
}

TEST(CliCalibrate, camera_on_robot_corner_sets_solve_for_the_camera_mount) {
  const fs::path dir = temp_dir("kinetic");
  Result r =
      run("calibrate studio --setup camera-on-robot --no-images --poses 12 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("calibrate hand-eye --samples " + (dir / "samples.json").string() + " --camera " +
          (dir / "camera.json").string() + " --method paper --out " + (dir / "he.json").string() +
          " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "paper");
  EXPECT_TRUE(j.contains("T_ee_camera"));
  EXPECT_TRUE(j.contains("T_base_display"));
  const auto truth = nlohmann::json::parse(slurp(dir / "truth.json"));
  EXPECT_LT(rotation_error_deg(j["T_ee_camera"], truth["T_ee_camera"]), 1.0);
  fs::remove_all(dir);
}

TEST(CliCalibrate, studio_camera_can_have_lens_distortion) {
  const fs::path dir = temp_dir("distort");
  Result r = run("calibrate studio --no-images --poses 4 --distortion -0.1,0.02,0,0,0 --out " +
                 dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cam = nlohmann::json::parse(slurp(dir / "camera.json"));
  EXPECT_DOUBLE_EQ(cam["dist"][0].get<double>(), -0.1);
  r = run("calibrate studio --no-images --distortion -0.1,0.02 --out " + (dir / "x").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("5 numbers k1,k2,p1,p2,k3"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(CliCalibrate, poses_suggests_the_count_asked_for) {
  const fs::path dir = temp_dir("poses");
  Result r = run("calibrate studio --no-images --poses 3 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("calibrate poses --camera " + (dir / "camera.json").string() +
          " --fixed 1200,0,500,1.2092,-1.2092,1.2092 --mount 0,0,50,0,0,0 --count 12 --out " +
          (dir / "poses.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["count"], 12);
  EXPECT_EQ(j["robot_poses_m"].size(), 12u);
  EXPECT_EQ(j["robot_poses_m"][0].size(), 6u);
  EXPECT_LT(
      std::hypot(j["robot_poses_m"][0][0].get<double>(), j["robot_poses_m"][0][1].get<double>(),
                 j["robot_poses_m"][0][2].get<double>()),
      3.0);  // metres, as the key says
  // Positions in millimetres, as everywhere: a pose typed in metres (the old unit) is refused
  // with the conversion, and the old distance flags (metres) give the same poses as the new.
  r = run("calibrate poses --camera " + (dir / "camera.json").string() +
          " --fixed 1.2,0,0.5,1.2092,-1.2092,1.2092 --mount 0,0,50,0,0,0 --out " +
          (dir / "p2.json").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("multiply x, y and z by 1000"), std::string::npos) << r.err;
  const std::string base = "calibrate poses --camera " + (dir / "camera.json").string() +
                           " --fixed 1200,0,500,1.2092,-1.2092,1.2092 --mount 0,0,50,0,0,0 ";
  r = run(base + "--near 0.7 --far 1.1 --out " + (dir / "old.json").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const Result mm =
      run(base + "--near-mm 700 --far-mm 1100 --out " + (dir / "new.json").string() + " --json");
  ASSERT_EQ(mm.code, 0) << mm.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["robot_poses_m"],
            nlohmann::json::parse(mm.out)["robot_poses_m"]);
  fs::remove_all(dir);
}

TEST(CliCalibrate, bench_prints_every_method) {
  const Result r = run("calibrate bench --scenes 2 --poses 8 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["methods"].size(), 10u);  // nine methods and the bundle with exact robot poses
  EXPECT_EQ(j["methods"][0]["method"], "bundle");
  EXPECT_EQ(j["methods"][0]["gross_failures"], 0);
}

TEST(CliCalibrate, bad_input_exits_with_status_2_and_writes_nothing) {
  const fs::path dir = temp_dir("calbad");
  Result r = run("calibrate studio --no-images --poses 6 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string samples = (dir / "samples.json").string(),
                    camera = (dir / "camera.json").string();
  // A samples file with two poses only.
  auto two = nlohmann::json::parse(slurp(samples));
  while (two["samples"].size() > 2) two["samples"].erase(two["samples"].size() - 1);
  std::ofstream(dir / "two.json") << two.dump();
  const fs::path out = dir / "out.json";
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"calibrate hand-eye --samples /no/such.json --camera " + camera + " --out " + out.string(),
       "no/such"},
      {"calibrate hand-eye --samples " + samples + " --camera " + camera + " --method tsay --out " +
           out.string(),
       "unknown hand-eye method"},
      {"calibrate hand-eye --samples " + samples + " --camera " + camera +
           " --setup upside-down --out " + out.string(),
       "unknown setup"},
      {"calibrate hand-eye --samples " + (dir / "two.json").string() + " --camera " + camera +
           " --out " + out.string(),
       "at least 3"},
      {"calibrate hand-eye --samples " + samples + " --camera " + samples + " --out " +
           out.string(),
       "image_size"},
      {"calibrate pattern --cols 8 --rows 6 --out " + (dir / "b.png").string(), "180 degrees"},
      {"calibrate camera " + camera + " --out " + out.string(), "cannot"},
      {"calibrate studio --poses 1 --out " + (dir / "s").string(), "--poses"},
      {"calibrate poses --camera " + camera + " --fixed 1,2,3 --mount 0,0,0,0,0,0 --out " +
           out.string(),
       "6 numbers"},
      {"calibrate bench --scenes 0", "--scenes"},
  };
  for (const Case& c : cases) {
    r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  EXPECT_FALSE(fs::exists(dir / "b.png"));
  fs::remove_all(dir);
}

TEST(CliFrames, writes_one_png_per_lit_station_and_a_video) {
  const fs::path dir = temp_dir("frames");
  Result r = run("plan " + kTriceratops + " --exposure 0.5 --out " + (dir / "plan.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto plan = nlohmann::json::parse(slurp(dir / "plan.json"));
  std::size_t lit = 0;
  for (const auto& s : plan["stations"]) lit += s["lit"].get<bool>() ? 1 : 0;
  r = run("frames " + (dir / "plan.json").string() + " --out " + (dir / "frames").string() +
          " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], lit);
  EXPECT_EQ(j["width_px"], 2732);
  EXPECT_GT(j["mean_lit_pixels"].get<double>(), 100);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    files += e.path().extension() == ".png";
  EXPECT_EQ(files, lit);
  r = run("frames " + (dir / "plan.json").string() + " --color normal --out " +
          (dir / "sweep.avi").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir / "sweep.avi"), 10000u);
  fs::remove_all(dir);
}

TEST(CliFrames, bad_input_exits_with_status_2) {
  const fs::path dir = temp_dir("framesbad");
  Result r = run("plan " + kTriceratops + " --exposure 0.5 --out " + (dir / "plan.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string plan = (dir / "plan.json").string();
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"frames /no/such/plan.json --out " + (dir / "f").string(), "no/such"},
      {"frames " + plan + " --color rainbow --out " + (dir / "f").string(), "colour mode"},
      {"frames " + plan + " --color texture --out " + (dir / "f").string(), "texture"},
      {"frames " + plan + " --line-width-mm 0 --out " + (dir / "f").string(), "line-width"},
      {"frames " + plan + " --mode thick --out " + (dir / "f").string(), "frame mode"},
      // A folder that cannot be made (a file is in the way): an error, not a crash.
      {"frames " + plan + " --out " + (dir / "plan.json" / "f").string(), "cannot create"},
  };
  for (const Case& c : cases) {
    r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "f"));
  fs::remove_all(dir);
}

TEST(CliFrames, slab_mode_with_uniform_brightness_lights_at_least_the_contour) {
  const fs::path dir = temp_dir("frameslab");
  Result r = run("plan " + kTriceratops + " --exposure 0.25 --out " + (dir / "plan.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("frames " + (dir / "plan.json").string() + " --out " + (dir / "c").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const double contour = nlohmann::json::parse(r.out)["mean_lit_pixels"].get<double>();
  r = run("frames " + (dir / "plan.json").string() + " --mode slab --uniform --out " +
          (dir / "s").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "slab");
  EXPECT_EQ(j["uniform_brightness"], true);
  EXPECT_GE(j["mean_lit_pixels"].get<double>(), contour);
  fs::remove_all(dir);
}

struct PreviewPlan {
  fs::path dir;
  std::string plan;
};

PreviewPlan preview_plan(const std::string& name, const std::string& options = "") {
  PreviewPlan p{temp_dir(name), ""};
  p.plan = (p.dir / "plan.json").string();
  const Result r = run("plan " + kTriceratops + " --exposure 1 " + options + " --out " + p.plan);
  EXPECT_EQ(r.code, 0) << r.err;
  return p;
}

TEST(CliPreview, writes_the_photo_the_reference_and_the_figures) {
  const PreviewPlan p = preview_plan("preview");
  const fs::path photo = p.dir / "photo.png", ref = p.dir / "ref.png", cmp = p.dir / "cmp.png",
                 lin = p.dir / "linear.png";
  const Result r = run("preview " + p.plan + " --image-size 480x270 --view front --out " +
                       photo.string() + " --reference " + ref.string() + " --compare " +
                       cmp.string() + " --linear " + lin.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["view"], "front");
  EXPECT_EQ(j["mode"], "slab");
  for (const char* key : {"mean_error_mm", "p95_error_mm", "coverage", "haze", "brightness_cv",
                          "silhouette_iou", "seconds", "exposure_s", "mean_displacement_mm"})
    EXPECT_TRUE(j.contains(key)) << key;
  // A 1 s exposure sweeps fast: slab mode paints the surface within half a frame's spacing of
  // the display's plane at the display (docs/preview.md), plus the line's half width.
  const auto plan = nlohmann::json::parse(slurp(p.plan));
  EXPECT_LE(j["p95_error_mm"].get<double>(),
            0.5 * plan["timing"]["spacing_mm"].get<double>() + 0.2);
  EXPECT_EQ(j["mean_displacement_mm"].get<double>(), 0.0);
  EXPECT_GT(j["haze"].get<double>(), 0.0);
  for (const fs::path& f : {photo, ref, cmp, lin}) EXPECT_GT(fs::file_size(f), 1000u) << f;
  // The PNG header's width: the comparison is the reference and the photo side by side.
  auto png_width = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    unsigned char h[24];
    in.read(reinterpret_cast<char*>(h), 24);
    return (h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19];
  };
  EXPECT_EQ(png_width(photo), 480);
  EXPECT_EQ(png_width(cmp), 960);
  // 16 bits a channel: the IHDR's bit depth.
  std::ifstream in(lin, std::ios::binary);
  unsigned char h[25];
  in.read(reinterpret_cast<char*>(h), 25);
  EXPECT_EQ(h[24], 16);
  fs::remove_all(p.dir);
}

TEST(CliPreview, latency_and_the_imperfections_show_in_the_figures) {
  // A straight path: every point of the content moves at the path's speed (where a path bends,
  // content off the path moves faster or slower, and the displacement with it).
  const PreviewPlan p = preview_plan("previewlag", "--degree 1 --no-optimize");
  const std::string base = "preview " + p.plan + " --image-size 320x180 --mode contour --out " +
                           (p.dir / "x.png").string() + " --json ";
  Result r = run(base + "--latency-ms 30");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  // The plan's speed for a 1 s exposure, in mm/s, times 30 ms.
  const auto plan = nlohmann::json::parse(slurp(p.plan));
  const double speed = plan["timing"]["speed_mm_s"].get<double>();
  EXPECT_NEAR(j["mean_displacement_mm"].get<double>(), speed * 0.03, 0.02 * speed * 0.03);
  r = run(base + "--calib-error 0,2");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["mean_displacement_mm"].get<double>(), 2.0, 1e-6);
  EXPECT_GT(j["p95_error_mm"].get<double>(), 0.5);
  fs::remove_all(p.dir);
}

TEST(CliPreview, bad_input_exits_with_status_2_and_writes_nothing) {
  const PreviewPlan p = preview_plan("previewbad");
  const fs::path out = p.dir / "photo.png";
  const std::string base = "preview " + p.plan + " --image-size 320x180 --out " + out.string();
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"preview /no/such/plan.json --out " + out.string(), "no/such"},
      {"preview " + p.plan + " --image-size 12x --out " + out.string(), "WIDTHxHEIGHT"},
      {"preview " + p.plan + " --image-size 8x8 --out " + out.string(), "16 to 16384"},
      {base + " --view sideways", "unknown view"},
      {base + " --view front --camera-pose 0,0,0,0,0,0", "not both"},
      {"preview " + p.plan + " --out " + (p.dir / "photo.jpg").string(), ".png"},
      {base + " --camera /no/such/camera.json", "no/such"},
      {base + " --camera-pose 1,2,3", "6 numbers"},
      {base + " --calib-error 1", "2 numbers"},
      {base + " --mode thick", "frame mode"},
      {base + " --compare " + (p.dir / "no" / "cmp.png").string(), "does not exist"},
      {base + " --latency-ms -5", "latency"},
      {base + " --speed-ripple 2", "ripple"},
      // The camera at the base origin, looking along base z: the model is not in front of it.
      {base + " --camera-pose 600,0,300,0,0,0", "behind the camera"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  EXPECT_FALSE(fs::exists(p.dir / "photo.jpg"));
  fs::remove_all(p.dir);
}

TEST(CliPreview, a_pose_log_replaces_the_plans_timing) {
  const PreviewPlan p = preview_plan("previewlog", "--degree 1 --no-optimize");  // as above
  const lightpaint::PlanFile plan = lightpaint::read_plan(p.plan);
  // The robot 20 ms behind the plan: station i's pose at i / fps + 0.02 s.
  const fs::path log = p.dir / "poses.csv";
  {
    std::ofstream out(log);
    out << "t_s,x_mm,y_mm,z_mm,rx,ry,rz\n";
    for (std::size_t i = 0; i < plan.stations.size(); ++i) {
      const lightpaint::URPose u =
          lightpaint::ur_from_pose(plan.T_base_model * plan.stations[i].T_model_display);
      char row[256];
      std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    static_cast<double>(i) / plan.fps + (i == 0 ? 0.0 : 0.02), u[0] * 1000,
                    u[1] * 1000, u[2] * 1000, u[3], u[4], u[5]);
      out << row;
    }
  }
  const std::string base = "preview " + p.plan + " --image-size 320x180 --mode contour --out " +
                           (p.dir / "x.png").string() + " --json --pose-log " + log.string();
  Result r = run(base);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(nlohmann::json::parse(r.out)["mean_displacement_mm"].get<double>(), 1e-6);
  r = run(base + " --prerendered");
  ASSERT_EQ(r.code, 0) << r.err;
  const double speed_mm_s = plan.speed_m_s * 1000;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["mean_displacement_mm"].get<double>(), speed_mm_s * 0.02,
              0.02 * speed_mm_s * 0.02);
  fs::remove_all(p.dir);
}

TEST(CliPreview, bad_pose_logs_exit_with_status_2_and_say_where) {
  const PreviewPlan p = preview_plan("previewbadlog");
  const fs::path out = p.dir / "photo.png", log = p.dir / "poses.csv";
  auto write = [&](const std::string& text) { std::ofstream(log) << text; };
  struct Case {
    std::string text, says;
  };
  const Case cases[] = {
      {"time,x,y\n0,1,2\n", "header"},
      {"t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,1,2,3,0,0,0\n0.1,1,2,x,0,0,0\n", "line 3"},
      {"t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,1,2,3,0,0,0\n0.1,1,2,3,0,0\n", "7 numbers"},
      {"t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0.2,1,2,3,0,0,0\n0.1,1,2,3,0,0,0\n", "does not increase"},
      {"t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,1,2,3,0,0,0\n", "at least two"},
      {"t_s,x_mm,y_mm,z_mm,rx,ry,rz\n0,1,2,3,0,0,0\n0.1,1,2,3,0,0,0\n", "record the whole sweep"},
  };
  for (const Case& c : cases) {
    write(c.text);
    const Result r = run("preview " + p.plan + " --image-size 320x180 --out " + out.string() +
                         " --pose-log " + log.string());
    EXPECT_EQ(r.code, 2) << c.text << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.text << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  const Result r = run("preview " + p.plan + " --out " + out.string() + " --pose-log /no/such.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/no/such.csv"), std::string::npos) << r.err;
  fs::remove_all(p.dir);
}

}  // namespace

namespace {

TEST(CliInterop, camera_files_for_opencv_and_ros_and_exports_for_blender_and_meshlab) {
  const fs::path dir = temp_dir("interop");
  Result r = run("calibrate studio --no-images --poses 3 --distortion -0.1,0.02,0.001,0,0 --out " +
                 (dir / "st").string());
  ASSERT_EQ(r.code, 0) << r.err;
  // ROS camera_info, read by Python's YAML (an independent reader), and back.
  const std::string info = (dir / "camera_info.yaml").string();
  r = run("calibrate camera-file " + (dir / "st" / "camera.json").string() + " --out " + info);
  ASSERT_EQ(r.code, 0) << r.err;
  const Result yaml = python("import yaml; d = yaml.safe_load(open('" + info +
                             "')); print(d['camera_matrix']['data'][0], "
                             "d['distortion_coefficients']['data'][0], d['distortion_model'], "
                             "d['image_width'])");
  EXPECT_EQ(yaml.code, 0);
  EXPECT_EQ(yaml.out, "1400 -0.1 plumb_bob 1920\n");
  r = run("calibrate camera-file " + info + " --out " + (dir / "back.xml").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["format"], "opencv");
  // The hand-eye, poses and preview take any of them: here calibrate poses, from the XML.
  r = run("calibrate poses --camera " + (dir / "back.xml").string() +
          " --fixed 1200,0,500,1.2092,-1.2092,1.2092 --mount 0,0,50,0,0,0 --count 4 --out " +
          (dir / "poses.json").string());
  EXPECT_EQ(r.code, 0) << r.err;
  // Exports: a bad name is refused before any work and nothing is written.
  r = run("plan " + kTriceratops + " --exposure 0.5 --out " + (dir / "plan.json").string() +
          " --export " + (dir / "plan.stl").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(".glb"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "plan.json"));
  r = run("plan " + kTriceratops + " --exposure 0.5 --out " + (dir / "plan.json").string() +
          " --export " + (dir / "plan.ply").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir / "plan.ply").find("comment part backbone"), std::string::npos);
  // The sweep as a video an iPad plays: H.264 (avc1) at the display's size, every lit frame,
  // as OpenCV decodes it.
  const std::string mp4 = (dir / "sweep.mp4").string();
  r = run("frames " + (dir / "plan.json").string() + " --out " + mp4 + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto frames = nlohmann::json::parse(r.out);
  const Result cv = python("import cv2\nc = cv2.VideoCapture('" + mp4 +
                           "')\nf = int(c.get(cv2.CAP_PROP_FOURCC))\nn = 0\n"
                           "while c.read()[0]: n += 1\n"
                           "print(''.join(chr(f >> 8 * i & 255) for i in range(4)), "
                           "int(c.get(cv2.CAP_PROP_FRAME_WIDTH)), "
                           "int(c.get(cv2.CAP_PROP_FRAME_HEIGHT)), n)");
  EXPECT_EQ(cv.code, 0);
  EXPECT_EQ(cv.out, "avc1 2732 2048 " + std::to_string(frames["frames"].get<int>()) + "\n");
  r = run("slice " + kTriceratops + " --normal 1,0,0 --offset 0 --export " +
          (dir / "c.obj").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(dir / "c.obj").find("o polyline_001\n"), std::string::npos);
  r = run("slice " + kTriceratops + " --normal 1,0,0 --offset 1000 --export " +
          (dir / "none.ply").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("misses the model"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "none.ply"));
  fs::remove_all(dir);
}

}  // namespace
