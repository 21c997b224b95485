#pragma once
// A plan ready to be shown live (lightpaint live and shoot, docs/live.md): the plan and its model
// loaded, its scene (light painting, or kinetic photography with a camera-on-robot calibration),
// the loop, and the display it draws on (a browser page, a window on this computer's screen, or
// a simulated display for rehearsals).
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lightpaint/io/model.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/stream.hpp"
#include "lightpaint/live/web_display.hpp"
#include "lightpaint/live/window_display.hpp"
#include "lightpaint/planning/plan_file.hpp"

namespace lightpaint {

enum class LiveDisplayKind { web, window, simulated };
/// "web", "window" or "none" (simulated); throws InputError otherwise.
LiveDisplayKind parse_live_display(const std::string& name);

struct LiveSessionOptions {
  /// plan.json, or kinetic.json (lightpaint kinetic: kinetic photography with its rig and the
  /// virtual camera of viewpoint `viewpoint`, 0-based).
  std::filesystem::path plan;
  std::size_t viewpoint = 0;
  FrameOptions frame;  ///< how the frames are drawn (mode, colour, line width)
  bool uniform_brightness = false;
  std::optional<bool> view_compensation;  ///< plan_frame_options(): unset, the plan's camera
  /// handeye.json, optional: a display-on-robot calibration (its camera is recorded and the
  /// frames are view-compensated for it). Kinetic photography takes a kinetic file as `plan`.
  std::filesystem::path handeye;
  LiveDisplayKind display = LiveDisplayKind::web;
  WebDisplayOptions web;
  WindowDisplayOptions window;
  double simulated_refresh_hz = 60;  ///< the simulated display's
};

/// What a live run shows, and where. Not movable: the loop refers to the scene, the scene to
/// the model.
struct LiveSession {
  std::filesystem::path plan_path;
  PlanFile plan;
  LoadedModel loaded;  ///< in metres (the file's coordinates times plan.scale)
  LiveScene scene;
  std::optional<LiveLoop> loop;
  std::unique_ptr<FrameSink> sink;
  WebDisplay* web = nullptr;          ///< the sink, when it is a browser page
  WindowDisplay* window = nullptr;    ///< the sink, when it is a window
  std::optional<Pose> T_base_camera;  ///< a camera-fixed calibration's camera (the real one)

  /// Waits up to `timeout` for the display page to connect and be armed (at once without a
  /// page); false when `stop` was set first. Throws Error after the timeout, saying what to do.
  bool wait_for_display(Seconds timeout, const std::atomic<bool>& stop) const;
  /// The run's description for its JSON: display (the sink's), mode (light_painting or
  /// kinetic), window (its figures, with a window).
  nlohmann::json describe_json() const;
  /// How the arm followed the plan over the lit part, from a shoot's recorded samples (the
  /// recorded TCP is the display, or in kinetic mode the camera); nothing without samples.
  std::optional<FollowFigures> follow(const std::vector<rtde::RobotState>& samples) const;
  /// With a web page: wraps `options`' on_state and on_progress (each still called) so that the
  /// operator page shows the loop's figures, the gate's state and why it is dark, the poses'
  /// `source` and whether it is `connected`. Nothing without a page.
  void feed_operator_page(LiveOptions& options, const std::string& source,
                          std::function<bool()> connected);

 private:
  std::string gate_state_ = "no_pose", dark_reason_;
};

/// Loads the plan and its model, makes the scene and the loop, opens the display (a web page's
/// server listens when this returns). Throws InputError for a bad plan, kinetic file, model or
/// calibration, a camera-on-robot calibration with a plan (kinetic_first()); Error when
/// the display cannot be opened (a port in use, no screen).
std::unique_ptr<LiveSession> open_live_session(const LiveSessionOptions& options);

/// Where a rehearsal's poses come from without a robot: a recorded pose log replayed in real time
/// (`replay`), or else the plan's own clock at `rate_hz`, with the delays, jitter and losses
/// `faults` injects. Throws InputError for a plan without a speed or a rate outside 1-10000 Hz.
std::unique_ptr<PoseStream> rehearsal_stream(const LiveSession& session,
                                             const std::vector<LoggedPose>& replay, double rate_hz,
                                             ScheduledStreamOptions faults);

}  // namespace lightpaint
