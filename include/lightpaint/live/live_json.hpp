#pragma once
// The live layer's figures as JSON: what `lightpaint live --json` and `shoot --json` print, what
// shoot.json holds, and the status the operator page (src/live/pages/operator.html) reads. The
// key names are the files' and the page's contract: docs/live.md lists them.
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/shoot.hpp"
#include "lightpaint/live/window_display.hpp"
#include "lightpaint/robot/sweep_json.hpp"

namespace lightpaint {

/// {p50, p90, p99, max, count}.
nlohmann::json percentiles_json(const Percentiles& p);

/// The loop's summary: seconds, samples, pose_hz, frames, lit, dark, ..., ready_ms, photon_ms,
/// bytes_per_lit_frame, display_latency_ms, the light's displacement (null where not measured).
nlohmann::json live_summary_json(const LiveSummary& summary);

/// The summary for people: the poses, frames and their timing percentiles, the bytes per frame,
/// the light's displacement (`latency_measured`: the display latency was measured, not given).
std::string live_summary_text(const LiveSummary& summary, bool latency_measured);

/// The native window's figures: presents, missed_refreshes, refresh_hz, vsync, size, driver.
nlohmann::json window_json(const WindowFigures& figures);

/// What the operator page shows beside the loop's figures.
struct OperatorStatus {
  std::string state = "no_pose";  ///< "lit", "dark" or "no_pose"
  std::string reason;             ///< why it is dark
  std::string source;             ///< the pose stream's description
  std::string display;            ///< the display's description
  bool robot_connected = true;
  bool latency_measured = false;  ///< the display latency measured (auto), else given
};

/// The operator page's status: the summary's headline figures and the operator's status, one
/// object (its keys are what operator.html reads).
nlohmann::json operator_status_json(const LiveSummary& summary, const OperatorStatus& status);

/// A shoot's own figures: end, reason, controller, live (the summary), lit_start_s, lit_end_s and
/// lit_duration_s (from the program's start; null where it did not happen), hooks (each with its
/// lead before the light), events, samples.
nlohmann::json shoot_result_json(const ShootResult& result);
/// The shoot for people, from its result and shoot.json (`report`: the follow figures, the photo
/// of what was shown or why there is none) written in `folder`: how it ended, the live summary,
/// the shutter commands, the files, and a warning where the display stalled.
std::string shoot_summary_text(const ShootResult& result, const nlohmann::json& report,
                               bool latency_measured, const std::filesystem::path& folder);

}  // namespace lightpaint
