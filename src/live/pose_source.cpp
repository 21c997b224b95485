#include "lightpaint/live/pose_source.hpp"

#include <algorithm>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

ScheduledSource::ScheduledSource(std::vector<PoseSample> samples) : samples_(std::move(samples)) {
  if (samples_.empty()) throw InputError("a pose source needs at least one sample");
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    if (!(samples_[i].t_s > samples_[i - 1].t_s))
      throw InputError("a pose source's samples must be in increasing time order (sample " +
                       std::to_string(i) + ")");
  }
}

std::optional<PoseSample> ScheduledSource::newest(double now_s) {
  if (next_ > 0 && samples_[next_ - 1].t_s > now_s) next_ = 0;  // the clock went back
  while (next_ < samples_.size() && samples_[next_].t_s <= now_s) ++next_;
  if (next_ == 0) return std::nullopt;
  return samples_[next_ - 1];
}

ScheduledSource replay_source(const std::vector<LoggedPose>& log, const ToolPath& path,
                              double lit_start_m, double lit_end_m) {
  std::vector<PoseSample> out;
  out.reserve(log.size());
  double hint = path.start();
  for (const LoggedPose& x : log) {
    PoseSample p;
    p.t_s = x.t_s;
    p.T_base_tool = x.T_base_tool;
    hint = path.nearest_s(x.T_base_tool.translation(), hint);
    p.program_lit = hint >= lit_start_m && hint <= lit_end_m;
    p.running = true;
    out.push_back(p);
  }
  return ScheduledSource(std::move(out));
}

ScheduledSource plan_clock_source(const Sweep& sweep) {
  std::vector<PoseSample> out;
  out.reserve(sweep.samples.size());
  for (const SweepSample& x : sweep.samples) {
    PoseSample p;
    p.t_s = x.t;
    p.T_base_tool = x.T_base_tool;
    p.program_lit = x.lit;
    p.running = true;
    out.push_back(p);
  }
  return ScheduledSource(std::move(out));
}

}  // namespace lightpaint
