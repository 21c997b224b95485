#include "lightpaint/robot/placement.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

HeadingChoice choose_heading(const URArm& arm, const SweepInput& input, const Vec3d& pivot,
                             SweepOptions options, int headings, double search_hz) {
  if (headings < 1) throw InputError("choose_heading needs at least one heading to try");
  // Feasible (or minus the number of problems); joint accelerations within half the limit (room
  // for the real arm's tracking); clearance; then the lower acceleration.
  using Key = std::array<double, 4>;
  auto evaluate = [&](double psi, double hz, Sweep& sw, Pose& T) {
    SweepOptions op = options;
    op.sample_hz = hz;
    Pose turn = Pose::Identity();
    turn.linear() = Eigen::AngleAxisd(psi, Vec3d::UnitZ()).toRotationMatrix();
    turn.translation() = pivot - turn.linear() * pivot;
    SweepInput in = input;
    in.T_base_model = turn * input.T_base_model;
    T = in.T_base_model;
    sw = plan_robot_sweep(arm, in, op);
    double accel = 0;
    for (double a : sw.figures.max_joint_accel) accel = std::max(accel, a);
    const double clearance =
        sw.figures.reachable ? std::min(sw.figures.min_clearance.distance_m, 1.0) : -1e9;
    return Key{sw.problems.empty() ? 1.0 : -static_cast<double>(sw.problems.size()),
               accel <= 0.5 * options.max_joint_accel_rad_s2 ? 1.0 : 0.0, clearance, -accel};
  };
  // Every heading on a coarse time step, then the four best again at the full rate (an
  // acceleration peak the coarse step smooths over shows there).
  HeadingChoice best;
  std::vector<std::pair<Key, double>> tried;
  for (int h = 0; h < headings; ++h) {
    const double psi = 2 * std::numbers::pi * h / headings;
    Sweep sw;
    Pose T;
    tried.emplace_back(evaluate(psi, search_hz, sw, T), psi);
    ++best.tried;
  }
  std::stable_sort(tried.begin(), tried.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  Key best_key{-1e9, -1e9, -1e9, -1e9};
  for (std::size_t i = 0; i < std::min<std::size_t>(4, tried.size()); ++i) {
    Sweep sw;
    Pose T;
    const Key key = evaluate(tried[i].second, options.sample_hz, sw, T);
    if (key[0] > 0) ++best.feasible_count;
    if (i == 0 || key > best_key) {
      best_key = key;
      best.heading_rad = tried[i].second;
      best.T_base_model = T;
      best.feasible = key[0] > 0;
      best.sweep = std::move(sw);
    }
  }
  return best;
}

}  // namespace lightpaint
