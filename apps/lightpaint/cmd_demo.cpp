// lightpaint demo: the main job on the bundled model. For now: load, report, slice a sweep of
// planes along the model's longest side, and picture the stack of contours.
#include <chrono>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "render_stack.hpp"

namespace lightpaint::cli {
namespace {

struct DemoArgs {
  std::string out = "out/demo";
  std::string model;
  int planes = 120;
  bool json = false;
};

int run_demo(const DemoArgs& args) {
  if (args.planes < 2 || args.planes > 100000) throw InputError("--planes takes 2 to 100000");
  const std::string model = args.model.empty() ? default_model_path() : args.model;
  const auto start = std::chrono::steady_clock::now();
  const LoadedModel loaded = load_model(model);
  const MeshReport report = validate(loaded.mesh);

  auto t0 = std::chrono::steady_clock::now();
  Slicer slicer(loaded.mesh);
  const double build_ms = ms_since(t0);

  int axis = 0;
  report.bbox.extent().maxCoeff(&axis);
  const double lo = report.bbox.min[axis], hi = report.bbox.max[axis];
  std::vector<Contour> stack(args.planes);
  Progress progress("slicing", stack.size());
  double slice_ms = 0, length = 0;
  std::size_t loops = 0, open = 0;
  for (int i = 0; i < args.planes; ++i) {
    // Planes strictly inside the model, evenly spaced, like the display's stations on a line.
    const double d = lo + (hi - lo) * (i + 0.5) / args.planes;
    t0 = std::chrono::steady_clock::now();
    slicer.slice(Plane{Vec3d::Unit(axis), d}, stack[i]);
    slice_ms += ms_since(t0);
    length += stack[i].length();
    loops += stack[i].closed_count();
    open += stack[i].size() - stack[i].closed_count();
    progress.update(i + 1);
  }

  std::filesystem::create_directories(args.out);
  const std::string image_path = (std::filesystem::path(args.out) / "contour_stack.png").string();
  // Three-quarter view from the side of the sweep, slightly above.
  Vec3d view =
      -Vec3d::Unit((axis + 1) % 3) - 0.6 * Vec3d::Unit(axis) - 0.5 * Vec3d::Unit((axis + 2) % 3);
  write_image(image_path, render_contour_stack(stack, 1200, 900, view));

  nlohmann::json j = {
      {"model", model},
      {"triangles", report.triangles},
      {"vertices", report.vertices},
      {"closed", report.closed()},
      {"components", report.components},
      {"bbox_min", to_json(report.bbox.min)},
      {"bbox_max", to_json(report.bbox.max)},
      {"planes", args.planes},
      {"method", to_string(slicer.method())},
      {"build_ms", build_ms},
      {"mean_slice_ms", slice_ms / args.planes},
      {"closed_loops", loops},
      {"open_chains", open},
      {"total_contour_length", length},
      {"image", image_path},
      {"seconds", ms_since(start) / 1000.0},
  };
  write_text_file(std::filesystem::path(args.out) / "report.json", j.dump(2) + "\n");
  if (args.json) {
    print_json(j);
    return 0;
  }
  std::cout << "model     " << model << ": " << report.triangles << " triangles, "
            << (report.closed() ? "closed" : "not closed") << ", " << report.components
            << " component(s)\n"
            << "slicing   " << args.planes << " planes along axis "
            << "xyz"[axis] << " with " << to_string(slicer.method()) << ": build " << build_ms
            << " ms, " << slice_ms / args.planes << " ms per plane\n"
            << "contours  " << loops << " closed loops, " << open << " open chains\n"
            << "wrote     " << image_path << " and " << args.out << "/report.json\n";
  return 0;
}

}  // namespace

void add_demo(CLI::App& app, Action& run) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the main job on the bundled model");
  cmd->add_option("--out", a->out, "output folder")->capture_default_str();
  cmd->add_option("--model", a->model, "another model instead of the bundled dragon");
  cmd->add_option("--planes", a->planes, "number of slicing planes")->capture_default_str();
  cmd->add_flag("--json", a->json, "print the report as JSON");
  cmd->callback([a, &run] { run = [a] { return run_demo(*a); }; });
}

}  // namespace lightpaint::cli
