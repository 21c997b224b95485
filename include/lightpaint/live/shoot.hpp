#pragma once
// A shoot in one go (lightpaint shoot, docs/live.md): the live display runs while the robot runs
// the sweep's program, the camera's shutter commands run at the lit part's edges, every pose and
// every frame is recorded, and everything stops on the operator's interrupt, a protective stop or a
// lost robot, with the shutter closed.
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/robot/rtde_protocol.hpp"
#include "lightpaint/robot/segment_stream.hpp"

namespace lightpaint {

struct ShootOptions {
  std::string host = "127.0.0.1";
  std::uint16_t rtde_port = 30004, script_port = 30002, dashboard_port = 29999;
  double frequency_hz = 500;  ///< RTDE rate (125 on a CB3: asked again at 125 when refused)
  std::string script;         ///< the URScript program (lightpaint program's)
  /// Shell commands (/bin/sh -c) for the camera: the first `shutter_lead` before the light
  /// begins (the display still dark, so that a shutter's lag does not cut the light's start; the
  /// time comes from the program's servo steps between its run-up and lit markers, or at the
  /// run-up's start when the program has none), the second when the lit part ends, or when the
  /// shoot is stopped after the first ran.
  std::string on_lit_start, on_lit_end;
  Seconds shutter_lead{1.0};
  Seconds start_timeout{15};  ///< the program must be running by then
  Seconds timeout{600};       ///< the whole program
  Seconds hook_timeout{120};  ///< after the sweep, how long the shutter commands may still run
  Seconds lost_after{2};      ///< the robot silent this long: the shoot is stopped
  LiveOptions live;           ///< its stop is the shoot's own (set `stop` below instead)
  const std::atomic<bool>* stop = nullptr;              ///< the operator's interrupt (Ctrl-C)
  std::function<void(const std::string&)> say;          ///< progress messages, one line each
  std::function<void(const LiveSummary&)> on_progress;  ///< about once a second
  /// A stream program's sender (lightpaint program --strategy stream): started before the
  /// program is sent; a stream that ran dry ends the shoot with its reason.
  SegmentStreamer* stream = nullptr;
};

struct HookRun {
  std::string event;  ///< lit-start or lit-end
  std::string command;
  double started_host_s = 0, ended_host_s = 0;
  int exit_status = -1;  ///< -1 while running, or killed at the end
};

enum class ShootEnd {
  finished,
  interrupted,
  protective_stop,
  robot_lost,
  timeout,
  hook_failed,
  stream_dry
};
const char* shoot_end_name(ShootEnd end);

struct ShootResult {
  ShootEnd end = ShootEnd::finished;
  std::string reason;  ///< what ended it and what to do, when not finished
  LiveSummary live;
  std::vector<FrameRecord> frames;       ///< the frame log
  std::vector<rtde::RobotState> states;  ///< every controller sample, in time order (pose log)
  std::vector<HookRun> hooks;
  std::vector<std::string> events;  ///< the program's and the gate's changes, timed
  double program_started_host_s = 0, lit_start_host_s = 0, lit_end_host_s = 0;
  std::string controller;              ///< its version
  std::optional<StreamReport> stream;  ///< a stream program's sender's report
};

/// Runs the shoot: connects (RTDE; throws Error when the robot cannot be reached, InputError for
/// a program that is not URScript), checks the arm is ready (powered, not in a safety stop, no
/// program running: InputError saying what to do), starts the live loop on `sink`, sends the
/// program, and returns when the program has ended and the shutter commands are done, or when
/// the shoot was stopped (the program stopped through the dashboard, the end command run).
ShootResult run_shoot(LiveLoop& loop, FrameSink& sink, const ShootOptions& options);

/// The shoot's folder (made if missing) for frames.csv, poses.csv, shoot.json and shown.png.
/// Throws InputError when one of them is already there (a previous shoot's files are kept) or the
/// folder cannot be made.
void make_shoot_folder(const std::filesystem::path& folder);

/// The time from a lightpaint program's run-up marker (register 24 = 1) to its lit marker (= 2):
/// its timing header, or (older servoj programs) the servoj steps between them; nothing for a
/// program without them (movep, a dry run).
std::optional<double> run_up_seconds(const std::string& script);

}  // namespace lightpaint
