#pragma once
// The live loop (issue 15, docs/live.md): each new pose of the stream -> the pose the display will
// have when the frame is lit -> the safety gate -> the frame (render layer, as vector data) -> the
// display sink. Every frame is logged with its times; the summary has the figures of the run.
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/seconds.hpp"
#include "lightpaint/core/station.hpp"
#include "lightpaint/live/predictor.hpp"
#include "lightpaint/live/stream.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/exposure.hpp"
#include "lightpaint/render/frame.hpp"

namespace lightpaint {

class ModelView;

/// What a display sink reports about a frame, on this computer's clock.
struct SinkReport {
  enum Kind { sent, presented };
  std::uint64_t sequence = 0;
  Kind kind = sent;
  double host_s = 0;
};

/// Where frames go: a browser page, a window, or a simulated display.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// The newest frame's message (copied; it replaces one not yet sent). Never blocks.
  virtual void publish(std::uint64_t sequence, const std::vector<std::uint8_t>& message) = 0;
  /// Moves the reports since the last call into `out` (appended).
  virtual void take_reports(std::vector<SinkReport>& out) = 0;
  /// A display is there to show frames.
  virtual bool connected() const = 0;
  virtual std::string describe() const = 0;
};

/// A display without a screen, for tests and benchmarks: it refreshes at `refresh_hz`, and at each
/// refresh shows the newest frame published at least `transport` before (as a display fed over a
/// link of that delay would).
class SimulatedDisplay final : public FrameSink {
 public:
  explicit SimulatedDisplay(double refresh_hz = 60, Seconds transport = Seconds(0.002));
  ~SimulatedDisplay() override;
  void publish(std::uint64_t sequence, const std::vector<std::uint8_t>& message) override;
  void take_reports(std::vector<SinkReport>& out) override;
  bool connected() const override { return true; }
  std::string describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The scene the loop paints: the plan's model (scaled, model frame), display and stations.
struct LiveScene {
  const Mesh* model = nullptr;
  DisplayModel display;
  std::vector<Station> stations;
  Pose T_base_model = Pose::Identity();
  FrameOptions frame;
  PredictorOptions predictor;
  const ModelView* occlusion = nullptr;  ///< draw only what this camera sees (optional)
  /// Kinetic photography (the camera on the robot, the display fixed): the stream's poses are
  /// the camera's, the path is the camera's (kinetic_camera_path), and the frame shown is the
  /// contour of the display pose the camera's pose stands for (kinetic_content_pose).
  struct Kinetic {
    Pose T_base_display_fixed = Pose::Identity();
    Pose T_base_camera_virtual = Pose::Identity();
  };
  std::optional<Kinetic> kinetic;
};

/// `frame` as a plan's frames are drawn: view-compensated when `compensate` (unset: when the
/// camera is known) for the camera at `T_base_camera` (a calibrated one: where it stands) or else
/// the one the plan was made for (plan --view, --camera-pose), else with `uniform_brightness`
/// dimmed by the local spacing against the plan's largest. Throws InputError for compensation
/// asked without a camera.
FrameOptions plan_frame_options(const PlanFile& plan, const Mesh& model,
                                const DisplayModel& display, FrameOptions frame,
                                bool uniform_brightness, std::optional<bool> compensate = {},
                                const std::optional<Pose>& T_base_camera = {});

/// The scene of a plan: its model (`model`, in metres: the file's coordinates times plan.scale,
/// which must outlive the scene), display, stations and placement, drawn with `frame` as
/// plan_frame_options() sets it.
LiveScene plan_scene(const PlanFile& plan, const Mesh& model, const FrameOptions& frame = {},
                     bool uniform_brightness = false, std::optional<bool> compensate = {},
                     const std::optional<Pose>& T_base_camera = {});

struct LiveOptions {
  /// From the moment a frame is ready to the moment it is lit (transport, the page, scan-out):
  /// given, or measured from the sink's presentation reports when auto_latency.
  Seconds display_latency{0.025};
  bool auto_latency = false;
  bool predict = true;  ///< false: show the measured pose as it is (for comparison)
  Seconds duration{0};  ///< stop after this long (0: when the stream ends, or on stop)
  /// Without a new sample, the gate is judged again at least this often (a stream that stops
  /// blanks the display within this).
  Seconds idle{1.0 / 120};
  std::size_t expected_frames = 0;  ///< the frame log is reserved for this many
  /// Run the loop's thread at a real-time priority (SCHED_FIFO) where the system allows it
  /// (root, CAP_SYS_NICE or an rtprio limit): it then wakes on time under load.
  bool realtime = true;
  const std::atomic<bool>* stop = nullptr;
  /// Each change of the gate's state, with its reason (host time, state, reason).
  std::function<void(double, GateState, const std::string&)> on_state;
  /// Called about once a second with the summary so far (progress, the operator page).
  std::function<void(const struct LiveSummary&)> on_progress;
};

/// One frame of the loop (times on this computer's clock, s; NaN where there is none).
struct FrameRecord {
  std::uint64_t sequence = 0;
  double pose_t_s = 0;  ///< the controller's timestamp of the pose it was made from
  double measured_host_s = 0, arrival_host_s = 0, ready_host_s = 0;
  double sent_host_s = std::numeric_limits<double>::quiet_NaN();
  double presented_host_s = std::numeric_limits<double>::quiet_NaN();
  GateState state = GateState::no_pose;
  double s_measured_m = 0, s_predicted_m = 0, speed_m_s = 0;
  double horizon_s = 0;  ///< how far ahead of the pose's measurement it predicted
  Pose T_measured = Pose::Identity(), T_predicted = Pose::Identity();  ///< base frame
  std::uint32_t crossings = 0;  ///< triangles the display's plane cut
  std::uint32_t bytes = 0;
  /// Where the display truly was when the frame was presented (a scheduled stream knows).
  double s_true_m = std::numeric_limits<double>::quiet_NaN();
};

struct Percentiles {
  double p50 = 0, p90 = 0, p99 = 0, max = 0;
  std::size_t count = 0;
};
Percentiles percentiles(std::vector<double> values);

struct LiveSummary {
  double seconds = 0;
  std::size_t samples = 0;  ///< new poses taken from the stream
  std::size_t frames = 0, lit = 0, dark = 0;
  std::size_t sent = 0, presented = 0;
  std::size_t superseded = 0;  ///< replaced by a newer frame before the sink sent them
  /// Lit frames presented later than predicted by more than half a refresh (16.7 ms at 60 Hz).
  std::size_t late = 0;
  Percentiles ready_ms;           ///< pose arrival -> frame ready to send (slice, draw, encode)
  Percentiles photon_ms;          ///< pose measured -> frame presented (pose-to-photon), lit frames
  Percentiles bytes;              ///< per lit frame sent
  double display_latency_ms = 0;  ///< the last estimate used (ready -> presented)
  /// How long a frame stays on the display (the median interval between presentations); the
  /// prediction aims at the middle of it.
  double hold_ms = 0;
  /// With a known truth: how far the light lands from where it should, along the path, for lit
  /// presented frames: |predicted - true| and, for comparison, |measured - true|.
  double mean_displacement_mm = std::numeric_limits<double>::quiet_NaN();
  double max_displacement_mm = std::numeric_limits<double>::quiet_NaN();
  double mean_uncompensated_mm = std::numeric_limits<double>::quiet_NaN();
  std::size_t state_changes = 0;
  bool realtime = false;  ///< the loop ran at a real-time priority
  /// Waits that returned more than 4 ms after their deadline (the computer held the loop up:
  /// the gate could not act on time), and the latest.
  std::size_t late_wakes = 0;
  double max_late_wake_ms = 0;
  std::size_t stale_lit = 0;  ///< lit frames made from a pose older than the gate allows (0)
};

/// What a frame log says the display showed, for the photo of it (ExposureOptions::shown and
/// pose_log; preview --frame-log).
struct ShownSweep {
  std::vector<ShownFrame>
      frames;                    ///< the lit frames shown, in time order, on this computer's clock
  std::vector<TimedPose> poses;  ///< the measured display poses (model frame), the same clock
  std::size_t lit_logged = 0;    ///< lit frames in the log
  std::size_t never_shown = 0;   ///< of those, replaced by a newer one before they were shown
  /// Timed by their sending (plus the median delay): from a sink that reports no presentations.
  std::size_t presented_estimated = 0;
  /// Lit frames the display kept for more than 1.5 refreshes (a page or a window that stalled:
  /// a bright line in the photo and a gap after it), and the longest time one was kept.
  std::size_t long_holds = 0;
  double refresh_s = 0, longest_hold_s = 0;
};

class LiveLoop {
 public:
  explicit LiveLoop(const LiveScene& scene);
  /// Runs until the stream ends, the duration passes or *options.stop is set.
  LiveSummary run(PoseStream& stream, FrameSink& sink, const LiveOptions& options);
  const std::vector<FrameRecord>& records() const { return records_; }
  /// The frames a log (of this scene's loop) says were shown: each lit from its presentation to
  /// the next frame's, drawn for its predicted pose with the neighbours the loop drew it with.
  /// Throws InputError for a log without measured poses.
  ShownSweep shown_frames(const std::vector<FrameRecord>& log) const;
  const ToolPath& path() const { return path_; }
  /// The lit part of the path (arc lengths).
  double lit_start() const { return lit_start_; }
  double lit_end() const { return lit_end_; }

 private:
  LiveScene scene_;
  ToolPath path_;
  // The frame's content (a display pose in the model frame) for a tool pose of the path.
  Pose content(const Pose& T_base_tool) const;
  // One frame: drawn for the prediction (dark when the gate is closed), encoded into `message`.
  FrameRecord make_frame(std::uint64_t sequence, const Prediction& p,
                         const std::optional<StreamSample>& newest, double now, double horizon_s,
                         VectorFrame& frame, std::vector<std::uint8_t>& message, LiveSummary& sum);
  void final_figures(const PoseStream& stream, bool predict, double hold_s, LiveSummary& sum);
  double lit_start_ = 0, lit_end_ = 0, spacing_ = 0;
  FrameRenderer renderer_;
  std::vector<FrameRecord> records_;
};

/// The frame log (CSV, one row per frame; docs/live.md lists the columns). Written atomically.
void write_frame_log(const std::string& path, const std::vector<FrameRecord>& records);
/// Reads a frame log back (preview --frame-log). Throws InputError naming the line.
std::vector<FrameRecord> read_frame_log(const std::string& path);

}  // namespace lightpaint
