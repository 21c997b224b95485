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
  if (json_out) {
    print_json(hand_eye_benchmark_json(rows, o));
    return 0;
  }
  std::printf("%s, %d scenes, n = %d poses, corners %.2f px, robot %g deg / %g mm; medians\n",
              setup_name.c_str(), scenes, poses, noise_px, o.robot_rotation_noise_deg,
              o.robot_translation_noise_mm);
  std::fputs(hand_eye_benchmark_table(rows, o.setup).c_str(), stdout);
  return 0;
}

}  // namespace lightpaint::cli
