#include "lightpaint/calibration/hand_eye_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "lightpaint/calibration/studio.hpp"
#include "lightpaint/core/error.hpp"

#include "lightpaint/core/text.hpp"

namespace lightpaint {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Variant {
  std::string name;
  HandEyeMethod method;
  bool robot_exact;
};

struct Errors {
  std::vector<double> x_rot_deg, x_trans_mm, y_rot_deg, y_trans_mm, ms;
  int gross = 0, errors = 0, within_3sigma = 0, with_sigma = 0;
};

// One method on one scene, its errors added to `e`.
void measure(const StudioScene& s, const std::vector<HandEyeSample>& samples, Setup setup,
             const Variant& v, Errors& e) {
  HandEyeOptions ho;
  ho.method = v.method;
  if (v.robot_exact) ho.robot_rotation_sigma_deg = ho.robot_translation_sigma_mm = 0;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const HandEyeResult r = calibrate_hand_eye(setup, s.board, s.camera, samples, ho);
    e.ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const double xr =
        rotation_angle_between(r.T_ee_mounted.linear(), s.true_mounted().linear()) / kDeg;
    const double xt = (r.T_ee_mounted.translation() - s.true_mounted().translation()).norm() * 1000;
    const double yr =
        rotation_angle_between(r.T_base_fixed.linear(), s.true_fixed().linear()) / kDeg;
    const double yt = (r.T_base_fixed.translation() - s.true_fixed().translation()).norm() * 1000;
    e.x_rot_deg.push_back(std::isfinite(xr) ? xr : 180);
    e.x_trans_mm.push_back(std::isfinite(xt) ? xt : 1e9);
    e.y_rot_deg.push_back(std::isfinite(yr) ? yr : 180);
    e.y_trans_mm.push_back(std::isfinite(yt) ? yt : 1e9);
    if (!(xr <= 5 && xt <= 50)) ++e.gross;
    if (r.rotation_std_deg[0] && r.translation_std_mm[0]) {
      ++e.with_sigma;
      if (xr <= 3 * *r.rotation_std_deg[0] && xt <= 3 * *r.translation_std_mm[0]) ++e.within_3sigma;
    }
  } catch (const Error&) {
    ++e.errors;
    ++e.gross;
  }
}

}  // namespace

std::vector<HandEyeBenchmarkRow> benchmark_hand_eye(const HandEyeBenchmarkOptions& o,
                                                    const std::function<void(int)>& progress) {
  if (o.scenes < 1 || o.scenes > 10000) throw InputError("the scenes must be 1 to 10000");
  if (o.poses < 3 || o.poses > 500) throw InputError("the poses per scene must be 3 to 500");
  if (!(o.noise_px >= 0 && o.noise_px <= 20)) throw InputError("the corner noise must be 0-20 px");
  if (!(o.robot_rotation_noise_deg >= 0 && o.robot_rotation_noise_deg <= 5) ||
      !(o.robot_translation_noise_mm >= 0 && o.robot_translation_noise_mm <= 50))
    throw InputError("the robot's noise must be 0-5 degrees and 0-50 mm");
  // Every method, plus the bundle adjustment with the robot poses taken as exact (the
  // reference's bundle adjustment) to show what estimating the robot's own error adds.
  std::vector<Variant> variants;
  for (HandEyeMethod m : all_hand_eye_methods()) {
    variants.push_back({std::string(to_string(m)), m, false});
    if (m == HandEyeMethod::bundle) variants.push_back({"bundle-robot-exact", m, true});
  }
  std::vector<Errors> errors(variants.size());
  for (int k = 0; k < o.scenes; ++k) {
    StudioOptions so;  // the reference's protocol: docs/calibration.md
    so.setup = o.setup;
    so.poses = o.poses;
    so.corner_noise_px = o.noise_px;
    so.robot_rotation_noise_deg = o.robot_rotation_noise_deg;
    so.robot_translation_noise_mm = o.robot_translation_noise_mm;
    so.seed = o.seed + static_cast<std::uint64_t>(k);
    const StudioScene s = make_studio_scene(so);
    const auto samples = s.samples();
    for (std::size_t m = 0; m < variants.size(); ++m)
      measure(s, samples, o.setup, variants[m], errors[m]);
    if (progress) progress(k + 1);
  }
  std::vector<HandEyeBenchmarkRow> rows;
  for (std::size_t m = 0; m < variants.size(); ++m) {
    const Errors& e = errors[m];
    HandEyeBenchmarkRow r;
    r.method = variants[m].name;
    r.mounted_rotation_deg = median(e.x_rot_deg);
    r.mounted_translation_mm = median(e.x_trans_mm);
    r.fixed_rotation_deg = median(e.y_rot_deg);
    r.fixed_translation_mm = median(e.y_trans_mm);
    r.gross_failures = e.gross;
    r.errors = e.errors;
    if (e.with_sigma > 0) r.within_3sigma = static_cast<double>(e.within_3sigma) / e.with_sigma;
    r.median_ms = median(e.ms);
    rows.push_back(r);
  }
  return rows;
}

nlohmann::json hand_eye_benchmark_json(const std::vector<HandEyeBenchmarkRow>& rows,
                                       const HandEyeBenchmarkOptions& o) {
  nlohmann::json methods = nlohmann::json::array();
  for (const HandEyeBenchmarkRow& r : rows)
    methods.push_back({{"method", r.method},
                       {"mounted_rotation_deg", r.mounted_rotation_deg},
                       {"mounted_translation_mm", r.mounted_translation_mm},
                       {"fixed_rotation_deg", r.fixed_rotation_deg},
                       {"fixed_translation_mm", r.fixed_translation_mm},
                       {"gross_failures", r.gross_failures},
                       {"errors", r.errors},
                       {"median_ms", r.median_ms},
                       {"within_3sigma", r.within_3sigma ? nlohmann::json(*r.within_3sigma)
                                                         : nlohmann::json(nullptr)}});
  const auto [mounted, fixed] = transform_names(o.setup);
  return {{"setup", std::string(to_string(o.setup))},
          {"scenes", o.scenes},
          {"poses", o.poses},
          {"noise_px", o.noise_px},
          {"robot_noise",
           {{"rotation_deg", o.robot_rotation_noise_deg},
            {"translation_mm", o.robot_translation_noise_mm}}},
          {"mounted", mounted},
          {"fixed", fixed},
          {"methods", methods}};
}

std::string hand_eye_benchmark_table(const std::vector<HandEyeBenchmarkRow>& rows, Setup setup) {
  const auto [mounted, fixed] = transform_names(setup);
  std::string s;
  s += format_text(
      "| method | %s rot (deg) | %s trans (mm) | %s rot (deg) | %s trans (mm) | gross | "
      "within 3 sigma | ms |\n|---|---|---|---|---|---|---|---|\n",
      mounted.c_str(), mounted.c_str(), fixed.c_str(), fixed.c_str());
  for (const HandEyeBenchmarkRow& r : rows) {
    const std::string within =
        r.within_3sigma ? std::to_string(std::lround(*r.within_3sigma * 100)) + "%" : "-";
    s += format_text("| %s | %.3f | %.2f | %.3f | %.2f | %d | %s | %.1f |\n", r.method.c_str(),
                     r.mounted_rotation_deg, r.mounted_translation_mm, r.fixed_rotation_deg,
                     r.fixed_translation_mm, r.gross_failures, within.c_str(), r.median_ms);
  }
  return s;
}

}  // namespace lightpaint
