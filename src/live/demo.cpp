#include "lightpaint/live/demo.hpp"

#include <chrono>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/live/plan_frames.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/plan_image.hpp"
#include "lightpaint/render/contour_stack.hpp"

namespace lightpaint {
namespace {

namespace fs = std::filesystem;

struct Frames {
  PlanFramesFigures figures;
  std::vector<std::string> images;
  int width_px = 0, height_px = 0;
};

// Every lit display frame (slice + draw), timed, three of them written out.
Frames write_frames(const Mesh& scaled, const PlanFile& plan, const DemoOptions& o) {
  PlanFrames frames(plan, scaled, PlanFramesOptions{});
  Frames r;
  r.width_px = frames.display().width_px;
  r.height_px = frames.display().height_px;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& frame = frames.draw(k);
    for (int q = 1; q <= 3; ++q)
      if (k == frames.size() * static_cast<std::size_t>(q) / 4) {
        r.images.push_back((o.out / ("frame_" + std::to_string(25 * q) + ".png")).string());
        write_image(r.images.back(), frame.to_image());
      }
    if (o.progress) o.progress("frames", k + 1, frames.size());
  }
  r.figures = frames.figures();
  return r;
}

// The photo from three-quarter in `mode`, its figures as `lightpaint preview --json` prints them.
nlohmann::json photo(const fs::path& plan, const DemoOptions& o, FrameMode mode,
                     const PhotoFiles& files, ExposureFigures& figures) {
  PhotoOptions po;
  po.width = o.width;
  po.height = o.height;
  po.view = View::three_quarter;
  po.frame.mode = mode;
  const std::string stage = "exposing " + std::string(to_string(mode));
  if (o.progress) po.progress = [&](std::size_t d, std::size_t n) { o.progress(stage, d, n); };
  const Photo p = preview_plan(plan, po, files);
  figures = p.figures;
  nlohmann::json j = photo_json(p, po);
  j["plan"] = plan.string();
  j["pose_log"] = j["frame_log"] = "";
  return j;
}

}  // namespace

DemoReport run_demo(const DemoOptions& o) {
  if (o.planes < 2 || o.planes > 100000) throw InputError("--planes takes 2 to 100000");
  const PhotoFiles slab_files{
      o.out / "photo.png", o.out / "reference.png", o.out / "compare.png", {}};
  fs::create_directories(o.out);
  const auto start = std::chrono::steady_clock::now();
  const LoadedModel loaded = load_model(o.model);
  const MeshReport report = validate(loaded.mesh);

  // Plan the sweep (default options: iPad Pro, 200 mm), the model upright.
  PlanOptions plan_options;
  plan_options.model_up = o.up;
  const Plan plan = plan_sweep(loaded.mesh, plan_options, [&](const std::string& s, double f) {
    if (o.progress) o.progress("plan: " + s, static_cast<std::size_t>(f * 1000), 1000);
  });
  const Mesh scaled = scaled_model(loaded.mesh, plan.scale);
  const StationSlices stack = slice_lit_stations(scaled, plan.stations, o.planes, [&](auto done) {
    if (o.progress) o.progress("slicing", done, o.planes);
  });
  double length = 0;
  std::size_t loops = 0, open = 0;
  for (const Contour& c : stack.contours) {
    length += c.length();
    loops += c.closed_count();
    open += c.size() - c.closed_count();
  }
  // The stack seen from three-quarter, from the side of the sweep, slightly above.
  const Vec3d view =
      -plan.obb.axes.col(2) - 0.6 * plan.obb.axes.col(0) - 0.5 * plan.obb.axes.col(1);
  const fs::path stack_image = o.out / "contour_stack.png", plan_path = o.out / "plan.json",
                 plan_image = o.out / "plan.png";
  write_image(stack_image, render_contour_stack(stack.contours, 1200, 900, view));
  write_text_file(plan_path, plan_to_json(plan, fs::absolute(o.model).string()));
  write_image(plan_image, render_plan(plan, scaled, 1200, 900));
  const Frames frames = write_frames(scaled, read_plan(plan_path), o);

  ExposureFigures fs_, fc;
  const nlohmann::json slab = photo(plan_path, o, FrameMode::slab, slab_files, fs_);
  const nlohmann::json contour =
      photo(plan_path, o, FrameMode::contour, {o.out / "photo_contour.png", {}, {}, {}}, fc);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json plan_json = plan_summary_json(plan);
  plan_json["file"] = plan_path.string();
  plan_json["image"] = plan_image.string();
  const Vec3d lo = report.bbox.min, hi = report.bbox.max;
  DemoReport r;
  r.json = {{"model", o.model.string()},
            {"triangles", report.triangles},
            {"vertices", report.vertices},
            {"closed", report.closed()},
            {"components", report.components},
            {"bbox_min", {lo.x(), lo.y(), lo.z()}},
            {"bbox_max", {hi.x(), hi.y(), hi.z()}},
            {"plan", plan_json},
            {"planes", o.planes},
            {"method", stack.method},
            {"build_ms", stack.build_ms},
            {"mean_slice_ms", stack.slice_ms / static_cast<double>(o.planes)},
            {"closed_loops", loops},
            {"open_chains", open},
            {"total_contour_length", length},
            {"image", stack_image.string()},
            {"frames",
             {{"count", frames.figures.frames},
              {"mean_ms", frames.figures.mean_frame_ms},
              {"max_ms", frames.figures.max_frame_ms},
              {"images", frames.images}}},
            {"preview", slab},
            {"preview_contour", contour},
            {"photo", slab_files.photo.string()},
            {"reference", slab_files.reference.string()},
            {"compare", slab_files.compare.string()},
            {"seconds", seconds}};
  write_text_file(o.out / "report.json",
                  r.json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  std::ostringstream t;
  t << "model     " << o.model.string() << ": " << report.triangles << " triangles, "
    << (report.closed() ? "closed" : "not closed") << ", " << report.components << " component(s)\n"
    << "plan      " << plan.stations.size() << " stations over " << plan.path_length_m * 1e3
    << " mm, gamma " << plan.gamma << ", coverage " << plan.coverage << ", sweep "
    << (plan.sweep_valid ? "valid" : "FOLDS") << " (" << plan.seconds << " s)\n"
    << "slicing   " << o.planes << " display stations with " << stack.method << ": build "
    << stack.build_ms << " ms, " << stack.slice_ms / static_cast<double>(o.planes)
    << " ms per plane\n"
    << "contours  " << loops << " closed loops, " << open << " open chains\n"
    << "frames    " << frames.figures.frames << " display frames, " << frames.figures.mean_frame_ms
    << " ms each on average (slice + draw at " << frames.width_px << " x " << frames.height_px
    << ")\n"
    << format_text(
           "photo     %zu frames, %.1f s exposure, three-quarter view (%dx%d)\n"
           "          slab mode:    p95 error %.3f mm, coverage %.4f, silhouette IoU %.4f, "
           "brightness CV %.3f, haze %.3f\n"
           "          contour mode: p95 error %.3f mm, coverage %.4f, silhouette IoU %.4f\n",
           fs_.frames, fs_.exposure_s, o.width, o.height, fs_.p95_error_mm, fs_.coverage,
           fs_.silhouette_iou, fs_.brightness_cv, fs_.haze, fc.p95_error_mm, fc.coverage,
           fc.silhouette_iou)
    << "wrote     " << stack_image.string() << ", " << plan_image.string() << ", "
    << plan_path.string() << ", " << slab_files.photo.string() << ", "
    << slab_files.reference.string() << ", " << slab_files.compare.string() << ", "
    << (o.out / "photo_contour.png").string() << ", three frames and "
    << (o.out / "report.json").string() << "\n";
  r.text = t.str();
  return r;
}

}  // namespace lightpaint
