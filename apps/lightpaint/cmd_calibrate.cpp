// lightpaint calibrate pattern|camera|hand-eye|studio|poses|capture|bench: the paper's §3.1 and
// §3.4.
#include <cmath>
#include <filesystem>

#include "cli.hpp"
#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/calibration/camera_calibration.hpp"
#include "lightpaint/calibration/camera_formats.hpp"
#include "lightpaint/calibration/hand_eye.hpp"
#include "lightpaint/calibration/hand_eye_benchmark.hpp"
#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/live/capture.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- pattern -------------------------------------------------------------------------------------

struct PatternArgs {
  std::string display = "ipad-pro-12.9";
  int cols = 9, rows = 6;
  std::string out = "board.png";
  bool json = false;
};

int run_pattern(const PatternArgs& a) {
  const DisplaySpec d = display_preset(a.display);
  const Pattern p = make_pattern(d, a.cols, a.rows);
  write_image(a.out, p.image);
  json j = json::parse(pattern_to_json(p, d));
  j["image"] = a.out;
  if (a.json) return print_json(j);
  std::printf("wrote %s: %s", a.out.c_str(), pattern_text(p, json_text(j["board"])).c_str());
  return 0;
}

// --- camera --------------------------------------------------------------------------------------

struct CameraArgs {
  std::vector<std::string> images;
  int cols = 9, rows = 6;
  double square_mm = 25;
  std::string out = "camera.json";
  bool estimate_k3 = false;
  bool json = false;
};

int run_camera(const CameraArgs& a) {
  const CameraFileFormat format = camera_format_for(a.out);  // before the work, not after
  Board board;
  board.cols = a.cols;
  board.rows = a.rows;
  board.square_m = a.square_mm / 1000;
  Progress bar("finding corners", a.images.size());
  CameraCalibrationOptions o;
  o.estimate_k3 = a.estimate_k3;
  const CameraCalibration cal =
      calibrate_camera_from_images({a.images.begin(), a.images.end()}, board, o,
                                   [&](std::size_t done, std::size_t) { bar.update(done); });
  const std::string text = camera_to_json(cal, board);
  write_text_file(a.out, format == CameraFileFormat::lightpaint_json
                             ? text
                             : camera_file_text(cal.camera, format, a.out, "camera"));
  if (a.json) {
    json j = json::parse(text);
    j["camera_file"] = a.out;
    j["format"] = std::string(to_string(format));
    return print_json(j);
  }
  std::fputs(camera_calibration_text(cal).c_str(), stdout);
  std::printf("wrote %s\n", a.out.c_str());
  return 0;
}

// --- camera-file ---------------------------------------------------------------------------------

struct CameraFileArgs {
  std::string in, out, name = "camera";
  bool json = false;
};

int run_camera_file(const CameraFileArgs& a) {
  const CameraFileFormat format = camera_format_for(a.out);
  const CameraModel camera = read_camera_any(a.in);
  write_text_file(a.out, camera_file_text(camera, format, a.out, a.name));
  if (a.json)
    return print_json({{"in", a.in},
                       {"out", a.out},
                       {"format", std::string(to_string(format))},
                       {"camera", camera_model_json(camera)}});
  std::printf("wrote %s (%s) from %s\n", a.out.c_str(), std::string(to_string(format)).c_str(),
              a.in.c_str());
  return 0;
}

// --- hand-eye ------------------------------------------------------------------------------------

struct HandEyeArgs {
  HandEyeOptions o;
  std::string samples, camera, setup, method = "bundle", out = "handeye.json";
  bool json = false;
};

int run_hand_eye(const HandEyeArgs& a) {
  const SamplesFile file = read_samples(a.samples);
  const CameraModel camera = read_camera_any(a.camera);
  Setup setup = file.setup;
  if (!a.setup.empty()) {
    setup = parse_setup(a.setup);
    if (setup != file.setup)
      std::fprintf(stderr, "lightpaint: note: --setup %s overrides the samples file's %s\n",
                   a.setup.c_str(), std::string(to_string(file.setup)).c_str());
  }
  HandEyeOptions o = a.o;
  o.method = parse_hand_eye_method(a.method);
  Progress bar("finding corners", file.samples.size());
  const auto samples = load_hand_eye_samples(
      file, camera, a.samples, [&](std::size_t done, std::size_t) { bar.update(done); });
  const HandEyeResult r = calibrate_hand_eye(setup, file.board, camera, samples, o);
  const std::string text = hand_eye_to_json(r, file.board);
  write_text_file(a.out, text);
  if (a.json) {
    json j = json::parse(text);
    j["handeye_file"] = a.out;
    return print_json(j);
  }
  std::fputs(hand_eye_text(r, setup, a.method).c_str(), stdout);
  std::printf("wrote %s\n", a.out.c_str());
  return 0;
}

// --- studio --------------------------------------------------------------------------------------

struct StudioArgs {
  StudioOptions o;
  std::string out = "studio", setup = "display-on-robot", display = "ipad-pro-12.9", distortion;
  std::string mount, fixed;
  bool no_images = false, json = false;
};

int run_studio(StudioArgs a) {
  StudioOptions& o = a.o;
  o.setup = parse_setup(a.setup);
  o.display = display_preset(a.display);
  if (!a.distortion.empty()) {
    const auto d = parse_numbers(a.distortion, 5, "--distortion", "k1,k2,p1,p2,k3");
    for (std::size_t k = 0; k < 5; ++k) {
      if (std::abs(d[k]) > 1)
        throw InputError("--distortion: coefficients beyond +-1 are not a lens; got " +
                         std::to_string(d[k]));
      o.camera.dist[k] = d[k];
    }
  }
  if (!a.mount.empty()) o.T_ee_mounted = parse_pose_mm(a.mount, "--mount");
  if (!a.fixed.empty()) o.T_base_fixed = parse_pose_mm(a.fixed, "--fixed");
  const StudioScene s = make_studio_scene(o);
  const fs::path dir = a.out;
  Progress bar("rendering views", s.T_base_ee.size());
  write_studio_folder(s, dir, a.no_images, o.seed,
                      [&](std::size_t done, std::size_t) { bar.update(done); });
  if (a.json)
    return print_json({{"folder", dir.string()},
                       {"samples", (dir / "samples.json").string()},
                       {"camera", (dir / "camera.json").string()},
                       {"truth", (dir / "truth.json").string()},
                       {"poses", o.poses},
                       {"images", !a.no_images}});
  std::printf("wrote %s: samples.json (%d %s), camera.json (true intrinsics), truth.json\n",
              dir.string().c_str(), o.poses, a.no_images ? "corner sets" : "images");
  return 0;
}

// --- poses ---------------------------------------------------------------------------------------

struct PosesArgs {
  std::string camera, fixed, mount, setup = "display-on-robot", display = "ipad-pro-12.9";
  std::string out = "poses.json", arm;
  double floor_mm = 0;
  int cols = 9, rows = 6, count = 20;
  double near_mm = 600, far_mm = 1200;
  double near_m = 0, far_m = 0;  // the old spellings, in metres
  bool json = false;
};

// A pose typed in metres where millimetres are asked for (the old unit of calibrate poses): a
// translation of a few millimetres at most, but not zero, is refused with the conversion.
Pose parse_pose_mm_checked(const std::string& text, const std::string& flag) {
  const Pose T = parse_pose_mm(text, flag);
  const double t_mm = T.translation().cwiseAbs().maxCoeff() * 1000;
  if (t_mm > 0 && t_mm < 5)
    throw InputError(flag + " " + text +
                     ": the position is in millimetres (it was metres before): multiply x, y and z "
                     "by 1000");
  return T;
}

int run_poses(const PosesArgs& a) {
  const CameraModel camera = read_camera_any(a.camera);
  const Setup setup = parse_setup(a.setup);
  const Board board = make_pattern(display_preset(a.display), a.cols, a.rows).board;
  const Pose fixed = parse_pose_mm_checked(a.fixed, "--fixed");
  const Pose mount = parse_pose_mm_checked(a.mount, "--mount");
  const double near_m = a.near_m > 0 ? a.near_m : a.near_mm / 1000;
  const double far_m = a.far_m > 0 ? a.far_m : a.far_mm / 1000;
  if (!(near_m > 0.05 && far_m > near_m && far_m < 20))
    throw InputError(
        "--near-mm and --far-mm: the board's distances from the camera, nearest "
        "first, 50 mm to 20 m");
  PosesFile f;
  f.setup = setup;
  f.T_base_fixed_guess = fixed;
  f.T_ee_mounted_guess = mount;
  f.display = a.display;
  f.cols = a.cols;
  f.rows = a.rows;
  std::size_t left_out = 0;
  if (a.arm.empty()) {
    f.poses = suggest_calibration_poses(setup, camera, board, fixed, mount, a.count, near_m, far_m);
  } else {
    // Three times as many, the first `count` the arm can hold kept.
    f.poses =
        suggest_calibration_poses(setup, camera, board, fixed, mount, 3 * a.count, near_m, far_m);
    left_out = keep_holdable_poses(ur_arm(a.arm), f, display_preset(a.display), a.floor_mm / 1000,
                                   static_cast<std::size_t>(a.count));
  }
  const auto& poses = f.poses;
  const std::string text = poses_to_json(f);
  write_text_file(a.out, text);
  if (a.json)
    return print_json({{"poses_file", a.out},
                       {"count", poses.size()},
                       {"left_out", left_out},
                       {"robot_poses_m", json::parse(text)["robot_poses_m"]}});
  std::printf(
      "wrote %zu robot poses to %s (UR [x, y, z, rx, ry, rz], metres and radians)%s\n",
      poses.size(), a.out.c_str(),
      a.arm.empty()
          ? ""
          : format_text("; %zu left out that the %s cannot hold", left_out, a.arm.c_str()).c_str());
  return 0;
}

// --- capture ------------------------------------------------------------------------------------

struct CaptureArgs {
  CaptureOptions o;
  std::string poses, out = "capture", source;
  double floor_mm = 0;
  bool json = false;
};

int run_capture_cmd(CaptureArgs a) {
  a.o.poses_file = a.poses;
  a.o.out = a.out;
  a.o.stop = &catch_interrupt();
  a.o.floor_m = a.floor_mm / 1000;
  const auto camera = open_camera_source(a.source);
  std::optional<Progress> bar;
  a.o.progress = [&](std::size_t done, std::size_t total, const std::string& what) {
    if (!bar) bar.emplace("capturing", total);
    bar->update(done);
    if (what.rfind("skipped", 0) == 0)
      std::fprintf(stderr, "lightpaint: pose %zu %s\n", done, what.c_str());
  };
  const CaptureResult r = run_capture(a.o, *camera);
  bar.reset();
  if (a.json) return print_json(capture_json(r));
  std::printf(
      "%zu of %zu poses captured (%zu taken by an earlier run), %zu skipped, in %.0f s: "
      "wrote %s\nnext: lightpaint calibrate hand-eye --samples %s --camera CAMERA.json\n",
      r.captured, r.poses, r.resumed, r.skipped.size(), r.seconds, r.samples.c_str(),
      r.samples.c_str());
  return 0;
}

// --- bench ------------------------------------------------------------------------------------

struct HandEyeBenchArgs {
  HandEyeBenchmarkOptions o;
  std::string setup = "display-on-robot";
  bool json = false;
};

int run_hand_eye_bench(HandEyeBenchArgs b) {
  HandEyeBenchmarkOptions& o = b.o;
  o.setup = parse_setup(b.setup);
  Progress bar("hand-eye scenes", static_cast<std::size_t>(o.scenes));
  const std::vector<HandEyeBenchmarkRow> rows =
      benchmark_hand_eye(o, [&](int done) { bar.update(static_cast<std::size_t>(done)); });
  if (b.json) return print_json(hand_eye_benchmark_json(rows, o));
  std::printf("%s, %d scenes, n = %d poses, corners %.2f px, robot %g deg / %g mm; medians\n",
              b.setup.c_str(), o.scenes, o.poses, o.noise_px, o.robot_rotation_noise_deg,
              o.robot_translation_noise_mm);
  std::fputs(hand_eye_benchmark_table(rows, o.setup).c_str(), stdout);
  return 0;
}

void add_poses(CLI::App* cal, Action& run) {
  auto q = std::make_shared<PosesArgs>();
  CLI::App* po = cal->add_subcommand("poses", "Suggest robot poses for a calibration run");
  po->add_option("--camera", q->camera, "camera.json")->required();
  po->add_option("--fixed", q->fixed,
                 "rough pose of the fixed camera (or display) in the base: x,y,z (mm),rx,ry,rz "
                 "(rad)")
      ->required();
  po->add_option("--mount", q->mount,
                 "rough pose of the mounted display (or camera) on the flange: x,y,z (mm),rx,ry,rz "
                 "(rad)")
      ->required();
  po->add_option("--setup", q->setup, "display-on-robot or camera-on-robot");
  po->add_option("--display", q->display, "the display showing the board");
  po->add_option("--cols", q->cols, "inner corners along a row")->check(in_range(2, 100));
  po->add_option("--rows", q->rows, "inner corners across rows")->check(in_range(2, 100));
  po->add_option("--count", q->count, "how many poses")->check(in_range(1, 500));
  po->add_option("--near-mm", q->near_mm, "nearest board distance from the camera, mm");
  po->add_option("--far-mm", q->far_mm, "farthest board distance, mm");
  // The old spellings, in metres, kept for scripts written before.
  po->add_option("--near", q->near_m, "(old) nearest board distance, m")
      ->excludes("--near-mm")
      ->group("");
  po->add_option("--far", q->far_m, "(old) farthest board distance, m")
      ->excludes("--far-mm")
      ->group("");
  po->add_option("--arm", q->arm,
                 "keep only poses this arm can hold (ur3 ... ur16e): reach, limits, "
                 "singularities, collisions with the cell");
  po->add_option("--floor-mm", q->floor_mm, "with --arm: the table's height in the base frame, mm")
      ->check(in_range(-2000, 2000));
  po->add_option("--out", q->out, "poses file to write");
  po->add_flag("--json", q->json, "print the poses as JSON");
  po->callback([q, &run] { run = [q] { return run_poses(*q); }; });
}

void add_capture(CLI::App* cal, Action& run) {
  auto k = std::make_shared<CaptureArgs>();
  CLI::App* ca = cal->add_subcommand(
      "capture", "Move the robot through poses.json, photograph the board at each: samples.json");
  ca->add_option("--robot", k->o.host, "the controller's address")->required();
  ca->add_option("--arm", k->o.arm, "ur3, ur5, ur10, ur3e, ur5e, ur10e or ur16e");
  ca->add_option("--poses", k->poses, "poses.json (lightpaint calibrate poses)")->required();
  ca->add_option("--camera-source", k->source,
                 "virtual:TRUTH.json, v4l2:/dev/videoN, gphoto2[:PORT] or command:CMD ({out})")
      ->required();
  ca->add_option("--out", k->out, "the run's folder (images, samples.json; resumed if there)");
  ca->add_option("--display", k->o.display,
                 "the display showing the board (default: poses.json's)");
  ca->add_option("--rtde-port", k->o.rtde_port, "RTDE port")->check(port_number());
  ca->add_option("--script-port", k->o.script_port, "secondary interface port")
      ->check(port_number());
  ca->add_option("--dashboard-port", k->o.dashboard_port, "dashboard port")->check(port_number());
  ca->add_option("--floor-mm", k->floor_mm, "the table's height in the base frame, mm")
      ->check(in_range(-2000, 2000));
  ca->add_option("--speed", k->o.move.speed_rad_s, "joint speed of the moves, rad/s")
      ->check(in_range(0.01, 1.5));
  ca->add_option("--settle-s", k->o.settle_s, "the arm at rest this long before each photo")
      ->check(in_range(0, 30));
  ca->add_flag("--restart", k->o.restart, "start over instead of resuming the run in --out");
  ca->add_flag("--json", k->json, "print the run's figures as JSON");
  ca->callback([k, &run] { run = [k] { return run_capture_cmd(*k); }; });
}

void add_camera_file(CLI::App* cal, Action& run) {
  auto f = std::make_shared<CameraFileArgs>();
  CLI::App* cf = cal->add_subcommand(
      "camera-file", "Convert a camera file: lightpaint JSON, OpenCV YAML/XML, ROS camera_info");
  cf->add_option("IN", f->in, "camera file to read (any of the three)")->required();
  cf->add_option("--out", f->out,
                 "file to write: .json, .yml/.yaml/.xml (OpenCV), camera_info.yaml (ROS)")
      ->required();
  cf->add_option("--name", f->name, "the camera's name in a ROS file");
  cf->add_flag("--json", f->json, "print what was written as JSON");
  cf->callback([f, &run] { run = [f] { return run_camera_file(*f); }; });
}

}  // namespace

void add_calibrate(CLI::App& app, Action& run) {
  CLI::App* cal = app.add_subcommand("calibrate", "Calibrate the camera and the robot's mounts");
  cal->require_subcommand(1);

  auto p = std::make_shared<PatternArgs>();
  CLI::App* pat = cal->add_subcommand("pattern", "Draw the chessboard for a display (PNG)");
  pat->add_option("--display", p->display, "ipad-pro-12.9, ipad-pro-13|11 (OLED), tv-50 or WxH mm");
  pat->add_option("--cols", p->cols, "inner corners along a row")->check(in_range(2, 100));
  pat->add_option("--rows", p->rows, "inner corners across rows")->check(in_range(2, 100));
  pat->add_option("--out", p->out, "image to write");
  pat->add_flag("--json", p->json, "print the board's figures as JSON");
  pat->callback([p, &run] { run = [p] { return run_pattern(*p); }; });

  auto c = std::make_shared<CameraArgs>();
  CLI::App* cam = cal->add_subcommand("camera", "Camera intrinsics from chessboard photographs");
  cam->add_option("IMAGES", c->images, "photographs of the chessboard")
      ->required()
      ->default_str("");
  cam->add_option("--cols", c->cols, "inner corners along a row")->check(in_range(2, 100));
  cam->add_option("--rows", c->rows, "inner corners across rows")->check(in_range(2, 100));
  cam->add_option("--square-mm", c->square_mm, "the square's size, mm")->check(in_range(1, 1000));
  cam->add_option("--out", c->out,
                  "camera file to write: .json, .yml/.yaml/.xml (OpenCV), camera_info.yaml (ROS)");
  cam->add_flag("--estimate-k3", c->estimate_k3, "also estimate the sixth-order radial term");
  cam->add_flag("--json", c->json, "print the result as JSON");
  cam->callback([c, &run] { run = [c] { return run_camera(*c); }; });

  add_camera_file(cal, run);

  auto h = std::make_shared<HandEyeArgs>();
  CLI::App* he = cal->add_subcommand("hand-eye", "Where the display (or camera) sits on the robot");
  he->add_option("--samples", h->samples, "samples.json")->required();
  he->add_option("--camera", h->camera, "camera.json")->required();
  he->add_option("--setup", h->setup, "display-on-robot or camera-on-robot (default: the file's)");
  he->add_option("--method", h->method,
                 "bundle, paper, tsai, park, horaud, andreff, daniilidis, shah or li");
  he->add_option("--robot-sigma-deg", h->o.robot_rotation_sigma_deg,
                 "the robot's pose repeatability per axis, degrees (bundle; 0: exact)")
      ->check(in_range(0, 90));
  he->add_option("--robot-sigma-mm", h->o.robot_translation_sigma_mm,
                 "the robot's pose repeatability per axis, mm (bundle; 0: exact)")
      ->check(in_range(0, 1000));
  he->add_option("--out", h->out, "hand-eye file to write");
  he->add_flag("--json", h->json, "print the result as JSON");
  he->callback([h, &run] { run = [h] { return run_hand_eye(*h); }; });

  auto s = std::make_shared<StudioArgs>();
  CLI::App* st = cal->add_subcommand(
      "studio", "A synthetic calibration run with known answer: images, samples.json, truth.json");
  st->add_option("--out", s->out, "folder to write");
  st->add_option("--setup", s->setup, "display-on-robot or camera-on-robot");
  st->add_option("--display", s->display, "the display showing the board");
  st->add_option("--poses", s->o.poses, "robot poses")->check(in_range(3, 500));
  st->add_option("--noise-px", s->o.corner_noise_px,
                 "corner noise of the corner sets (--no-images), px")
      ->check(in_range(0, 1000));
  st->add_option("--robot-noise-deg", s->o.robot_rotation_noise_deg,
                 "robot pose noise per axis, degrees")
      ->check(in_range(0, 90));
  st->add_option("--robot-noise-mm", s->o.robot_translation_noise_mm,
                 "robot pose noise per axis, mm")
      ->check(in_range(0, 1000));
  st->add_option("--seed", s->o.seed, "random seed");
  st->add_option("--mount", s->mount,
                 "the flange's display or camera, x,y,z mm, rx,ry,rz rad "
                 "(default: at random)");
  st->add_option("--fixed", s->fixed,
                 "the fixed camera or display, x,y,z mm, rx,ry,rz rad "
                 "(default: at random)");
  st->add_option("--distortion", s->distortion,
                 "the camera's lens distortion k1,k2,p1,p2,k3 (OpenCV's model; default none)");
  st->add_flag("--no-images", s->no_images, "write corner sets instead of photographs");
  st->add_flag("--json", s->json, "print what was written as JSON");
  st->callback([s, &run] { run = [s] { return run_studio(*s); }; });

  add_poses(cal, run);
  add_capture(cal, run);

  auto b = std::make_shared<HandEyeBenchArgs>();
  CLI::App* be = cal->add_subcommand(
      "bench", "Every hand-eye method on random synthetic scenes with known answer, side by side");
  be->add_option("--scenes", b->o.scenes, "random scenes")->check(in_range(1, 10000));
  be->add_option("--poses", b->o.poses, "robot poses per scene")->check(in_range(3, 500));
  be->add_option("--noise-px", b->o.noise_px, "corner noise, px")->check(in_range(0, 20));
  be->add_option("--setup", b->setup, "display-on-robot or camera-on-robot");
  be->add_option("--seed", b->o.seed, "first scene's seed");
  be->add_flag("--json", b->json, "print the table as JSON");
  be->callback([b, &run] { run = [b] { return run_hand_eye_bench(*b); }; });
}

}  // namespace lightpaint::cli
