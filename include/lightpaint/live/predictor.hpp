#pragma once
// The live loop's prediction and safety gate (issue 15; docs/live.md): from the robot's newest
// measured display pose to the pose the display will have when the frame is lit, and whether it
// may be lit at all. On the plan, the measured pose is mapped to the plan's arc length and advanced
// by latency x measured speed along the path; off the plan, the pose is extrapolated with its
// velocity (and the display is dark). Fixed-size state: nothing is allocated per sample.
#include <array>
#include <cstddef>
#include <numbers>
#include <string>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/seconds.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

/// One pose of the stream, stamped by the controller.
struct LivePose {
  double t_s = 0;            ///< the controller's timestamp, s
  Pose T_base_tool;          ///< the display pose (the camera's in kinetic mode), measured
  bool program_lit = false;  ///< the program says lit (output_int_register_24 == 2)
  bool running = false;      ///< the arm is running: not stopped, paused or protective-stopped
};

struct PredictorOptions {
  double on_plan_m = 0.002;                     ///< the pose must be this near the plan's path...
  double on_plan_rad = std::numbers::pi / 180;  ///< ...and turned at most this
  Seconds max_age{0.012};       ///< the newest pose no older than this (6 periods at 500 Hz)
  Seconds speed_window{0.040};  ///< the speed is measured over the samples of this window
};

/// Why the display is lit or dark (each a distinct state, logged when it changes).
enum class GateState { lit, no_pose, not_running, program_dark, stale, off_plan };
const char* gate_state_name(GateState s);
/// The state as one word, as the frame log writes it ("lit", "no_pose", "stale", ...).
const char* gate_state_key(GateState s);

struct Prediction {
  GateState state = GateState::no_pose;
  bool lit() const { return state == GateState::lit; }
  std::string reason;                       ///< the state in words, with the figure that decided it
  double s_measured_m = 0;                  ///< arc length of the newest measured pose
  double s_predicted_m = 0;                 ///< where the display will be, on the path
  double speed_m_s = 0;                     ///< measured along the path
  double off_plan_m = 0, off_plan_rad = 0;  ///< the newest pose against the path's pose there
  bool on_plan = false;
  Pose T_predicted = Pose::Identity();  ///< on the path when on_plan; extrapolated otherwise
};

class PlanPredictor {
 public:
  PlanPredictor(ToolPath path, PredictorOptions options = {});
  /// Each new sample, in the controller's time order (an older or repeated one is ignored).
  void update(const LivePose& sample);
  /// Forget the stream (a reconnect): the speed is measured afresh.
  void reset();
  /// The display's pose `latency_s` after the newest sample, and the gate at controller time
  /// `now_s` (the staleness of the newest sample is judged against it).
  Prediction predict(double now_s, double latency_s) const;
  const ToolPath& path() const { return path_; }

 private:
  struct Entry {
    double t = 0, s = 0;
    Vec3d p = Vec3d::Zero();
  };
  static constexpr std::size_t kHistory = 64;
  ToolPath path_;
  PredictorOptions options_;
  std::array<Entry, kHistory> history_{};
  std::size_t count_ = 0, head_ = 0;  // head_: index of the newest entry
  LivePose newest_;
  double off_m_ = 0, off_rad_ = 0;
};

}  // namespace lightpaint
