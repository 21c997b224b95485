#pragma once
// Where the live loop's poses come from (docs/live.md): behind one interface, each sample stamped
// with the controller's time, and only the newest used. This file has the sources that follow a
// schedule known in advance: a replay of a recorded pose log, and the plan's own clock (the timed
// sweep `program` checks: rehearsing the display without a robot).
#include <optional>
#include <vector>

#include "lightpaint/live/predictor.hpp"
#include "lightpaint/robot/pose_log.hpp"

namespace lightpaint {

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  /// The newest sample available at `now_s` on the controller's clock, or nothing yet.
  virtual std::optional<LivePose> newest(double now_s) = 0;
};

/// Samples on a fixed schedule, in time order.
class ScheduledSource final : public PoseSource {
 public:
  explicit ScheduledSource(std::vector<LivePose> samples);
  std::optional<LivePose> newest(double now_s) override;
  double start() const { return samples_.front().t_s; }
  double end() const { return samples_.back().t_s; }
  std::size_t size() const { return samples_.size(); }
  const std::vector<LivePose>& samples() const { return samples_; }

 private:
  std::vector<LivePose> samples_;
  std::size_t next_ = 0;  // the first sample not yet due (now only moves forward)
};

/// A recorded pose log replayed: the arm running throughout, the program lit where the pose's
/// arc length on `path` lies in [lit_start_m, lit_end_m] (the log does not record the register).
ScheduledSource replay_source(const std::vector<LoggedPose>& log, const ToolPath& path,
                              double lit_start_m, double lit_end_m);

/// The plan's own clock without a robot: the display along `path` at `speed_m_s` from its start to
/// its end, sampled at `rate_hz`, lit over [lit_start_m, lit_end_m] (rehearsing the display).
ScheduledSource plan_speed_source(const ToolPath& path, double speed_m_s, double lit_start_m,
                                  double lit_end_m, double rate_hz = 500);

/// The plan's own clock: the timed sweep's samples (their lit flags are the program's).
ScheduledSource plan_clock_source(const Sweep& sweep);

}  // namespace lightpaint
