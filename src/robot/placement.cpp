#include "lightpaint/robot/placement.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <numbers>
#include <thread>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

PlacementChoice choose_placement(const URArm& arm, const SweepInput& input, const Vec3d& pivot,
                                 const std::vector<Vec3d>& positions, SweepOptions options,
                                 int headings, double search_hz,
                                 const std::function<void(int, int)>& progress) {
  if (headings < 1) throw InputError("choose_placement needs at least one heading to try");
  if (positions.empty()) throw InputError("choose_placement needs at least one position to try");
  // Feasible (or minus the number of problems); joint accelerations within half the limit (room
  // for the real arm's tracking); clearance; the lower acceleration; the earlier position.
  using Key = std::array<double, 5>;
  struct Candidate {
    Key key;
    std::size_t position;
    double psi;
  };
  auto place = [&](std::size_t position, double psi) {
    Pose turn = Pose::Identity();
    turn.linear() = Eigen::AngleAxisd(psi, Vec3d::UnitZ()).toRotationMatrix();
    turn.translation() = positions[position] - turn.linear() * pivot;
    return Pose(turn * input.T_base_model);
  };
  auto evaluate = [&](std::size_t position, double psi, double hz, Sweep& sw) {
    SweepOptions op = options;
    op.sample_hz = hz;
    SweepInput in = input;
    in.T_base_model = place(position, psi);
    sw = plan_robot_sweep(arm, in, op);
    double accel = 0;
    for (double a : sw.figures.max_joint_accel) accel = std::max(accel, a);
    const double clearance =
        sw.figures.reachable ? std::min(sw.figures.min_clearance.distance_m, 1.0) : -1e9;
    return Key{sw.problems.empty() ? 1.0 : -static_cast<double>(sw.problems.size()),
               accel <= 0.5 * options.max_joint_accel_rad_s2 ? 1.0 : 0.0, clearance, -accel,
               -static_cast<double>(position)};
  };
  // Every placement on a coarse time step, then the four best again at the full rate (an
  // acceleration peak the coarse step smooths over shows there).
  // The coarse tries are independent: spread over the cores (the collision cache is locked).
  PlacementChoice best;
  const int total = static_cast<int>(positions.size()) * headings;
  std::vector<Candidate> tried(static_cast<std::size_t>(total));
  std::atomic<int> next{0};
  int done = 0;
  std::mutex progress_mutex;
  std::exception_ptr failure;
  auto work = [&] {
    try {
      for (int i = next++; i < total; i = next++) {
        const std::size_t p = static_cast<std::size_t>(i / headings);
        const double psi = 2 * std::numbers::pi * (i % headings) / headings;
        Sweep sw;
        tried[static_cast<std::size_t>(i)] = {evaluate(p, psi, search_hz, sw), p, psi};
        std::lock_guard lock(progress_mutex);
        ++done;
        if (progress) progress(done, total);
      }
    } catch (...) {
      std::lock_guard lock(progress_mutex);
      if (!failure) failure = std::current_exception();
      next = total;
    }
  };
  const int workers =
      std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, std::min(8, total));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  best.tried = total;
  for (const Candidate& c : tried) best.coarse_feasible += c.key[0] > 0;
  std::stable_sort(tried.begin(), tried.end(),
                   [](const Candidate& x, const Candidate& y) { return x.key > y.key; });
  Key best_key{};
  // The coarse step can miss the closest approach: should none of the four pass at the full
  // rate, go on down the list (up to 16), while the coarse step found it feasible.
  for (std::size_t i = 0; i < tried.size(); ++i) {
    if (i >= 4 && (best.feasible || i >= 16 || tried[i].key[0] <= 0)) break;
    Sweep sw;
    const Key key = evaluate(tried[i].position, tried[i].psi, options.sample_hz, sw);
    if (key[0] > 0) ++best.feasible_count;
    if (i == 0 || key > best_key) {
      best_key = key;
      best.position = positions[tried[i].position];
      best.heading_rad = tried[i].psi;
      best.T_base_model = place(tried[i].position, tried[i].psi);
      best.feasible = key[0] > 0;
      best.sweep = std::move(sw);
    }
  }
  return best;
}

std::vector<Vec3d> placement_candidates(const URArm& arm, const Vec3d& preferred,
                                        double model_radius_m, double floor_m) {
  std::vector<Vec3d> out{preferred};
  // Low enough for the wrist to stay well inside the reach, high enough for the display (which
  // reaches past the model) to pass above the floor.
  const double lowest = floor_m + std::max(model_radius_m + 0.1, 0.2);
  // Near the base axis too: a long curled path (the knot on a UR5e) is swept only from there,
  // at 20% of the reach and 0.4 m above the lowest height.
  for (double f : {0.2, 0.3, 0.4, 0.5, 0.6, 0.7}) {
    for (double dz : {0.0, 0.1, 0.2, 0.3, 0.4}) {
      const Vec3d p(f * arm.reach(), 0, lowest + dz);
      if ((p - preferred).norm() > 1e-3) out.push_back(p);
    }
  }
  return out;
}

}  // namespace lightpaint
