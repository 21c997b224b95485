// lightpaint calibrate bench: every hand-eye method on the same random synthetic scenes, with the
// errors against the known answer side by side (README, "Calibration accuracy").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "cli.hpp"
#include "lightpaint/calibration/hand_eye.hpp"
#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint::cli {
namespace {
constexpr double kDeg = M_PI / 180.0;

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct MethodStats {
  std::vector<double> x_rot_deg, x_trans_mm, y_rot_deg, y_trans_mm, ms;
  int gross = 0, errors = 0, within_3sigma = 0, with_sigma = 0;
};
}  // namespace

int run_calibrate_bench(int scenes, int poses, double noise_px, const std::string& setup_name,
                        std::uint64_t seed, bool json_out) {
  if (scenes < 1 || scenes > 10000) throw InputError("--scenes must be 1 to 10000");
  if (poses < 3 || poses > 500) throw InputError("--poses must be 3 to 500");
  if (!(noise_px >= 0 && noise_px <= 20)) throw InputError("--noise-px must be 0 to 20");
  const Setup setup = parse_setup(setup_name);
  // Every method, plus the bundle adjustment with the robot poses taken as exact (the
  // reference's bundle adjustment) to show what estimating the robot's own error adds.
  struct Variant {
    std::string name;
    HandEyeMethod method;
    bool robot_exact;
  };
  std::vector<Variant> methods;
  for (HandEyeMethod m : all_hand_eye_methods()) {
    methods.push_back({std::string(to_string(m)), m, false});
    if (m == HandEyeMethod::bundle) methods.push_back({"bundle-robot-exact", m, true});
  }
  std::vector<MethodStats> stats(methods.size());
  Progress bar("hand-eye scenes", static_cast<std::size_t>(scenes));
  for (int k = 0; k < scenes; ++k) {
    StudioOptions o;  // the reference's protocol: docs/calibration.md
    o.setup = setup;
    o.poses = poses;
    o.corner_noise_px = noise_px;
    o.seed = seed + static_cast<std::uint64_t>(k);
    const StudioScene s = make_studio_scene(o);
    const auto samples = s.samples();
    for (std::size_t m = 0; m < methods.size(); ++m) {
      HandEyeOptions ho;
      ho.method = methods[m].method;
      if (methods[m].robot_exact) ho.robot_rotation_sigma_deg = ho.robot_translation_sigma_mm = 0;
      MethodStats& st = stats[m];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const HandEyeResult r = calibrate_hand_eye(setup, s.board, s.camera, samples, ho);
        st.ms.push_back(ms_since(t0));
        const double xr =
            rotation_angle_between(r.T_ee_mounted.linear(), s.true_mounted().linear()) / kDeg;
        const double xt =
            (r.T_ee_mounted.translation() - s.true_mounted().translation()).norm() * 1000;
        const double yr =
            rotation_angle_between(r.T_base_fixed.linear(), s.true_fixed().linear()) / kDeg;
        const double yt =
            (r.T_base_fixed.translation() - s.true_fixed().translation()).norm() * 1000;
        st.x_rot_deg.push_back(std::isfinite(xr) ? xr : 180);
        st.x_trans_mm.push_back(std::isfinite(xt) ? xt : 1e9);
        st.y_rot_deg.push_back(std::isfinite(yr) ? yr : 180);
        st.y_trans_mm.push_back(std::isfinite(yt) ? yt : 1e9);
        if (!(xr <= 5 && xt <= 50)) ++st.gross;
        if (r.rotation_std_deg[0] && r.translation_std_mm[0]) {
          ++st.with_sigma;
          if (xr <= 3 * *r.rotation_std_deg[0] && xt <= 3 * *r.translation_std_mm[0])
            ++st.within_3sigma;
        }
      } catch (const Error&) {
        ++st.errors;
        ++st.gross;
      }
    }
    bar.update(static_cast<std::size_t>(k + 1));
  }
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const MethodStats& st = stats[m];
    nlohmann::json row = {{"method", methods[m].name},
                          {"mounted_rotation_deg", median(st.x_rot_deg)},
                          {"mounted_translation_mm", median(st.x_trans_mm)},
                          {"fixed_rotation_deg", median(st.y_rot_deg)},
                          {"fixed_translation_mm", median(st.y_trans_mm)},
                          {"gross_failures", st.gross},
                          {"errors", st.errors},
                          {"median_ms", median(st.ms)}};
    row["within_3sigma"] =
        st.with_sigma > 0 ? nlohmann::json(static_cast<double>(st.within_3sigma) / st.with_sigma)
                          : nlohmann::json(nullptr);
    rows.push_back(row);
  }
  const auto [mounted, fixed] = transform_names(setup);
  if (json_out) {
    print_json({{"setup", setup_name},
                {"scenes", scenes},
                {"poses", poses},
                {"noise_px", noise_px},
                {"robot_noise", {{"rotation_deg", 0.05}, {"translation_mm", 0.1}}},
                {"mounted", mounted},
                {"fixed", fixed},
                {"methods", rows}});
    return 0;
  }
  std::printf("%s, %d scenes, n = %d poses, corners %.2f px, robot 0.05 deg / 0.1 mm; medians\n",
              setup_name.c_str(), scenes, poses, noise_px);
  std::printf(
      "| method | %s rot (deg) | %s trans (mm) | %s rot (deg) | %s trans (mm) | gross | "
      "within 3 sigma | ms |\n|---|---|---|---|---|---|---|---|\n",
      mounted.c_str(), mounted.c_str(), fixed.c_str(), fixed.c_str());
  for (const auto& row : rows) {
    std::printf("| %s | %.3f | %.2f | %.3f | %.2f | %d | %s | %.1f |\n",
                row["method"].get<std::string>().c_str(), row["mounted_rotation_deg"].get<double>(),
                row["mounted_translation_mm"].get<double>(),
                row["fixed_rotation_deg"].get<double>(), row["fixed_translation_mm"].get<double>(),
                row["gross_failures"].get<int>(),
                row["within_3sigma"].is_null() ? "-"
                                               : (std::to_string(static_cast<int>(std::lround(
                                                      row["within_3sigma"].get<double>() * 100))) +
                                                  "%")
                                                     .c_str(),
                row["median_ms"].get<double>());
  }
  return 0;
}

}  // namespace lightpaint::cli
