// Plan a sweep for a model (the paper's pipeline: skeleton, backbone, fitted path, stations),
// write plan.json, read it back and print what a shoot needs from it.
//   plan_and_read MODEL OUT.json [SIZE_MM]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <unistd.h>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/planner.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: plan_and_read MODEL OUT.json [SIZE_MM]\n");
    return 2;
  }
  try {
    const lightpaint::LoadedModel loaded = lightpaint::load_model(argv[1]);
    lightpaint::PlanOptions options;  // the iPad preset, 60 fps
    if (argc == 4) options.size_m = std::atof(argv[3]) / 1000;
    options.exposure_s = 20;
    const lightpaint::Plan plan =
        lightpaint::plan_sweep(loaded.mesh, options, [](const std::string& stage, double done) {
          if (isatty(STDERR_FILENO))
            std::fprintf(stderr, "\r%-24s %3.0f%%", stage.c_str(), 100 * done);
        });
    if (isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
    lightpaint::write_text_file(argv[2], lightpaint::plan_to_json(plan, argv[1]));

    const lightpaint::PlanFile back = lightpaint::read_plan(argv[2]);
    std::size_t lit = 0;
    for (const lightpaint::Station& s : back.stations) lit += s.lit ? 1 : 0;
    std::printf("%s: %zu stations (%zu lit) at %.1f mm/s on a %s display; lit length %.1f mm\n",
                argv[2], back.stations.size(), lit, 1000 * back.speed_m_s,
                back.display.name.c_str(), 1000 * back.lit_length_m);
    return back.stations.size() == plan.stations.size() ? 0 : 1;
  } catch (const lightpaint::InputError& e) {
    std::fprintf(stderr, "plan_and_read: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_and_read: %s\n", e.what());
    return 1;
  }
}
