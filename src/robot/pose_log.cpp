#include "lightpaint/robot/pose_log.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"
#include "lightpaint/robot/sweep.hpp"
#include "lightpaint/robot/urscript.hpp"

namespace lightpaint {
namespace {

constexpr const char* kHeader = "t_s,x_mm,y_mm,z_mm,rx,ry,rz";

std::string trim(std::string t) {
  while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
  return t;
}

}  // namespace

std::vector<LoggedPose> read_pose_log(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the pose log " + name + ": no such file or no access");
  std::string line;
  if (!std::getline(in, line) || trim(line) != kHeader)
    throw InputError(name + ": the first line must be the header " + kHeader);
  std::vector<LoggedPose> log;
  for (int number = 2; std::getline(in, line); ++number) {
    line = trim(line);
    if (line.empty()) continue;
    const std::string where = name + " line " + std::to_string(number);
    const std::vector<double> v = parse_numbers(line, 7, where, kHeader);
    if (!log.empty() && !(v[0] > log.back().t_s))
      throw InputError(where + ": the time " + std::to_string(v[0]) +
                       " s does not increase; the log must be in time order");
    log.push_back({v[0], pose_from_ur({v[1] / 1000, v[2] / 1000, v[3] / 1000, v[4], v[5], v[6]})});
  }
  if (log.size() < 2) throw InputError(name + ": the pose log needs at least two samples");
  return log;
}

std::string pose_log_csv(const std::vector<rtde::RobotState>& s) {
  std::ostringstream out;
  out.precision(10);
  out << kHeader << "\n";
  for (const auto& x : s) {
    const auto& p = x.actual_TCP_pose;
    out << x.timestamp - s.front().timestamp << "," << p[0] * 1000 << "," << p[1] * 1000 << ","
        << p[2] * 1000 << "," << p[3] << "," << p[4] << "," << p[5] << "\n";
  }
  return out.str();
}

void order_by_timestamp(std::vector<rtde::RobotState>& s) {
  std::stable_sort(s.begin(), s.end(),
                   [](const auto& a, const auto& b) { return a.timestamp < b.timestamp; });
  s.erase(std::unique(s.begin(), s.end(),
                      [](const auto& a, const auto& b) { return a.timestamp == b.timestamp; }),
          s.end());
}

std::optional<FollowFigures> follow_figures(const std::vector<rtde::RobotState>& samples,
                                            const ToolPath& path, double lit_start_m,
                                            double lit_end_m, double requested_speed_m_s) {
  std::vector<double> t;
  std::vector<Pose> T;
  std::vector<bool> lit;
  bool any = false;
  for (const auto& x : samples) {
    if (x.output_int_register[kSweepRegister] == kIdle) continue;  // approach and return
    t.push_back(x.timestamp);
    T.push_back(pose_from_ur(x.actual_TCP_pose));
    lit.push_back(x.output_int_register[kSweepRegister] == kLit);
    any = any || lit.back();
  }
  if (t.size() < 2) return std::nullopt;
  // A dry run says nothing lit: its lit part is then the path's, by arc length.
  return compare_to_path(path, t, T, lit_start_m, lit_end_m, requested_speed_m_s,
                         any ? &lit : nullptr);
}

std::optional<FollowFigures> follow_stations(const std::vector<rtde::RobotState>& samples,
                                             const std::vector<Station>& stations,
                                             const Pose& T_base_model, double speed_m_s) {
  double lit_start = 0, lit_end = 0;
  lit_range(stations, lit_start, lit_end);
  return follow_figures(samples, display_path(stations, T_base_model), lit_start, lit_end,
                        speed_m_s);
}

}  // namespace lightpaint
