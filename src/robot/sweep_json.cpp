#include "lightpaint/robot/sweep_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "lightpaint/robot/pose_log.hpp"

namespace lightpaint {

nlohmann::json sweep_json(const Sweep& sw) {
  constexpr double kDeg = std::numbers::pi / 180;
  const SweepFigures& f = sw.figures;
  nlohmann::json per_joint = nlohmann::json::array(), accel = nlohmann::json::array(),
                 start = nlohmann::json::array();
  double max_joint = 0;
  for (int i = 0; i < 6; ++i) {
    per_joint.push_back(f.max_joint_speed[i] / kDeg);
    accel.push_back(f.max_joint_accel[i]);
    max_joint = std::max(max_joint, f.max_joint_speed[i] / kDeg);
    if (!sw.samples.empty()) start.push_back(sw.samples.front().q[i] / kDeg);
  }
  return {
      {"robot", sw.arm.name},
      {"mode", sw.mode == SweepMode::kinetic ? "kinetic" : "light-painting"},
      {"reachable", f.reachable},
      {"feasible", sw.problems.empty()},
      {"problems", sw.problems},
      {"duration_s", f.duration_s},
      {"lit_duration_s", f.lit_duration_s},
      {"run_up_s", f.run_up_s},
      {"lit_speed_mm_s", f.lit_speed_m_s * 1000},
      {"max_tcp_speed_mm_s", f.max_tcp_speed_m_s * 1000},
      {"max_tcp_accel_m_s2", f.max_tcp_accel_m_s2},
      {"max_joint_speed_deg_s", max_joint},
      {"joint_speed_deg_s", per_joint},
      {"joint_speed_fraction", f.max_joint_speed_fraction},
      {"joint_accel_rad_s2", accel},
      {"min_singularity_margin", f.min_singularity_margin},
      {"singularity",
       {{"wrist_deg", f.min_margin.wrist_rad / kDeg},
        {"elbow_deg", f.min_margin.elbow_rad / kDeg},
        {"shoulder_mm", f.min_margin.shoulder_m * 1000}}},
      {"min_height_mm", f.min_height_m * 1000},
      {"min_clearance_mm", std::isfinite(f.min_clearance.distance_m)
                               ? nlohmann::json(f.min_clearance.distance_m * 1000)
                               : nlohmann::json()},
      {"clearance_pair", {f.min_clearance.a, f.min_clearance.b}},
      {"clearance_at_mm", f.min_clearance_s_m * 1000},
      {"camera_checked", sw.camera_checked},
      {"branch",
       {{"index", f.branch},
        {"name", f.branch_name},
        {"reason", f.branch_reason},
        {"continuous", f.branches_continuous}}},
      {"start_joints_deg", start},
      {"sample_hz", sw.sample_dt > 0 ? 1 / sw.sample_dt : 0},
  };
}

nlohmann::json follow_json(const FollowFigures& f) {
  nlohmann::json j = {{"max_mm", f.max_mm},
                      {"mean_mm", f.mean_mm},
                      {"max_deg", f.max_deg},
                      {"mean_deg", f.mean_deg},
                      {"lit_speed_mm_s", f.lit_speed_m_s * 1000},
                      {"worst_window_speed_mm_s", f.worst_window_speed_m_s * 1000},
                      {"lit_duration_s", f.lit_duration_s}};
  if (f.lit_window_measured) {
    j["lit_on_after_arrival_ms"] = f.lit_on_delay_s * 1000;
    j["lit_off_after_leaving_ms"] = f.lit_off_delay_s * 1000;
    j["lit_window_sample_gap_ms"] = f.lit_window_gap_s * 1000;
  }
  return j;
}

nlohmann::json placement_json(const PlacementChoice& c, const std::string& arm_name,
                              double heading_rad) {
  return {{"robot", arm_name},
          {"position_mm", {c.position.x() * 1e3, c.position.y() * 1e3, c.position.z() * 1e3}},
          {"heading_deg", heading_rad * 180 / std::numbers::pi},
          {"tried", c.tried},
          {"coarse_feasible", c.coarse_feasible},
          {"feasible", c.feasible}};
}

std::string placement_note(const PlacementChoice& c, const std::string& arm_name,
                           double heading_rad) {
  char where[160];
  std::snprintf(where, sizeof where, "at %.0f,%.0f,%.0f mm, heading %.0f degrees",
                c.position.x() * 1e3, c.position.y() * 1e3, c.position.z() * 1e3,
                heading_rad * 180 / std::numbers::pi);
  return "placed for the " + arm_name + " " + where + ": the best of " + std::to_string(c.tried) +
         " placements (" + std::to_string(c.coarse_feasible) + " feasible on a coarse step" +
         (c.feasible ? ""
                     : "; none passes every check at the controller's rate: lightpaint program "
                       "says why") +
         ")";
}

nlohmann::json rtde_stream_json(const RtdeClient& c, const std::vector<rtde::RobotState>& s) {
  const RtdeStats st = c.stats();
  const double duration = s.size() > 1 ? s.back().timestamp - s.front().timestamp : 0.0;
  return {{"controller_version", c.version().text()},
          {"controller_rate_hz", c.actual_frequency()},
          {"samples", s.size()},
          {"measured_hz", duration > 0 ? static_cast<double>(s.size() - 1) / duration : 0.0},
          {"duration_s", duration},
          {"skipped", st.skipped},
          {"stalls", st.stalls},
          {"longest_silence_ms", st.longest_silence_s * 1000},
          {"drops", st.drops},
          {"reconnects", st.reconnects}};
}

std::string sweep_summary_text(const Sweep& sw, double clearance_m) {
  constexpr double kDeg = std::numbers::pi / 180;
  const SweepFigures& f = sw.figures;
  std::ostringstream out;
  out << "sweep " << f.duration_s << " s, lit " << f.lit_duration_s << " s at "
      << f.lit_speed_m_s * 1000 << " mm/s; fastest joint at " << f.max_joint_speed_fraction * 100
      << "% of its rated speed; tool up to " << f.max_tcp_speed_m_s * 1000 << " mm/s\n"
      << "singularity margins: wrist " << f.min_margin.wrist_rad / kDeg << " deg, elbow "
      << f.min_margin.elbow_rad / kDeg << " deg, shoulder " << f.min_margin.shoulder_m * 1000
      << " mm\n"
      << "closest approach: the " << f.min_clearance.a << " and the " << f.min_clearance.b << ", "
      << f.min_clearance.distance_m * 1000 << " mm (clearance " << clearance_m * 1000 << " mm), "
      << f.min_clearance_s_m * 1000 << " mm along the path\n"
      << "arm posture: " << f.branch_name << " (" << f.branch_reason << ")\n";
  if (!sw.camera_checked)
    out << "note: the camera was not checked for collisions: give --camera-pose (or a "
           "handeye.json with the camera's pose)\n";
  return out.str();
}

nlohmann::json script_json(const Script* script) {
  if (!script) return {{"waypoints", 0}};
  nlohmann::json j = {{"waypoints", script->motion_commands},
                      {"motion_commands", script->motion_commands},
                      {"script_lines", script->lines},
                      {"script_bytes", script->bytes},
                      {"expected_lag_ms", script->expected_lag_s * 1000},
                      {"register_lag_periods", script->register_lag_periods}};
  if (script->strategy == ScriptStrategy::spline || script->strategy == ScriptStrategy::stream) {
    j["segments"] = script->segments;
    j["spline_error_mm"] = script->fit_error_mm;
    j["spline_error_deg"] = script->fit_error_deg;
    j["spline_max_joint_speed_fraction"] = script->spline_max_joint_speed_fraction;
    j["spline_max_joint_accel_rad_s2"] = script->spline_max_joint_accel_rad_s2;
  }
  if (script->strategy == ScriptStrategy::movep) {
    j["movep_accel_m_s2"] = script->movep_accel_m_s2;
    j["movep_tool_speed_mm_s"] = script->movep_speed_m_s * 1000;
  }
  return j;
}

}  // namespace lightpaint
