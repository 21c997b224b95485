#include "lightpaint/live/demo.hpp"

#include <chrono>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/mesh_validation.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/kinetic.hpp"
#include "lightpaint/live/photo.hpp"
#include "lightpaint/live/plan_frames.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/plan_image.hpp"
#include "lightpaint/render/contour_stack.hpp"
#include "lightpaint/robot/urscript.hpp"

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

// Kinetic photography of the model: planned for the TV, the viewpoint for a UR10, the program,
// and the kinetic photo beside the light painting of the same plan from the same camera.
nlohmann::json kinetic_demo(const Mesh& mesh, const DemoOptions& o, std::string& text) {
  PlanOptions po;
  po.model_up = o.up;
  po.display = display_preset("tv-50");
  po.size_m = 1.0;
  po.exposure_s = 30;
  po.kinetic = true;
  const Plan plan = plan_sweep(mesh, po, [&](const std::string& s, double f) {
    if (o.progress) o.progress("kinetic plan: " + s, static_cast<std::size_t>(f * 1000), 1000);
  });
  const fs::path plan_path = o.out / "kinetic_plan.json", kinetic_path = o.out / "kinetic.json";
  write_text_file(plan_path, plan_to_json(plan, fs::absolute(o.model).string()));
  const PlanFile pf = read_plan(plan_path);
  const Mesh scaled = scaled_model(mesh, pf.scale);
  const URArm& arm = ur_arm("ur10");
  const KineticRig rig =
      kinetic_rig("", kinetic_studio_display(), std::nullopt, kinetic_lens("", "1920x1080", 24));
  KineticOptions ko;
  ko.sweep.exposure_s = 30;
  const KineticPlan k = plan_kinetic(arm, pf, scaled, rig, ko);
  write_text_file(kinetic_path,
                  kinetic_to_json(k, rig, fs::absolute(plan_path).string(), arm.name, ko.sweep));
  const Script script = write_urscript(k.viewpoints.front().sweep, ScriptOptions{});
  write_text_file(o.out / "kinetic.script", script.text);

  PhotoOptions lp;  // the light painting of the same plan, from the virtual camera
  lp.width = o.width;
  kinetic_photo_options(read_kinetic(kinetic_path), 0, lp);
  lp.kinetic.reset();
  lp.frame.mode = FrameMode::slab;
  if (o.progress)
    lp.progress = [&](std::size_t d, std::size_t n) {
      o.progress("exposing light painting", d, n);
    };
  const Photo painted = simulate_photo(pf, scaled, lp);
  PhotoOptions kp;
  kp.width = o.width;
  kp.frame.mode = FrameMode::slab;
  if (o.progress)
    kp.progress = [&](std::size_t d, std::size_t n) { o.progress("exposing kinetic", d, n); };
  const Photo kinetic = preview_plan(kinetic_path, kp, {o.out / "kinetic_photo.png", {}, {}, {}});
  write_image(o.out / "kinetic_compare.png", side_by_side(painted.photo, kinetic.photo));
  const KineticViewpoint& v = k.viewpoints.front();
  text = format_text(
      "kinetic   the model at 1000 mm on the 50\" TV, %s, camera path %.0f mm at %.1f mm/s on a "
      "%s (%.1f s to choose)\n"
      "          kinetic photo: silhouette IoU %.4f, mean error %.3f mm, haze %.3f; the light "
      "painting of the same plan from that camera: IoU %.4f, mean error %.3f mm\n",
      v.name.c_str(), v.figures.path_length_m * 1000, v.figures.lit_speed_m_s * 1000,
      arm.name.c_str(), k.seconds, kinetic.figures.silhouette_iou, kinetic.figures.mean_error_mm,
      kinetic.figures.haze, painted.figures.silhouette_iou, painted.figures.mean_error_mm);
  nlohmann::json j = kinetic_json(k, arm);
  j["plan"] = plan_path.string();
  j["kinetic_file"] = kinetic_path.string();
  j["script"] = (o.out / "kinetic.script").string();
  j["photo"] = photo_json(kinetic, kp);
  j["light_painting_photo"] = photo_json(painted, lp);
  j["compare"] = (o.out / "kinetic_compare.png").string();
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
  std::string kinetic_text;
  const nlohmann::json kinetic =
      o.kinetic ? kinetic_demo(loaded.mesh, o, kinetic_text) : nlohmann::json();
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
            {"kinetic", kinetic},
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
    << kinetic_text << "wrote     " << stack_image.string() << ", " << plan_image.string() << ", "
    << plan_path.string() << ", " << slab_files.photo.string() << ", "
    << slab_files.reference.string() << ", " << slab_files.compare.string() << ", "
    << (o.out / "photo_contour.png").string() << ", three frames and "
    << (o.out / "report.json").string() << "\n";
  r.text = t.str();
  return r;
}

}  // namespace lightpaint
