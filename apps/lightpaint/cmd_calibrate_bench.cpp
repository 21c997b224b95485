// lightpaint calibrate bench: every hand-eye method on the same random synthetic scenes, with the
// errors against the known answer side by side (README, "Calibration accuracy").
#include <cmath>
#include <iostream>

#include "cli.hpp"
#include "lightpaint/calibration/hand_eye_benchmark.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint::cli {

int run_calibrate_bench(int scenes, int poses, double noise_px, const std::string& setup_name,
                        std::uint64_t seed, bool json_out) {
  HandEyeBenchmarkOptions o;
  o.setup = parse_setup(setup_name);
  o.scenes = scenes;
  o.poses = poses;
  o.noise_px = noise_px;
  o.seed = seed;
  if (scenes < 1 || scenes > 10000) throw InputError("--scenes must be 1 to 10000");
  if (poses < 3 || poses > 500) throw InputError("--poses must be 3 to 500");
  if (!(noise_px >= 0 && noise_px <= 20)) throw InputError("--noise-px must be 0 to 20");
  Progress bar("hand-eye scenes", static_cast<std::size_t>(scenes));
  const std::vector<HandEyeBenchmarkRow> rows =
      benchmark_hand_eye(o, [&](int done) { bar.update(static_cast<std::size_t>(done)); });
  const auto [mounted, fixed] = transform_names(o.setup);
  if (json_out) {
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
    print_json({{"setup", setup_name},
                {"scenes", scenes},
                {"poses", poses},
                {"noise_px", noise_px},
                {"robot_noise",
                 {{"rotation_deg", o.robot_rotation_noise_deg},
                  {"translation_mm", o.robot_translation_noise_mm}}},
                {"mounted", mounted},
                {"fixed", fixed},
                {"methods", methods}});
    return 0;
  }
  std::printf("%s, %d scenes, n = %d poses, corners %.2f px, robot %g deg / %g mm; medians\n",
              setup_name.c_str(), scenes, poses, noise_px, o.robot_rotation_noise_deg,
              o.robot_translation_noise_mm);
  std::printf(
      "| method | %s rot (deg) | %s trans (mm) | %s rot (deg) | %s trans (mm) | gross | "
      "within 3 sigma | ms |\n|---|---|---|---|---|---|---|---|\n",
      mounted.c_str(), mounted.c_str(), fixed.c_str(), fixed.c_str());
  for (const HandEyeBenchmarkRow& r : rows) {
    const std::string within =
        r.within_3sigma ? std::to_string(std::lround(*r.within_3sigma * 100)) + "%" : "-";
    std::printf("| %s | %.3f | %.2f | %.3f | %.2f | %d | %s | %.1f |\n", r.method.c_str(),
                r.mounted_rotation_deg, r.mounted_translation_mm, r.fixed_rotation_deg,
                r.fixed_translation_mm, r.gross_failures, within.c_str(), r.median_ms);
  }
  return 0;
}

}  // namespace lightpaint::cli
