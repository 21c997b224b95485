#include "lightpaint/live/predictor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace lightpaint {

const char* gate_state_name(GateState s) {
  switch (s) {
    case GateState::lit:
      return "lit";
    case GateState::no_pose:
      return "no pose yet";
    case GateState::not_running:
      return "the robot is not running";
    case GateState::program_dark:
      return "the program says dark";
    case GateState::stale:
      return "the newest pose is too old";
    case GateState::off_plan:
      return "the display is off the plan";
  }
  return "?";
}

const char* gate_state_key(GateState s) {
  switch (s) {
    case GateState::lit:
      return "lit";
    case GateState::no_pose:
      return "no_pose";
    case GateState::not_running:
      return "not_running";
    case GateState::program_dark:
      return "program_dark";
    case GateState::stale:
      return "stale";
    case GateState::off_plan:
      return "off_plan";
  }
  return "?";
}

PlanPredictor::PlanPredictor(ToolPath path, PredictorOptions options)
    : path_(std::move(path)), options_(options) {}

void PlanPredictor::reset() {
  count_ = 0;
  head_ = 0;
  newest_ = LivePose{};
}

void PlanPredictor::update(const LivePose& sample) {
  if (count_ > 0 && !(sample.t_s > history_[head_].t)) return;  // older or repeated
  const Vec3d p = sample.T_base_tool.translation();
  const double hint = count_ > 0 ? history_[head_].s : path_.start();
  // From the hint, or from the whole path when the pose jumped (a reconnect, a first sample).
  double s = path_.nearest_s(p, hint);
  if (count_ == 0 || (path_.at(s).translation() - p).norm() > 10 * options_.on_plan_m) {
    double best = std::numeric_limits<double>::infinity();
    const std::vector<double>& knots = path_.s();
    for (std::size_t k = 0; k < knots.size(); k += 64) {
      const double c = path_.nearest_s(p, knots[k]);
      const double d = (path_.at(c).translation() - p).norm();
      if (d < best) best = d, s = c;
    }
  }
  const Pose on_path = path_.at(s);
  off_m_ = (on_path.translation() - p).norm();
  off_rad_ = rotation_angle_between(on_path.linear(), sample.T_base_tool.linear());
  head_ = count_ == 0 ? 0 : (head_ + 1) % kHistory;
  history_[head_] = {sample.t_s, s, p};
  count_ = std::min(count_ + 1, kHistory);
  newest_ = sample;
}

Prediction PlanPredictor::predict(double now_s, double latency_s) const {
  Prediction out;
  if (count_ == 0) {
    out.reason = gate_state_name(GateState::no_pose);
    return out;
  }
  const Entry& n = history_[head_];
  // The oldest sample within the speed window (at least the one before the newest).
  const Entry* o = &n;
  for (std::size_t k = 1; k < count_; ++k) {
    const Entry& e = history_[(head_ + kHistory - k) % kHistory];
    if (n.t - e.t > options_.speed_window.count() && o != &n) break;
    o = &e;
  }
  const double dt = n.t - o->t;
  out.speed_m_s = dt > 0 ? (n.s - o->s) / dt : 0;
  const Vec3d velocity = dt > 0 ? Vec3d((n.p - o->p) / dt) : Vec3d::Zero();
  out.s_measured_m = n.s;
  out.off_plan_m = off_m_;
  out.off_plan_rad = off_rad_;
  out.on_plan = off_m_ <= options_.on_plan_m && off_rad_ <= options_.on_plan_rad;
  // Predict to the moment the frame is lit: latency after the sample's own time.
  const double ahead = std::max(0.0, latency_s);
  if (out.on_plan) {
    out.s_predicted_m = std::clamp(n.s + out.speed_m_s * ahead, path_.start(), path_.end());
    out.T_predicted = path_.at(out.s_predicted_m);
  } else {
    out.s_predicted_m = n.s;
    out.T_predicted = newest_.T_base_tool;
    out.T_predicted.translation() += velocity * ahead;
  }
  char why[160];
  const double age = now_s - n.t;
  if (!newest_.running) {
    out.state = GateState::not_running;
    out.reason = gate_state_name(out.state);
  } else if (!newest_.program_lit) {
    out.state = GateState::program_dark;
    out.reason = gate_state_name(out.state);
  } else if (age > options_.max_age.count()) {
    out.state = GateState::stale;
    std::snprintf(why, sizeof why, "the newest pose is %.1f ms old (at most %.1f)", age * 1e3,
                  options_.max_age.count() * 1e3);
    out.reason = why;
  } else if (!out.on_plan) {
    out.state = GateState::off_plan;
    std::snprintf(why, sizeof why,
                  "the display is %.2f mm and %.2f degrees off the plan (at most %.2f mm, %.2f)",
                  off_m_ * 1e3, off_rad_ * 180 / std::numbers::pi, options_.on_plan_m * 1e3,
                  options_.on_plan_rad * 180 / std::numbers::pi);
    out.reason = why;
  } else {
    out.state = GateState::lit;
    out.reason = gate_state_name(out.state);
  }
  return out;
}

}  // namespace lightpaint
