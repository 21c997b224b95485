// lightpaint program PLAN: the robot's URScript for a shoot, timed and checked against the arm.
#include <iostream>
#include <optional>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/scene_export.hpp"
#include "lightpaint/live/cell_export.hpp"
#include "lightpaint/live/rig.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/robot/sweep_json.hpp"
#include "lightpaint/robot/urscript.hpp"

namespace lightpaint::cli {
namespace {
namespace fs = std::filesystem;
struct ProgramArgs {
  std::string plan, robot, handeye, mount, camera_pose, obstacles;
  std::size_t viewpoint = 1;
  SweepFlags sweep;  // --slow and --servo-hz bound to sweep.o as well
  std::string strategy = "spline";
  double mount_mass_kg = 0.3;
  std::string stream_host = "127.0.0.1", export_file;
  std::uint16_t stream_port = 50002;
  std::string out = "sweep.script";
  bool dry_run = false, json = false;
};

std::string lower_extension_of(const std::string& name) {
  std::string e = fs::path(name).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

nlohmann::json figures_json(const Sweep& sw, const Script* script, const ProgramArgs& a) {
  nlohmann::json j = sweep_json(sw);
  j["plan"] = a.plan;
  j["strategy"] = a.strategy;
  j["dry_run"] = a.dry_run;
  j["clearance_required_mm"] = a.sweep.clearance_mm;
  j.update(script_json(script));
  if (script && script->payload_kg > 0) {
    j["payload_kg"] = script->payload_kg;
    j["payload_cog_mm"] = {script->payload_cog_m.x() * 1000, script->payload_cog_m.y() * 1000,
                           script->payload_cog_m.z() * 1000};
  }
  if (script) j["script"] = a.out;
  return j;
}

int run_program(const ProgramArgs& a) {
  const ScriptStrategy strategy = parse_strategy(a.strategy);
  if (!a.export_file.empty()) {
    check_export_path(a.export_file);
    if (lower_extension_of(a.export_file) != ".glb")
      throw InputError("--export " + a.export_file +
                       ": the rehearsal moves, so it is written as glTF: name it .glb");
  }
  RigSetup rig;
  rig.handeye = a.handeye;
  if (!a.mount.empty()) rig.T_ee_display = parse_pose_mm(a.mount, "--mount");
  if (!a.camera_pose.empty()) rig.T_base_camera = parse_pose_mm(a.camera_pose, "--camera-pose");
  rig.obstacles = a.obstacles;
  SweepOptions so = a.sweep.options();
  std::string robot = a.robot;
  const SweepInput in = program_input(a.plan, rig, a.viewpoint - 1, so, robot);
  const URArm& arm = ur_arm(robot);
  if (so.sample_hz < 0 || so.sample_hz > arm.controller_hz)
    throw InputError("--servo-hz must be at most the controller's " +
                     std::to_string(static_cast<int>(arm.controller_hz)) + " Hz");
  const Sweep sw = plan_robot_sweep(arm, in, so);
  if (!sw.problems.empty()) {
    if (a.json) print_json(figures_json(sw, nullptr, a));
    require_feasible(sw);  // throws: exit 2, nothing written
  }
  ScriptOptions sco;
  sco.strategy = strategy;
  sco.dry_run = a.dry_run;
  sco.payload = tool_payload(in, a.mount_mass_kg);
  const fs::path segments = fs::path(a.out).string() + ".segments.csv";
  sco.stream_host = a.stream_host;
  sco.stream_port = a.stream_port;
  sco.stream_segments_name = segments.filename().string();
  const Script script = write_urscript(sw, sco);
  if (strategy == ScriptStrategy::stream) {
    check_output_folder(a.out);
    write_text_file(segments, stream_segments_csv(script.stream_segments));
  }
  write_text_file(a.out, script.text);
  std::optional<CellExport> exported;
  std::string export_warning;
  if (!a.export_file.empty()) {
    exported = export_cell(a.plan, sw, in, so, data_dir() + "/ur", export_warning);
    write_scene(a.export_file, exported->scene);
    if (!export_warning.empty()) std::cerr << "warning: " << export_warning << "\n";
  }
  if (script.motion_commands > kManyMotionCommands)
    std::cerr << many_motion_commands_warning(a.out, script.motion_commands) << "\n";
  if (a.json) {
    nlohmann::json j = figures_json(sw, &script, a);
    if (exported)
      j["export"] = {{"file", a.export_file},
                     {"keyframes", exported->keyframes},
                     {"duration_s", exported->duration_s},
                     {"warning", export_warning}};
    return print_json(j);
  }
  std::cout << "wrote " << a.out << ": " << script_summary_text(script) << " for a " << arm.name
            << (a.dry_run ? " (dry run, display dark)" : "") << "\n";
  std::printf(
      "payload: %.2f kg (%s %.2f kg + mount %.2f kg, --mount-mass-kg), centre of gravity "
      "%.0f, %.0f, %.0f mm from the flange\n",
      sco.payload->mass_kg, in.mode == SweepMode::kinetic ? "camera" : in.display.name.c_str(),
      sco.payload->mass_kg - a.mount_mass_kg, a.mount_mass_kg, sco.payload->cog_m.x() * 1000,
      sco.payload->cog_m.y() * 1000, sco.payload->cog_m.z() * 1000);
  if (exported)
    std::printf(
        "exported the cell to %s: %zu keyframes over %.2f s (the approach from where the "
        "arm stands not included)\n",
        a.export_file.c_str(), exported->keyframes, exported->duration_s);
  std::cout << sweep_summary_text(sw, so.clearance_m);
  return 0;
}
}  // namespace

void add_program(CLI::App& app, Action& run) {
  auto a = std::make_shared<ProgramArgs>();
  CLI::App* cmd = app.add_subcommand(
      "program", "Write the robot's URScript for a plan, checked against the arm's limits");
  cmd->add_option("PLAN", a->plan,
                  "plan.json (lightpaint plan) or kinetic.json (lightpaint kinetic)")
      ->required();
  cmd->add_option(
      "--robot", a->robot,
      "ur3, ur5, ur10, ur3e, ur5e, ur10e, ur16e (default: ur10, or the kinetic file's)");
  cmd->add_option("--viewpoint", a->viewpoint, "a kinetic file's viewpoint, from 1")
      ->check(in_range(1, 12));
  cmd->add_option("--handeye", a->handeye, "handeye.json from lightpaint calibrate hand-eye");
  cmd->add_option("--mount", a->mount,
                  "instead of --handeye: T_ee_display as x,y,z (mm),rx,ry,rz (rad)");
  cmd->add_option("--camera-pose", a->camera_pose,
                  "light painting: where the camera stands (T_base_camera, x,y,z mm,rx,ry,rz "
                  "rad; it and its tripod are kept clear of)");
  add_sweep_flags(cmd, a->sweep,
                  "lit duration in seconds (default: the plan's speed, or the kinetic file's)");
  cmd->add_option(
      "--strategy", a->strategy,
      "spline (default: the joints as quintic segments the controller plays with speedj), "
      "stream (a fixed control script fed the segments over a socket by robot run; writes "
      "OUT.segments.csv beside it), "
      "servoj (one line per controller period: too long for real controllers above ~1,000 "
      "lines) or movep (constant tool speed, blended waypoints)");
  cmd->add_option("--export", a->export_file,
                  "also write the rehearsal as an animated glTF (.glb): the arm, the display and "
                  "its light, the camera, the obstacles, the model, at the program's speed");
  cmd->add_option("--stream-host", a->stream_host,
                  "stream: this computer's address as the robot sees it (the control script "
                  "connects back to it)");
  cmd->add_option("--stream-port", a->stream_port, "stream: the port it connects back to")
      ->check(port_number());
  cmd->add_option("--mount-mass-kg", a->mount_mass_kg,
                  "the mount's mass, added to the display's (camera's) for set_payload")
      ->check(in_range(0, 100));
  cmd->add_flag("--dry-run", a->dry_run, "sweep with the display dark (register 24 = 3)");
  cmd->add_option("--slow", a->sweep.o.slow_factor,
                  "sweep slower: every speed times this, in (0, 1]")
      ->check(in_range(0, 1, true));
  cmd->add_option("--servo-hz", a->sweep.o.sample_hz,
                  "servoj rate (default: the controller's 125/500 Hz)")
      ->default_str("");
  cmd->add_option("--obstacles", a->obstacles,
                  "obstacles.json: boxes in the base frame to keep clear of (docs/robot.md)");
  cmd->add_option("--out", a->out, "URScript file to write");
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, &run] { run = [a] { return run_program(*a); }; });
}

}  // namespace lightpaint::cli
