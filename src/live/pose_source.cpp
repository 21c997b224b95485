#include "lightpaint/live/pose_source.hpp"

#include <cmath>

#include <algorithm>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

ScheduledSource::ScheduledSource(std::vector<LivePose> samples) : samples_(std::move(samples)) {
  if (samples_.empty()) throw InputError("a pose source needs at least one sample");
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    if (!(samples_[i].t_s > samples_[i - 1].t_s))
      throw InputError("a pose source's samples must be in increasing time order (sample " +
                       std::to_string(i) + ")");
  }
}

std::optional<LivePose> ScheduledSource::newest(double now_s) {
  if (next_ > 0 && samples_[next_ - 1].t_s > now_s) next_ = 0;  // the clock went back
  while (next_ < samples_.size() && samples_[next_].t_s <= now_s) ++next_;
  if (next_ == 0) return std::nullopt;
  return samples_[next_ - 1];
}

ScheduledSource replay_source(const std::vector<LoggedPose>& log, const ToolPath& path,
                              double lit_start_m, double lit_end_m) {
  std::vector<LivePose> out;
  out.reserve(log.size());
  double hint = path.start();
  for (const LoggedPose& x : log) {
    LivePose p;
    p.t_s = x.t_s;
    p.T_base_tool = x.T_base_tool;
    hint = path.nearest_s(x.T_base_tool.translation(), hint);
    p.program_lit = hint >= lit_start_m && hint <= lit_end_m;
    p.running = true;
    out.push_back(p);
  }
  return ScheduledSource(std::move(out));
}

ScheduledSource plan_speed_source(const ToolPath& path, double speed_m_s, double lit_start_m,
                                  double lit_end_m, double rate_hz) {
  if (!(speed_m_s > 0)) throw InputError("the plan's speed must be positive");
  if (!(rate_hz > 0 && rate_hz <= 10000)) throw InputError("the pose rate must be 0-10000 Hz");
  const double duration = (path.end() - path.start()) / speed_m_s;
  const auto n = static_cast<std::size_t>(std::floor(duration * rate_hz)) + 1;
  std::vector<LivePose> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    LivePose p;
    p.t_s = static_cast<double>(i) / rate_hz;
    const double s = std::min(path.end(), path.start() + speed_m_s * p.t_s);
    p.T_base_tool = path.at(s);
    p.program_lit = s >= lit_start_m && s <= lit_end_m;
    p.running = true;
    out.push_back(p);
  }
  return ScheduledSource(std::move(out));
}

ScheduledSource plan_clock_source(const Sweep& sweep) {
  std::vector<LivePose> out;
  out.reserve(sweep.samples.size());
  for (const SweepSample& x : sweep.samples) {
    LivePose p;
    p.t_s = x.t;
    p.T_base_tool = x.T_base_tool;
    p.program_lit = x.lit;
    p.running = true;
    out.push_back(p);
  }
  return ScheduledSource(std::move(out));
}

}  // namespace lightpaint
