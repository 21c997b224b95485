// lightpaint demo: the main job on the bundled model (live/demo.hpp): load, report, plan the
// sweep, picture the stack of contours, render the display frames, and simulate the photo (slab
// and contour modes) beside a reference render, with the fidelity figures.

#include "cli.hpp"
#include "lightpaint/live/demo.hpp"

namespace lightpaint::cli {

void add_demo(CLI::App& app, Action& run) {
  struct DemoArgs {
    DemoOptions o;
    std::string model, image_size = "1920x1080";
    std::string up;  // empty: y for the bundled dragon (a y-up file), z for --model
    bool json = false;
  };
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the main job on the bundled model");
  cmd->add_option("--out", a->o.out, "output folder")->default_str("out/demo");
  cmd->add_option("--model", a->model, "another model instead of the bundled dragon");
  cmd->add_option("--planes", a->o.planes, "number of slicing planes")->check(in_range(2, 1e5));
  cmd->add_option("--up", a->up,
                  "the model's up axis, as for plan (default: y for the bundled dragon, which is "
                  "y-up; z for --model)");
  cmd->add_option("--image-size", a->image_size, "the simulated photo's size, WIDTHxHEIGHT");
  cmd->add_flag("--kinetic", a->o.kinetic,
                "also kinetic photography: the model on the 50\" TV, the camera on a UR10");
  cmd->add_flag("--json", a->json, "print the report as JSON");
  cmd->callback([a, &run] {
    run = [a] {
      DemoOptions o = a->o;
      std::tie(o.width, o.height) = parse_image_size(a->image_size);
      o.model = a->model.empty() ? default_model_path() : a->model;
      o.up = parse_up(!a->up.empty() ? a->up : a->model.empty() ? "y" : "z");
      StageProgress bars;
      o.progress = [&](const std::string& s, std::size_t done, std::size_t total) {
        bars.update(s, done, total);
      };
      const DemoReport r = run_demo(o);
      if (a->json) return print_json(r.json);
      std::fputs(r.text.c_str(), stdout);
      return 0;
    };
  });
}

}  // namespace lightpaint::cli
