#include "lightpaint/live/capture.hpp"

#include <gphoto2/gphoto2.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/process.hpp"
#include "lightpaint/robot/rtde_client.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kDeg = 3.14159265358979323846 / 180;

// --- camera sources ------------------------------------------------------------------------------

// The studio's camera: the board for the robot's true pose, which is off the reported one by UR's
// repeatability.
class VirtualCamera : public CameraSource {
 public:
  explicit VirtualCamera(const fs::path& truth) : truth_(truth), cell_(read_studio_truth(truth)) {}
  void shoot(const fs::path& out, const ShotContext& shot) override {
    std::mt19937_64 rng(1000 + shot.index);
    std::normal_distribution<double> g(0, 1);
    const Vec3d w(g(rng), g(rng), g(rng)), v(g(rng), g(rng), g(rng));
    Pose noise = Pose::Identity();
    noise.linear() = rotation_from_vector(w * 0.05 * kDeg);
    noise.translation() = v * 0.0001;
    const Pose T_true = shot.T_base_ee * noise;
    write_image(out, studio_view_at(cell_, T_true, {}, shot.index + 1));
  }
  std::string describe() const override {
    return "virtual camera of the studio " + truth_.string();
  }

 private:
  fs::path truth_;
  StudioScene cell_;
};

// A V4L2/UVC camera through OpenCV's VideoCapture, in lightpaint-grab (apps/lightpaint-grab
// says why a program of its own).
class V4l2Camera : public CameraSource {
 public:
  explicit V4l2Camera(const std::string& device)
      : device_(device), grab_(sibling_program("lightpaint-grab")) {
    std::string err;
    if (run_program({grab_.string(), "--check", device}, err) != 0)
      throw InputError("camera source v4l2:" + device + ": " + err);
  }
  void shoot(const fs::path& out, const ShotContext&) override {
    std::string err;
    if (run_program({grab_.string(), device_, out.string()}, err) != 0)
      throw Error("camera source v4l2:" + device_ + ": " + err);
  }
  std::string describe() const override { return "V4L2 camera " + device_; }

 private:
  std::string device_;
  fs::path grab_;
};

// A DSLR through libgphoto2: capture to the camera's card, download, delete from the card.
class Gphoto2Camera : public CameraSource {
 public:
  explicit Gphoto2Camera(const std::string& port) : port_(port) {
    context_ = gp_context_new();
    gp_camera_new(&camera_);
    if (!port.empty()) {
      GPPortInfoList* list = nullptr;
      gp_port_info_list_new(&list);
      gp_port_info_list_load(list);
      const int i = gp_port_info_list_lookup_path(list, port.c_str());
      GPPortInfo info;
      if (i < 0 || gp_port_info_list_get_info(list, i, &info) < GP_OK) {
        gp_port_info_list_free(list);
        throw InputError("camera source gphoto2:" + port +
                         ": no such port (`gphoto2 --auto-detect` "
                         "lists the cameras and their ports)");
      }
      gp_camera_set_port_info(camera_, info);
      gp_port_info_list_free(list);
    }
    const int r = gp_camera_init(camera_, context_);
    if (r < GP_OK) {
      release();
      throw InputError("camera source gphoto2" + (port.empty() ? "" : ":" + port) +
                       ": no camera answered (" + gp_result_as_string(r) +
                       "); connect it by USB, switch it on, and close other programs using it");
    }
  }
  ~Gphoto2Camera() override { release(); }
  void shoot(const fs::path& out, const ShotContext&) override {
    CameraFilePath where;
    int r = gp_camera_capture(camera_, GP_CAPTURE_IMAGE, &where, context_);
    if (r < GP_OK)
      throw Error(std::string("gphoto2: the capture failed: ") + gp_result_as_string(r));
    CameraFile* file = nullptr;
    gp_file_new(&file);
    r = gp_camera_file_get(camera_, where.folder, where.name, GP_FILE_TYPE_NORMAL, file, context_);
    const fs::path tmp = out.string() + ".part";
    if (r >= GP_OK) r = gp_file_save(file, tmp.c_str());
    gp_file_unref(file);
    gp_camera_file_delete(camera_, where.folder, where.name, context_);
    if (r < GP_OK)
      throw Error(std::string("gphoto2: the download failed: ") + gp_result_as_string(r));
    fs::rename(tmp, out);
  }
  std::string extension() const override { return ".jpg"; }
  std::string describe() const override {
    return "gphoto2 camera" + (port_.empty() ? "" : " on " + port_);
  }

 private:
  void release() {
    if (camera_) gp_camera_exit(camera_, context_), gp_camera_unref(camera_), camera_ = nullptr;
    if (context_) gp_context_unref(context_), context_ = nullptr;
  }
  std::string port_;
  GPContext* context_ = nullptr;
  Camera* camera_ = nullptr;
};

// Any other camera: a shell command that writes the photograph to {out}.
class CommandCamera : public CameraSource {
 public:
  explicit CommandCamera(std::string command) : command_(std::move(command)) {
    if (command_.find("{out}") == std::string::npos)
      throw InputError("camera source command:" + command_ +
                       ": the command must name where to write the photograph as {out}");
    const std::size_t dot = command_.find("{out}") + 5;
    // An extension written right after {out} ("{out}.jpg" is not allowed: {out} is the whole path).
    if (dot < command_.size() && command_[dot] == '.')
      throw InputError("camera source command: write {out} alone; it is the file's whole path");
  }
  void shoot(const fs::path& out, const ShotContext& shot) override {
    std::string cmd = command_;
    const std::string quoted = "'" + out.string() + "'";
    for (std::size_t at; (at = cmd.find("{out}")) != std::string::npos;) cmd.replace(at, 5, quoted);
    for (std::size_t at; (at = cmd.find("{index}")) != std::string::npos;)
      cmd.replace(at, 7, std::to_string(shot.index + 1));
    fs::remove(out);
    const int status = std::system(cmd.c_str());
    if (status != 0)
      throw Error("camera source command: `" + cmd + "` failed (exit status " +
                  std::to_string(WEXITSTATUS(status)) + ")");
    if (!fs::is_regular_file(out))
      throw Error("camera source command: `" + cmd + "` wrote no file at " + out.string());
  }
  std::string describe() const override { return "command `" + command_ + "`"; }

 private:
  std::string command_;
};

// --- the run -------------------------------------------------------------------------------------

// The run's own record beside samples.json: which poses file it follows and what became of each
// pose (captured, with its image and reported pose, or skipped with the reason).
struct RunRecord {
  nlohmann::json poses;  ///< robot_poses_m of the poses file
  std::vector<nlohmann::json> entries;
};

RunRecord read_record(const fs::path& path) {
  RunRecord r;
  std::ifstream in(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + " is not valid JSON (" + e.what() +
                     "): give another --out or --restart");
  }
  r.poses = j.value("robot_poses_m", nlohmann::json::array());
  for (const auto& e : j.value("entries", nlohmann::json::array())) r.entries.push_back(e);
  return r;
}

void write_record(const fs::path& path, const RunRecord& r, const std::string& camera) {
  write_text_file(
      path,
      nlohmann::json{{"robot_poses_m", r.poses}, {"camera_source", camera}, {"entries", r.entries}}
              .dump(1) +
          "\n");
}

// The shot an earlier run took of pose i, when its record says so and its image is there.
std::optional<SampleEntry> earlier_shot(const RunRecord& r, std::size_t i, const fs::path& out) {
  if (i >= r.entries.size() || !r.entries[i].is_object()) return std::nullopt;
  const nlohmann::json& e = r.entries[i];
  try {
    if (e.value("status", "") != "captured") return std::nullopt;
    const auto p = e.at("robot_pose").get<std::vector<double>>();
    const fs::path image = out / e.at("image").get<std::string>();
    if (p.size() != 6 || !fs::is_regular_file(image)) return std::nullopt;
    SampleEntry s;
    for (std::size_t k = 0; k < 6; ++k) s.robot_pose[k] = p[k];
    s.image = image;
    return s;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // a record edited by hand: the pose is taken again
  }
}

bool same_poses(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_array() || !b.is_array() || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_array() || !b[i].is_array() || a[i].size() != 6 || b[i].size() != 6) return false;
    for (std::size_t k = 0; k < 6; ++k)
      if (!a[i][k].is_number() || !b[i][k].is_number() ||
          std::abs(a[i][k].get<double>() - b[i][k].get<double>()) > 1e-9)
        return false;
  }
  return true;
}

// The collision scene of the cell as poses.json describes it: the floor, the display on the
// flange (or the camera), the fixed camera and its tripod (or the fixed display).
CollisionScene cell_scene(const PosesFile& f, const DisplaySpec& display, double floor_m) {
  CollisionScene scene;
  scene.floor_z_m = floor_m;
  const Pose mount = f.T_ee_mounted_guess.value_or(Pose::Identity());
  if (f.setup == Setup::display_on_robot) {
    scene.tool.push_back({"display", transformed(mount, display_body(display))});
    if (f.T_base_fixed_guess)
      for (NamedBox& b : camera_and_tripod(*f.T_base_fixed_guess, floor_m))
        scene.obstacles.push_back(std::move(b));
  } else {
    scene.tool.push_back({"camera", transformed(mount, camera_body())});
    if (f.T_base_fixed_guess)
      scene.obstacles.push_back(
          {"display", transformed(*f.T_base_fixed_guess, display_body(display))});
  }
  return scene;
}

const Joints kHome{0, -1.5708, 1.5708, -1.5708, -1.5708, 0};

// The way to a pose: straight from where the arm is, or where that way is not clear, through the
// home pose (the arm folded up, from where the suggested poses were checked). The last move
// carries the problems when neither way is clear.
std::vector<JointMove> capture_moves(const URArm& arm, const Joints& from, const Pose& T,
                                     const CollisionChecker& checker, const JointMoveOptions& o) {
  JointMove direct = plan_joint_move(arm, from, T, checker, o);
  if (direct.ok()) return {direct};
  const JointMove home = plan_joint_move(arm, from, forward_kinematics(arm, kHome), checker, o);
  if (!home.ok()) return {direct};
  JointMove on = plan_joint_move(arm, kHome, T, checker, o);
  if (!on.ok()) return {direct};
  return {home, on};
}

Pose flange_pose(const rtde::RobotState& s) {
  return pose_from_ur(s.actual_TCP_pose) * pose_from_ur(s.tcp_offset).inverse();
}

// Sends the move and waits until the program has run and the arm has been at rest for
// `settle_s`; the state then. Throws Error on a protective stop, a timeout or an interruption.
rtde::RobotState move_and_settle(RtdeClient& rtde, const CaptureOptions& o,
                                 const std::string& script) {
  std::uint64_t seq = 0;
  rtde::RobotState s;
  rtde.newest(s, &seq);
  send_script(o.host, o.script_port, script);
  const auto t0 = Clock::now();
  bool started = false;
  auto still_since = Clock::now();
  for (;;) {
    if ((o.stop && *o.stop) || Seconds(Clock::now() - t0) > o.move_timeout) {
      try {
        DashboardClient d(o.host, o.dashboard_port);
        d.command("stop");
      } catch (const Error&) {
      }
      throw Error(o.stop && *o.stop
                      ? "interrupted: the move was stopped (dashboard stop)"
                      : "the arm did not reach the pose within " +
                            format_text("%.0f", o.move_timeout.count()) + " s: stopped it");
    }
    seq = rtde.wait_newer(seq, std::chrono::milliseconds(200));
    if (seq == 0 || !rtde.newest(s, &seq)) continue;
    if (s.safety_mode != 1 && s.safety_mode != 2)
      throw Error("the robot went into a protective stop on the way (safety mode " +
                  std::to_string(s.safety_mode) +
                  "): clear it on the pendant and run the "
                  "capture again; it resumes");
    if (s.runtime_state == 2) started = true;
    double qd = 0;
    for (double v : s.actual_qd) qd = std::max(qd, std::abs(v));
    const bool moving = qd > 1e-3 || s.runtime_state == 2;
    if (moving) still_since = Clock::now();
    const bool ran = started || Seconds(Clock::now() - t0).count() > 1.0;
    if (ran && !moving && Seconds(Clock::now() - still_since).count() >= o.settle_s) return s;
  }
}

DisplaySpec capture_display(const CaptureOptions& o, const PosesFile& f) {
  const std::string name = !o.display.empty()   ? o.display
                           : !f.display.empty() ? f.display
                                                : "ipad-pro-12.9";
  return display_preset(name);
}

}  // namespace

std::unique_ptr<CameraSource> open_camera_source(const std::string& d) {
  const std::size_t colon = d.find(':');
  const std::string kind = d.substr(0, colon),
                    rest = colon == std::string::npos ? "" : d.substr(colon + 1);
  if (kind == "virtual") {
    if (rest.empty() || !fs::is_regular_file(rest))
      throw InputError("camera source virtual:" + rest +
                       ": give the studio's truth.json (lightpaint calibrate studio writes it)");
    return std::make_unique<VirtualCamera>(rest);
  }
  if (kind == "v4l2") return std::make_unique<V4l2Camera>(rest.empty() ? "0" : rest);
  if (kind == "gphoto2") return std::make_unique<Gphoto2Camera>(rest);
  if (kind == "command") {
    if (rest.empty()) throw InputError("camera source command: give the command after the colon");
    return std::make_unique<CommandCamera>(rest);
  }
  throw InputError("unknown camera source '" + d +
                   "': use virtual:TRUTH.json, v4l2:/dev/videoN, gphoto2[:PORT] or command:CMD");
}

std::vector<std::string> pose_problems(const URArm& arm, const PosesFile& poses,
                                       const DisplaySpec& display, double floor_m,
                                       const JointMoveOptions& options) {
  const CollisionChecker checker(arm, cell_scene(poses, display, floor_m));
  std::vector<std::string> out;
  for (const Pose& T : poses.poses) {
    const JointMove m = plan_joint_move(arm, kHome, T, checker, options);
    out.push_back(m.ok() ? std::string() : m.problems.front());
  }
  return out;
}

std::size_t keep_holdable_poses(const URArm& arm, PosesFile& poses, const DisplaySpec& display,
                                double floor_m, std::size_t count,
                                const JointMoveOptions& options) {
  const std::vector<std::string> problems = pose_problems(arm, poses, display, floor_m, options);
  std::vector<Pose> kept;
  std::string first_problem;
  std::size_t left_out = 0;
  for (std::size_t i = 0; i < poses.poses.size() && kept.size() < count; ++i) {
    if (problems[i].empty()) {
      kept.push_back(poses.poses[i]);
    } else {
      ++left_out;
      if (first_problem.empty()) first_problem = problems[i];
    }
  }
  if (kept.size() < count)
    throw InputError(format_text("the %s can hold only %zu of %zu suggested poses: %s",
                                 arm.name.c_str(), kept.size(), poses.poses.size(),
                                 first_problem.c_str()));
  poses.poses = std::move(kept);
  return left_out;
}

CaptureResult run_capture(const CaptureOptions& o, CameraSource& camera) {
  const auto t0 = Clock::now();
  const PosesFile poses = read_poses_file(o.poses_file);
  const URArm& arm = ur_arm(o.arm);
  const DisplaySpec display = capture_display(o, poses);
  const Board board = make_pattern(display, poses.cols, poses.rows).board;
  fs::create_directories(o.out);
  const fs::path record_file = o.out / "capture.json", samples_file = o.out / "samples.json";
  const nlohmann::json pose_list = nlohmann::json::parse(poses_to_json(poses))["robot_poses_m"];
  RunRecord record;
  record.poses = pose_list;
  if (!o.restart && fs::exists(record_file)) {
    RunRecord before = read_record(record_file);
    if (!same_poses(before.poses, pose_list))
      throw InputError(o.out.string() +
                       " holds a run of other poses: give another --out, or "
                       "--restart to start it over");
    record.entries = std::move(before.entries);
  }
  CaptureResult result;
  result.poses = poses.poses.size();
  result.samples = samples_file;
  const CollisionChecker checker(arm, cell_scene(poses, display, o.floor_m));
  require_remote_control(o.host, o.dashboard_port);  // before any move

  RtdeClientOptions ro;
  ro.host = o.host;
  ro.port = o.rtde_port;
  ro.frequency = 125;
  ro.outputs = {"timestamp", "actual_TCP_pose", "tcp_offset",  "actual_q",
                "actual_qd", "runtime_state",   "safety_mode", "robot_mode"};
  ro.reconnect = false;
  RtdeClient rtde(ro);
  rtde.start();

  SamplesFile samples;
  samples.setup = poses.setup;
  samples.board = board;
  const auto save = [&] {
    write_record(record_file, record, camera.describe());
    if (!samples.samples.empty()) write_text_file(samples_file, samples_to_json(samples, o.out));
  };
  for (std::size_t i = 0; i < poses.poses.size(); ++i) {
    std::string what;
    if (const auto before = earlier_shot(record, i, o.out)) {
      samples.samples.push_back(*before);
      ++result.captured, ++result.resumed;
      what = "taken before";
    } else {
      rtde::RobotState now;
      if (!rtde.newest(now) && rtde.wait_newer(0, std::chrono::seconds(2)) == 0)
        throw Error("the robot at " + o.host + " sends no state (RTDE)");
      rtde.newest(now);
      const std::vector<JointMove> moves =
          capture_moves(arm, now.actual_q, poses.poses[i], checker, o.move);
      const JointMove& move = moves.back();
      nlohmann::json entry = {{"index", i}};
      if (!move.ok()) {
        entry["status"] = "skipped";
        entry["reason"] = move.problems.front();
        result.skipped.push_back({i, move.problems.front()});
        what = "skipped: " + move.problems.front();
      } else {
        const rtde::RobotState at =
            move_and_settle(rtde, o, joint_move_script(moves, o.move, "lightpaint_capture"));
        const Pose T = flange_pose(at);
        const Pose off = poses.poses[i].inverse() * T;
        const double mm = off.translation().norm() * 1000;
        const double deg = Eigen::AngleAxisd(off.linear()).angle() / kDeg;
        if (mm > o.reach_tolerance_mm || deg > o.reach_tolerance_deg) {
          entry["status"] = "skipped";
          entry["reason"] = format_text("the arm stopped %.1f mm, %.2f deg from the pose", mm, deg);
          result.skipped.push_back({i, entry["reason"].get<std::string>()});
          what = "skipped: " + entry["reason"].get<std::string>();
        } else {
          const std::string name = format_text("view%02zu", i + 1) + camera.extension();
          camera.shoot(o.out / name, {i, T});
          const URPose u = ur_from_pose(T);
          entry["status"] = "captured";
          entry["image"] = name;
          entry["robot_pose"] = std::vector<double>(u.begin(), u.end());
          SampleEntry e;
          e.robot_pose = u;
          e.image = o.out / name;
          samples.samples.push_back(e);
          ++result.captured;
          what = "captured " + name;
        }
      }
      if (record.entries.size() <= i) record.entries.resize(i + 1);
      record.entries[i] = entry;
      save();
    }
    if (o.progress) o.progress(i + 1, poses.poses.size(), what);
  }
  rtde.stop();
  save();
  if (result.captured < 3)
    throw InputError(format_text("only %zu of %zu poses could be captured (a calibration needs 3, "
                                 "20 for its best accuracy): ",
                                 result.captured, result.poses) +
                     (result.skipped.empty()
                          ? std::string("")
                          : "the first was skipped because " + result.skipped.front().reason));
  result.seconds = Seconds(Clock::now() - t0).count();
  return result;
}

nlohmann::json capture_json(const CaptureResult& r) {
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : r.skipped) skipped.push_back({{"index", s.index}, {"reason", s.reason}});
  return {{"poses", r.poses},   {"captured", r.captured},        {"resumed", r.resumed},
          {"skipped", skipped}, {"samples", r.samples.string()}, {"seconds", r.seconds}};
}

}  // namespace lightpaint
