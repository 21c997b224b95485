// lightpaint demo: the main job on the bundled model: load, report, plan the sweep, picture the
// stack of contours (the light painting in outline), render the display frames, and simulate
// the photo (slab and contour modes) beside a reference render, with the fidelity figures.
#include <chrono>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/frame.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "plan_image.hpp"
#include "preview.hpp"
#include "render_stack.hpp"

namespace lightpaint::cli {
namespace {

struct DemoArgs {
  std::string out = "out/demo";
  std::string model;
  int planes = 120;
  std::string image_size = "1920x1080";
  std::string up;  // empty: y for the bundled dragon (a y-up file), z for --model
  bool json = false;
};

int run_demo(const DemoArgs& args) {
  if (args.planes < 2 || args.planes > 100000) throw InputError("--planes takes 2 to 100000");
  const std::string model = args.model.empty() ? default_model_path() : args.model;
  const auto start = std::chrono::steady_clock::now();
  const LoadedModel loaded = load_model(model);
  const MeshReport report = validate(loaded.mesh);

  // Plan the sweep (default options: iPad Pro, 200 mm), the model upright.
  PlanOptions plan_options;
  plan_options.model_up = parse_up(!args.up.empty() ? args.up : args.model.empty() ? "y" : "z");
  const Plan plan = plan_with_progress(loaded.mesh, plan_options);
  const Mesh scaled = scaled_model(loaded.mesh, plan.scale);

  auto t0 = std::chrono::steady_clock::now();
  Slicer slicer(scaled);
  const double build_ms = ms_since(t0);

  // Contours at evenly chosen lit stations: what the display shows there.
  std::vector<std::size_t> lit;
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    if (plan.stations[k].lit) lit.push_back(k);
  }
  if (lit.empty()) throw Error("the plan has no lit station");
  std::vector<Contour> stack(args.planes);
  Progress progress("slicing", stack.size());
  double slice_ms = 0, length = 0;
  std::size_t loops = 0, open = 0;
  for (int i = 0; i < args.planes; ++i) {
    const Station& st = plan.stations[lit[(lit.size() - 1) * static_cast<std::size_t>(i) /
                                          static_cast<std::size_t>(args.planes - 1)]];
    const Vec3d n = st.T_model_display.linear().col(2);
    t0 = std::chrono::steady_clock::now();
    slicer.slice(Plane{n, n.dot(st.T_model_display.translation())}, stack[i]);
    slice_ms += ms_since(t0);
    length += stack[i].length();
    loops += stack[i].closed_count();
    open += stack[i].size() - stack[i].closed_count();
    progress.update(i + 1);
  }

  std::filesystem::create_directories(args.out);
  const std::string image_path = (std::filesystem::path(args.out) / "contour_stack.png").string();
  // Three-quarter view from the side of the sweep, slightly above.
  const Vec3d view =
      -plan.obb.axes.col(2) - 0.6 * plan.obb.axes.col(0) - 0.5 * plan.obb.axes.col(1);
  write_image(image_path, render_contour_stack(stack, 1200, 900, view));
  const std::string plan_path = (std::filesystem::path(args.out) / "plan.json").string();
  const std::string plan_image = (std::filesystem::path(args.out) / "plan.png").string();
  write_text_file(plan_path, plan_to_json(plan, std::filesystem::absolute(model).string()));
  write_image(plan_image, render_plan(plan, scaled, 1200, 900));

  // Every lit display frame (slice + draw), three of them written out.
  DisplayModel display = display_model(plan.display.name);
  display.spec = plan.display;
  FrameRenderer renderer(scaled, display);
  Frame frame;
  double frame_ms = 0, frame_max_ms = 0;
  std::vector<std::string> frame_images;
  {
    Progress bar("frames", lit.size());
    for (std::size_t k = 0; k < lit.size(); ++k) {
      t0 = std::chrono::steady_clock::now();
      renderer.render(plan.stations[lit[k]].T_model_display, frame);
      const double ms = ms_since(t0);
      frame_ms += ms;
      frame_max_ms = std::max(frame_max_ms, ms);
      for (int q = 1; q <= 3; ++q)
        if (k == lit.size() * static_cast<std::size_t>(q) / 4) {
          const std::string name =
              (std::filesystem::path(args.out) / ("frame_" + std::to_string(25 * q) + ".png"))
                  .string();
          write_image(name, frame.to_image());
          frame_images.push_back(name);
        }
      bar.update(k + 1);
    }
  }

  // The photo before the shoot, in both modes, from three-quarter.
  auto out_file = [&](const char* name) {
    return (std::filesystem::path(args.out) / name).string();
  };
  PreviewArgs pa;
  pa.plan = plan_path;
  pa.image_size = args.image_size;
  pa.view = "three-quarter";
  pa.mode = "slab";
  pa.out = out_file("photo.png");
  pa.reference = out_file("reference.png");
  pa.compare = out_file("compare.png");
  const PreviewResult slab = run_preview(pa);
  PreviewArgs pc = pa;
  pc.mode = "contour";
  pc.out = out_file("photo_contour.png");
  pc.reference.clear();
  pc.compare.clear();
  const PreviewResult contour = run_preview(pc);

  nlohmann::json j = {
      {"model", model},
      {"triangles", report.triangles},
      {"vertices", report.vertices},
      {"closed", report.closed()},
      {"components", report.components},
      {"bbox_min", to_json(report.bbox.min)},
      {"bbox_max", to_json(report.bbox.max)},
      {"plan",
       {{"file", plan_path},
        {"image", plan_image},
        {"gamma", plan.gamma},
        {"coverage", plan.coverage},
        {"sweep_valid", plan.sweep_valid},
        {"fits_display", plan.fits_display},
        {"stations", plan.stations.size()},
        {"path_length_mm", plan.path_length_m * 1e3},
        {"seconds", plan.seconds},
        {"notes", plan.notes}}},
      {"planes", args.planes},
      {"method", to_string(slicer.method())},
      {"build_ms", build_ms},
      {"mean_slice_ms", slice_ms / args.planes},
      {"closed_loops", loops},
      {"open_chains", open},
      {"total_contour_length", length},
      {"image", image_path},
      {"frames",
       {{"count", lit.size()},
        {"mean_ms", frame_ms / static_cast<double>(lit.size())},
        {"max_ms", frame_max_ms},
        {"images", frame_images}}},
      {"preview", preview_json(pa, slab)},
      {"preview_contour", preview_json(pc, contour)},
      {"photo", pa.out},
      {"reference", pa.reference},
      {"compare", pa.compare},
      {"seconds", ms_since(start) / 1000.0},
  };
  write_text_file(std::filesystem::path(args.out) / "report.json", json_text(j, 2) + "\n");
  if (args.json) {
    print_json(j);
    return 0;
  }
  std::cout << "model     " << model << ": " << report.triangles << " triangles, "
            << (report.closed() ? "closed" : "not closed") << ", " << report.components
            << " component(s)\n"
            << "plan      " << plan.stations.size() << " stations over " << plan.path_length_m * 1e3
            << " mm, gamma " << plan.gamma << ", coverage " << plan.coverage << ", sweep "
            << (plan.sweep_valid ? "valid" : "FOLDS") << " (" << plan.seconds << " s)\n"
            << "slicing   " << args.planes << " display stations with "
            << to_string(slicer.method()) << ": build " << build_ms << " ms, "
            << slice_ms / args.planes << " ms per plane\n"
            << "contours  " << loops << " closed loops, " << open << " open chains\n"
            << "frames    " << lit.size() << " display frames, " << frame_ms / lit.size()
            << " ms each on average (slice + draw at " << display.spec.width_px << " x "
            << display.spec.height_px << ")\n";
  const ExposureFigures& fs = slab.figures;
  const ExposureFigures& fc = contour.figures;
  std::printf(
      "photo     %zu frames, %.1f s exposure, three-quarter view (%s)\n"
      "          slab mode:    p95 error %.3f mm, coverage %.4f, silhouette IoU %.4f, "
      "brightness CV %.3f, haze %.3f\n"
      "          contour mode: p95 error %.3f mm, coverage %.4f, silhouette IoU %.4f\n",
      fs.frames, fs.exposure_s, args.image_size.c_str(), fs.p95_error_mm, fs.coverage,
      fs.silhouette_iou, fs.brightness_cv, fs.haze, fc.p95_error_mm, fc.coverage,
      fc.silhouette_iou);
  std::cout << "wrote     " << image_path << ", " << plan_image << ", " << plan_path << ", "
            << pa.out << ", " << pa.reference << ", " << pa.compare << ", " << pc.out
            << ", three frames and " << args.out << "/report.json\n";
  return 0;
}

}  // namespace

void add_demo(CLI::App& app, Action& run) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the main job on the bundled model");
  cmd->add_option("--out", a->out, "output folder")->capture_default_str();
  cmd->add_option("--model", a->model, "another model instead of the bundled dragon");
  cmd->add_option("--planes", a->planes, "number of slicing planes")->capture_default_str();
  cmd->add_option("--up", a->up,
                  "the model's up axis, as for plan (default: y for the bundled dragon, which is "
                  "y-up; z for --model)");
  cmd->add_option("--image-size", a->image_size, "the simulated photo's size, WIDTHxHEIGHT")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print the report as JSON");
  cmd->callback([a, &run] { run = [a] { return run_demo(*a); }; });
}

}  // namespace lightpaint::cli
