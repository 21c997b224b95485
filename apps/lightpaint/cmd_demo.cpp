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
#include "lightpaint/live/plan_frames.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/plan_image.hpp"
#include "lightpaint/render/contour_stack.hpp"
#include "lightpaint/render/frame.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "preview.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string out = "out/demo";
  std::string model;
  int planes = 120;
  std::string image_size = "1920x1080";
  std::string up;  // empty: y for the bundled dragon (a y-up file), z for --model
  bool json = false;
};

// Every lit display frame (slice + draw), timed, three of them written out.
struct FrameFigures {
  PlanFramesFigures figures;
  std::vector<std::string> images;
  int width_px = 0, height_px = 0;
};

FrameFigures write_frames(const Mesh& scaled, const PlanFile& plan, const fs::path& out) {
  PlanFrames frames(plan, scaled, PlanFramesOptions{});
  FrameFigures r;
  r.width_px = frames.display().width_px;
  r.height_px = frames.display().height_px;
  Progress bar("frames", frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& frame = frames.draw(k);
    for (int q = 1; q <= 3; ++q)
      if (k == frames.size() * static_cast<std::size_t>(q) / 4) {
        r.images.push_back((out / ("frame_" + std::to_string(25 * q) + ".png")).string());
        write_image(r.images.back(), frame.to_image());
      }
    bar.update(k + 1);
  }
  r.figures = frames.figures();
  return r;
}

struct DemoResult {
  std::string model, plan_path, plan_image, stack_image;
  MeshReport report;
  StationSlices stack;
  std::size_t loops = 0, open = 0;
  double length = 0;
  FrameFigures frames;
  PreviewArgs slab_args, contour_args;
  Preview slab, contour;
  double seconds = 0;
};

nlohmann::json demo_json(const DemoArgs& args, const Plan& plan, const DemoResult& d) {
  nlohmann::json plan_json = plan_summary_json(plan);
  plan_json["file"] = d.plan_path;
  plan_json["image"] = d.plan_image;
  return {
      {"model", d.model},
      {"triangles", d.report.triangles},
      {"vertices", d.report.vertices},
      {"closed", d.report.closed()},
      {"components", d.report.components},
      {"bbox_min", to_json(d.report.bbox.min)},
      {"bbox_max", to_json(d.report.bbox.max)},
      {"plan", plan_json},
      {"planes", args.planes},
      {"method", d.stack.method},
      {"build_ms", d.stack.build_ms},
      {"mean_slice_ms", d.stack.slice_ms / args.planes},
      {"closed_loops", d.loops},
      {"open_chains", d.open},
      {"total_contour_length", d.length},
      {"image", d.stack_image},
      {"frames",
       {{"count", d.frames.figures.frames},
        {"mean_ms", d.frames.figures.mean_frame_ms},
        {"max_ms", d.frames.figures.max_frame_ms},
        {"images", d.frames.images}}},
      {"preview", preview_json(d.slab_args, d.slab)},
      {"preview_contour", preview_json(d.contour_args, d.contour)},
      {"photo", d.slab_args.out},
      {"reference", d.slab_args.reference},
      {"compare", d.slab_args.compare},
      {"seconds", d.seconds},
  };
}

void print_demo(const DemoArgs& args, const Plan& plan, const DemoResult& d) {
  std::cout << "model     " << d.model << ": " << d.report.triangles << " triangles, "
            << (d.report.closed() ? "closed" : "not closed") << ", " << d.report.components
            << " component(s)\n"
            << "plan      " << plan.stations.size() << " stations over " << plan.path_length_m * 1e3
            << " mm, gamma " << plan.gamma << ", coverage " << plan.coverage << ", sweep "
            << (plan.sweep_valid ? "valid" : "FOLDS") << " (" << plan.seconds << " s)\n"
            << "slicing   " << args.planes << " display stations with " << d.stack.method
            << ": build " << d.stack.build_ms << " ms, " << d.stack.slice_ms / args.planes
            << " ms per plane\n"
            << "contours  " << d.loops << " closed loops, " << d.open << " open chains\n"
            << "frames    " << d.frames.figures.frames << " display frames, "
            << d.frames.figures.mean_frame_ms << " ms each on average (slice + draw at "
            << d.frames.width_px << " x " << d.frames.height_px << ")\n";
  const ExposureFigures& fs = d.slab.photo.figures;
  const ExposureFigures& fc = d.contour.photo.figures;
  std::printf(
      "photo     %zu frames, %.1f s exposure, three-quarter view (%s)\n"
      "          slab mode:    p95 error %.3f mm, coverage %.4f, silhouette IoU %.4f, "
      "brightness CV %.3f, haze %.3f\n"
      "          contour mode: p95 error %.3f mm, coverage %.4f, silhouette IoU %.4f\n",
      fs.frames, fs.exposure_s, args.image_size.c_str(), fs.p95_error_mm, fs.coverage,
      fs.silhouette_iou, fs.brightness_cv, fs.haze, fc.p95_error_mm, fc.coverage,
      fc.silhouette_iou);
  std::cout << "wrote     " << d.stack_image << ", " << d.plan_image << ", " << d.plan_path << ", "
            << d.slab_args.out << ", " << d.slab_args.reference << ", " << d.slab_args.compare
            << ", " << d.contour_args.out << ", three frames and " << args.out << "/report.json\n";
}

int run_demo(const DemoArgs& args) {
  // What can be checked before the long part, so a typo costs no time.
  if (args.planes < 2 || args.planes > 100000) throw InputError("--planes takes 2 to 100000");
  parse_image_size(args.image_size);
  std::filesystem::create_directories(args.out);
  DemoResult d;
  d.model = args.model.empty() ? default_model_path() : args.model;
  const auto start = std::chrono::steady_clock::now();
  const LoadedModel loaded = load_model(d.model);
  d.report = validate(loaded.mesh);

  // Plan the sweep (default options: iPad Pro, 200 mm), the model upright.
  PlanOptions plan_options;
  plan_options.model_up = parse_up(!args.up.empty() ? args.up : args.model.empty() ? "y" : "z");
  const Plan plan = plan_with_progress(loaded.mesh, plan_options);
  const Mesh scaled = scaled_model(loaded.mesh, plan.scale);
  Progress bar("slicing", static_cast<std::size_t>(args.planes));
  d.stack = slice_lit_stations(scaled, plan.stations, static_cast<std::size_t>(args.planes),
                               [&](std::size_t done) { bar.update(done); });
  for (const Contour& c : d.stack.contours) {
    d.length += c.length();
    d.loops += c.closed_count();
    d.open += c.size() - c.closed_count();
  }

  auto out_file = [&](const char* name) {
    return (std::filesystem::path(args.out) / name).string();
  };
  d.stack_image = out_file("contour_stack.png");
  // Three-quarter view from the side of the sweep, slightly above.
  const Vec3d view =
      -plan.obb.axes.col(2) - 0.6 * plan.obb.axes.col(0) - 0.5 * plan.obb.axes.col(1);
  write_image(d.stack_image, render_contour_stack(d.stack.contours, 1200, 900, view));
  d.plan_path = out_file("plan.json");
  d.plan_image = out_file("plan.png");
  write_text_file(d.plan_path, plan_to_json(plan, std::filesystem::absolute(d.model).string()));
  write_image(d.plan_image, render_plan(plan, scaled, 1200, 900));
  d.frames = write_frames(scaled, read_plan(d.plan_path), args.out);

  // The photo before the shoot, in both modes, from three-quarter.
  PreviewArgs& pa = d.slab_args;
  pa.plan = d.plan_path;
  pa.image_size = args.image_size;
  pa.view = "three-quarter";
  pa.frame.mode = "slab";
  pa.out = out_file("photo.png");
  pa.reference = out_file("reference.png");
  pa.compare = out_file("compare.png");
  d.slab = run_preview(pa);
  PreviewArgs& pc = d.contour_args;
  pc = pa;
  pc.frame.mode = "contour";
  pc.out = out_file("photo_contour.png");
  pc.reference.clear();
  pc.compare.clear();
  d.contour = run_preview(pc);
  d.seconds = ms_since(start) / 1000.0;

  const nlohmann::json j = demo_json(args, plan, d);
  write_text_file(std::filesystem::path(args.out) / "report.json", json_text(j, 2) + "\n");
  if (args.json)
    print_json(j);
  else
    print_demo(args, plan, d);
  return 0;
}

}  // namespace

void add_demo(CLI::App& app, Action& run) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the main job on the bundled model");
  cmd->add_option("--out", a->out, "output folder");
  cmd->add_option("--model", a->model, "another model instead of the bundled dragon");
  cmd->add_option("--planes", a->planes, "number of slicing planes");
  cmd->add_option("--up", a->up,
                  "the model's up axis, as for plan (default: y for the bundled dragon, which is "
                  "y-up; z for --model)");
  cmd->add_option("--image-size", a->image_size, "the simulated photo's size, WIDTHxHEIGHT");
  cmd->add_flag("--json", a->json, "print the report as JSON");
  cmd->callback([a, &run] { run = [a] { return run_demo(*a); }; });
}

}  // namespace lightpaint::cli
