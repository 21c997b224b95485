#include "lightpaint/live/live_json.hpp"

#include <cmath>

#include "lightpaint/core/text.hpp"

namespace lightpaint {
namespace {

nlohmann::json number_or_null(double v) {
  return std::isnan(v) ? nlohmann::json() : nlohmann::json(v);
}

double pose_hz(const LiveSummary& s) {
  return s.seconds > 0 ? static_cast<double>(s.samples) / s.seconds : 0;
}

}  // namespace

nlohmann::json percentiles_json(const Percentiles& p) {
  return {{"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}, {"count", p.count}};
}

nlohmann::json live_summary_json(const LiveSummary& s) {
  return {{"seconds", s.seconds},
          {"samples", s.samples},
          {"pose_hz", pose_hz(s)},
          {"frames", s.frames},
          {"lit", s.lit},
          {"dark", s.dark},
          {"sent", s.sent},
          {"presented", s.presented},
          {"superseded", s.superseded},
          {"late", s.late},
          {"stale_lit", s.stale_lit},
          {"state_changes", s.state_changes},
          {"realtime_priority", s.realtime},
          {"late_wakes", s.late_wakes},
          {"max_late_wake_ms", s.max_late_wake_ms},
          {"ready_ms", percentiles_json(s.ready_ms)},
          {"photon_ms", percentiles_json(s.photon_ms)},
          {"bytes_per_lit_frame", percentiles_json(s.bytes)},
          {"display_latency_ms", s.display_latency_ms},
          {"hold_ms", s.hold_ms},
          {"mean_displacement_mm", number_or_null(s.mean_displacement_mm)},
          {"max_displacement_mm", number_or_null(s.max_displacement_mm)},
          {"mean_uncompensated_mm", number_or_null(s.mean_uncompensated_mm)}};
}

nlohmann::json window_json(const WindowFigures& wf) {
  return {{"presents", wf.presents},     {"missed_refreshes", wf.missed_refreshes},
          {"refresh_hz", wf.refresh_hz}, {"vsync", wf.vsync},
          {"width_px", wf.width},        {"height_px", wf.height},
          {"driver", wf.driver}};
}

nlohmann::json operator_status_json(const LiveSummary& s, const OperatorStatus& status) {
  return {{"source", status.source},
          {"robot_connected", status.robot_connected},
          {"display", status.display},
          {"latency_mode", status.latency_measured ? "measured" : "given"},
          {"pose_hz", pose_hz(s)},
          {"frames", s.frames},
          {"lit", s.lit},
          {"dark", s.dark},
          {"late", s.late},
          {"presented", s.presented},
          {"superseded", s.superseded},
          {"display_latency_ms", s.display_latency_ms},
          {"state", status.state},
          {"reason", status.reason},
          {"ready_p50_ms", s.ready_ms.p50},
          {"ready_p99_ms", s.ready_ms.p99},
          {"photon_p50_ms", s.photon_ms.p50},
          {"photon_p99_ms", s.photon_ms.p99},
          {"bytes_p50", s.bytes.p50},
          {"seconds", s.seconds}};
}

nlohmann::json shoot_result_json(const ShootResult& r) {
  nlohmann::json j;
  j["end"] = shoot_end_name(r.end);
  j["reason"] = r.reason;
  j["controller"] = r.controller;
  j["live"] = live_summary_json(r.live);
  if (r.stream)
    j["stream"] = {{"segments", r.stream->segments},
                   {"sent", r.stream->sent},
                   {"ended", r.stream->ended},
                   {"message", r.stream->message},
                   {"min_buffer_ms", r.stream->min_buffer_s * 1000}};
  auto since = [&](double t) {
    return t > 0 && r.program_started_host_s > 0 ? nlohmann::json(t - r.program_started_host_s)
                                                 : nlohmann::json();
  };
  j["lit_start_s"] = since(r.lit_start_host_s);
  j["lit_end_s"] = since(r.lit_end_host_s);
  j["lit_duration_s"] = r.lit_end_host_s > r.lit_start_host_s
                            ? nlohmann::json(r.lit_end_host_s - r.lit_start_host_s)
                            : nlohmann::json();
  nlohmann::json hooks = nlohmann::json::array();
  for (const HookRun& h : r.hooks)
    hooks.push_back({{"event", h.event},
                     {"command", h.command},
                     {"started_s", since(h.started_host_s)},
                     {"seconds", h.ended_host_s > 0 ? h.ended_host_s - h.started_host_s : -1.0},
                     {"exit_status", h.exit_status},
                     // How long the shutter had between the command's start and the light.
                     {"lead_s", r.lit_start_host_s > 0 && h.event == "lit-start"
                                    ? nlohmann::json(r.lit_start_host_s - h.started_host_s)
                                    : nlohmann::json()}});
  j["hooks"] = hooks;
  j["events"] = r.events;
  j["samples"] = r.states.size();
  return j;
}

std::string live_summary_text(const LiveSummary& sum, bool auto_latency) {
  std::string s = format_text(
      "live: %.1f s, %zu poses, %zu frames (%zu lit, %zu dark), %zu presented, %zu late\n"
      "  pose -> frame ready: %.2f ms p50, %.2f ms p99, %.2f ms max\n"
      "  pose -> photon: %.1f ms p50, %.1f ms p99 (display latency %.1f ms, %s)\n"
      "  bytes per lit frame: %.0f median, %.0f max\n",
      sum.seconds, sum.samples, sum.frames, sum.lit, sum.dark, sum.presented, sum.late,
      sum.ready_ms.p50, sum.ready_ms.p99, sum.ready_ms.max, sum.photon_ms.p50, sum.photon_ms.p99,
      sum.display_latency_ms, auto_latency ? "measured" : "given", sum.bytes.p50, sum.bytes.max);
  if (!std::isnan(sum.mean_displacement_mm))
    s += format_text(
        "  light displaced along the path: %.3f mm mean, %.3f mm max (%.3f mm without "
        "prediction)\n",
        sum.mean_displacement_mm, sum.max_displacement_mm, sum.mean_uncompensated_mm);
  return s;
}

std::string shoot_summary_text(const ShootResult& r, const nlohmann::json& j, bool auto_latency,
                               const std::filesystem::path& dir) {
  std::string s = format_text("shoot %s%s%s\n", shoot_end_name(r.end), r.reason.empty() ? "" : ": ",
                              r.reason.c_str());
  s += live_summary_text(r.live, auto_latency);
  if (j.contains("follow"))
    s += format_text("  the arm followed the plan within %.3f mm (mean %.3f mm)\n",
                     j["follow"]["max_mm"].get<double>(), j["follow"]["mean_mm"].get<double>());
  for (const HookRun& h : r.hooks)
    s += format_text("  --on-%s: exit status %d after %.2f s\n", h.event.c_str(), h.exit_status,
                     h.ended_host_s - h.started_host_s);
  const nlohmann::json& pv = j["preview"];
  s += format_text("  wrote %s/frames.csv, poses.csv, shoot.json%s\n", dir.c_str(),
                   pv.contains("skipped") ? "" : ", shown.png");
  if (pv.contains("skipped"))
    s +=
        format_text("  no photo of what was shown: %s\n", pv["skipped"].get<std::string>().c_str());
  if (!pv.contains("shown")) return s;
  s += format_text(
      "  the photo of what was shown: %zu frames, light %.3f mm from its place, coverage %.3f\n",
      pv["frames"].get<std::size_t>(), pv["mean_displacement_mm"].get<double>(),
      pv["coverage"].get<double>());
  if (pv["shown"]["long_holds"].get<std::size_t>() > 0)
    s += format_text(
        "  warning: %zu lit frames stayed up longer than 1.5 refreshes (up to %.0f ms): the "
        "display stalled; look at %s for bright lines and gaps\n",
        pv["shown"]["long_holds"].get<std::size_t>(), pv["shown"]["longest_hold_ms"].get<double>(),
        (dir / "shown.png").c_str());
  return s;
}

}  // namespace lightpaint
