// The live loop's scheduled pose sources: a replayed pose log and the plan's clock.
#include "lightpaint/live/pose_source.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

LivePose at(double t) {
  LivePose p;
  p.t_s = t;
  p.T_base_tool.translation() = Vec3d(t, 0, 0);
  return p;
}

TEST(ScheduledSource, gives_the_newest_sample_due_and_nothing_before_the_first) {
  ScheduledSource src({at(1.0), at(1.002), at(1.004)});
  EXPECT_FALSE(src.newest(0.999).has_value());
  EXPECT_DOUBLE_EQ(src.newest(1.0)->t_s, 1.0);
  EXPECT_DOUBLE_EQ(src.newest(1.003)->t_s, 1.002);
  EXPECT_DOUBLE_EQ(src.newest(5.0)->t_s, 1.004);  // after the end: the last, which goes stale
  EXPECT_DOUBLE_EQ(src.newest(1.001)->t_s, 1.0);  // a clock that went back
  EXPECT_THROW(ScheduledSource({at(1.0), at(1.0)}), InputError);
  EXPECT_THROW(ScheduledSource({}), InputError);
}

TEST(ScheduledSource, a_replayed_log_is_lit_where_its_poses_are_in_the_lit_part) {
  // A straight path 0.5-0.8 m along x; a log at 10 mm steps from 0.50 to 0.80 m; lit from 95 to
  // 205 mm along.
  std::vector<double> s{0, 0.3};
  std::vector<Pose> T(2, Pose::Identity());
  T[0].translation() = Vec3d(0.5, 0, 0.4);
  T[1].translation() = Vec3d(0.8, 0, 0.4);
  const ToolPath path(s, T);
  const auto file = std::filesystem::temp_directory_path() / "lightpaint-replay-test.csv";
  {
    std::ofstream out(file);
    out << "t_s,x_mm,y_mm,z_mm,rx,ry,rz\n";
    for (int i = 0; i <= 30; ++i) out << 0.5 * i << "," << 500 + 10 * i << ",0,400,0,0,0\n";
  }
  const std::vector<LoggedPose> log = read_pose_log(file);
  std::filesystem::remove(file);
  ASSERT_EQ(log.size(), 31u);
  EXPECT_NEAR(log[3].T_base_tool.translation().x(), 0.53, 1e-12);
  ScheduledSource src = replay_source(log, path, 0.095, 0.205);
  EXPECT_EQ(src.size(), 31u);
  for (int i = 0; i <= 30; ++i) {
    const std::optional<LivePose> p = src.newest(0.5 * i);
    ASSERT_TRUE(p.has_value());
    EXPECT_TRUE(p->running);
    EXPECT_EQ(p->program_lit, i >= 10 && i <= 20) << i;
  }
}

TEST(ScheduledSource, the_plan_clock_keeps_the_sweeps_times_and_lit_flags) {
  Sweep sw;
  for (int i = 0; i < 10; ++i) {
    SweepSample x;
    x.t = 0.002 * i;
    x.lit = i >= 3 && i < 7;
    x.T_base_tool.translation() = Vec3d(0.001 * i, 0, 0);
    sw.samples.push_back(x);
  }
  ScheduledSource src = plan_clock_source(sw);
  for (int i = 0; i < 10; ++i) {
    const std::optional<LivePose> p = src.newest(0.002 * i + 1e-9);
    ASSERT_TRUE(p.has_value());
    EXPECT_DOUBLE_EQ(p->t_s, 0.002 * i);
    EXPECT_EQ(p->program_lit, i >= 3 && i < 7) << i;
    EXPECT_NEAR(p->T_base_tool.translation().x(), 0.001 * i, 1e-15);
  }
}

}  // namespace
}  // namespace lightpaint
