#pragma once
// Recording the arm's pose stream (lightpaint robot record and robot run): the samples as the
// controller sent them, in time order, for a pose log (pose_log.hpp) or follow_figures.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lightpaint/core/seconds.hpp"
#include "lightpaint/robot/rtde_client.hpp"
#include "lightpaint/robot/segment_stream.hpp"

namespace lightpaint {

/// Reads `client`'s stream (started) until `duration` has passed (zero: until `stop`), then stops
/// it; `progress(elapsed_s)` every 20 ms. The samples in timestamp order; with `sweep_only`, only
/// those a lightpaint program marked as its sweep (register 24 not idle). Throws Error when none
/// were received.
std::vector<rtde::RobotState> record_poses(RtdeClient& client, Seconds duration,
                                           const std::atomic<bool>& stop, bool sweep_only = false,
                                           const std::function<void(double)>& progress = {});

struct ProgramRunOptions {
  std::string host;                         ///< the controller
  std::uint16_t script_port = 30002;        ///< its secondary interface
  std::uint16_t dashboard_port = 29999;     ///< to stop the program
  Seconds timeout{600};                     ///< the program is stopped if it runs longer
  Seconds start_timeout{20};                ///< ... or has not started (compiled) by then
  const std::atomic<bool>* stop = nullptr;  ///< set (Ctrl-C): the program is stopped
  std::function<void()> progress;           ///< every 20 ms
  /// A stream program's sender (segment_stream.hpp): started before the program is sent.
  SegmentStreamer* stream = nullptr;
};

/// Checks that the controller is in remote control (require_remote_control), sends `script`
/// (URScript) to the controller and records `client`'s stream (started) until the
/// program has run and stopped. The sweep's samples (register 24 not idle) in time order. Throws
/// Error, having stopped the program through the dashboard where it still runs, when it is
/// interrupted, runs past the timeout, or the arm goes into a protective stop; and when the
/// program never reported a sweep.
std::vector<rtde::RobotState> run_program_recorded(RtdeClient& client, const std::string& script,
                                                   const ProgramRunOptions& options);

/// Samples whose register 24 says lit.
std::size_t lit_samples(const std::vector<rtde::RobotState>& samples);

}  // namespace lightpaint
