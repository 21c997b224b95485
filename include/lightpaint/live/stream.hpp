#pragma once
// The live loop's pose input in real time (docs/live.md): a stream that waits for the controller's
// next sample and says when, on this computer's clock, each sample was measured and arrived. The
// RTDE stream (a real arm or lightpaint sim-robot) and a scheduled stream (a replayed pose log or
// the plan's clock, played in real time, with injected delay, jitter and drops for tests).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/core/seconds.hpp"
#include "lightpaint/live/pose_source.hpp"
#include "lightpaint/robot/rtde_client.hpp"

namespace lightpaint {

/// Seconds on this computer's steady clock (the live loop's clock for everything it logs).
double host_now_s();

struct StreamSample {
  LivePose sample;             ///< stamped by the controller
  double measured_host_s = 0;  ///< the controller's timestamp on this computer's clock
  double arrival_host_s = 0;   ///< when it was received here
  std::uint64_t sequence = 0;  ///< counts samples received (1 = the first)
};

class PoseStream {
 public:
  virtual ~PoseStream() = default;
  /// Waits until a sample newer than `after` (a sequence) has arrived, at most until
  /// `deadline_host_s`; returns the newest one, or nothing when none came.
  virtual std::optional<StreamSample> wait_newer(std::uint64_t after, double deadline_host_s) = 0;
  /// The controller's clock at this computer's time `host_s` (for judging a sample's age).
  virtual double controller_time(double host_s) const = 0;
  /// False while the stream is down (a dropped connection, before the first sample).
  virtual bool connected() const = 0;
  /// The display's true pose at this computer's time `host_s`, where known (a scheduled stream
  /// knows it), for measuring how far the light lands from where it should.
  virtual std::optional<LivePose> truth(double /*host_s*/) const { return std::nullopt; }
  /// Whether the whole stream has been played (a scheduled one); an RTDE stream never ends.
  virtual bool finished(double /*host_s*/) const { return false; }
  virtual std::string describe() const = 0;
};

struct ScheduledStreamOptions {
  Seconds delay{0};      ///< every sample arrives this much after it was measured
  Seconds jitter{0};     ///< plus a uniform random delay up to this
  double drop_rate = 0;  ///< the probability that a sample never arrives
  unsigned seed = 1;
  double start_host_s = 0;  ///< when the first sample is measured (0: at construction)
  std::string description = "scheduled";
};

/// A ScheduledSource's samples played in real time: sample i is measured at start + (t_i - t_0)
/// and arrives delay (+ jitter) later, unless dropped. Its clock mapping is exact (it knows the
/// schedule), so an injected delay is latency the loop has to predict across.
class ScheduledStream final : public PoseStream {
 public:
  ScheduledStream(ScheduledSource source, ScheduledStreamOptions options = {});
  std::optional<StreamSample> wait_newer(std::uint64_t after, double deadline_host_s) override;
  double controller_time(double host_s) const override;
  bool connected() const override { return true; }
  std::optional<LivePose> truth(double host_s) const override;
  bool finished(double host_s) const override;
  std::string describe() const override { return options_.description; }

 private:
  ScheduledStreamOptions options_;
  std::vector<LivePose> samples_;
  std::vector<double> arrival_;          // host s; infinity when dropped
  std::vector<std::size_t> by_arrival_;  // sample indices in arrival order
  double start_host_ = 0, t0_ = 0;
  std::size_t next_ = 0;               // into by_arrival_
  std::optional<std::size_t> newest_;  // the newest (by controller time) arrived sample
  std::uint64_t sequence_ = 0;
};

/// The robot's pose stream over RTDE. The display pose is actual_TCP_pose (the program sets the
/// TCP to the display; the camera in kinetic mode), lit is output_int_register_24 == 2, running is
/// robot mode RUNNING, program PLAYING and safety NORMAL. The controller's clock is mapped to this
/// computer's by the smallest (arrival - timestamp) seen: exact up to the fastest transit.
class RtdeStream final : public PoseStream {
 public:
  /// Connects (RtdeClient::start: throws as it does). `keep` samples are kept for drain().
  RtdeStream(const std::string& host, std::uint16_t port, double frequency_hz,
             std::size_t keep = 1024);
  ~RtdeStream() override;
  std::optional<StreamSample> wait_newer(std::uint64_t after, double deadline_host_s) override;
  double controller_time(double host_s) const override { return host_s - offset_s_; }
  bool connected() const override { return client_->connected(); }
  std::string describe() const override;
  const RtdeClient& client() const { return *client_; }
  /// Every sample received since the last call (the pose log of a shoot), appended to `out`.
  std::size_t drain(std::vector<rtde::RobotState>& out) { return client_->drain(out); }

 private:
  std::unique_ptr<RtdeClient> client_;
  double offset_s_ = std::numeric_limits<double>::infinity();  // host - controller
  std::uint64_t last_seen_ = 0;
};

/// An RtdeStream at `frequency_hz`, or at 125 Hz when the controller refuses that rate (a CB3),
/// saying so through `note`. Throws as RtdeStream's constructor does otherwise.
std::unique_ptr<RtdeStream> connect_rtde_stream(
    const std::string& host, std::uint16_t port, double frequency_hz, std::size_t keep,
    const std::function<void(const std::string&)>& note);

/// The RTDE outputs the live loop reads.
std::vector<std::string> live_rtde_outputs();

}  // namespace lightpaint
