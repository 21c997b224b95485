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
  Progress bar("hand-eye scenes", static_cast<std::size_t>(scenes));
  const std::vector<HandEyeBenchmarkRow> rows =
      benchmark_hand_eye(o, [&](int done) { bar.update(static_cast<std::size_t>(done)); });
  const auto [mounted, fixed] = transform_names(o.setup);
  if (json_out) {
    print_json(hand_eye_benchmark_json(rows, o));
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
