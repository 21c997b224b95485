#pragma once
// The pose log (docs/preview.md): what `lightpaint robot record` writes, `lightpaint preview
// --pose-log` reads and the live loop replays. CSV with the header t_s,x_mm,y_mm,z_mm,rx,ry,rz and
// one row per sample: the time in seconds (increasing), and T_base_tool (the display, or the
// camera in kinetic mode) as UR writes it, a position in millimetres and a rotation vector.
#include <filesystem>
#include <optional>
#include <vector>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/robot/rtde_protocol.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

struct LoggedPose {
  double t_s = 0;
  Pose T_base_tool = Pose::Identity();
};

/// Reads a pose log; throws InputError naming the file and the line (the header, a row that is
/// not seven numbers, a time that does not increase, fewer than two samples).
std::vector<LoggedPose> read_pose_log(const std::filesystem::path& path);

/// The pose log of controller samples (their actual_TCP_pose), times from the first sample's.
std::string pose_log_csv(const std::vector<rtde::RobotState>& samples);

/// Restores time order by the controller's timestamps and drops duplicates (a reconnect can
/// repeat a sample).
void order_by_timestamp(std::vector<rtde::RobotState>& samples);

/// How a program's recorded samples followed `path` (compare_to_path over the samples the program
/// marked as moving, lit where it said lit, or by arc length in a dry run; the recorded TCP is
/// the path's tool). Nothing with fewer than two such samples.
std::optional<FollowFigures> follow_figures(const std::vector<rtde::RobotState>& samples,
                                            const ToolPath& path, double lit_start_m,
                                            double lit_end_m, double requested_speed_m_s);
/// The same against a light painting's stations (the display's path, T_base_model its place),
/// lit where they are lit.
std::optional<FollowFigures> follow_stations(const std::vector<rtde::RobotState>& samples,
                                             const std::vector<Station>& stations,
                                             const Pose& T_base_model, double speed_m_s);

}  // namespace lightpaint
