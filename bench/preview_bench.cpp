// Long-exposure simulation benchmark (issue 5's bar): a 50 s exposure at 60 fps (3000 frames)
// at 1920 x 1080 for a model of more than 100k triangles (the bundled dino, Loop-subdivided
// twice: 125,248), planned with the defaults (iPad Pro 12.9", 200 mm). The whole simulation is
// timed: frames (slice + draw at 2732 x 2048), projection into the camera, the display's black
// level, the reference render and every fidelity figure. Release build, one thread.
#include <benchmark/benchmark.h>

#include <tuple>

#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/render/exposure.hpp"

namespace {

using namespace lightpaint;

struct Scene {
  Mesh model;  // scaled to the plan's model frame
  Plan plan;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    const Mesh dino = loop_subdivide(
        loop_subdivide(load_model(std::string(LIGHTPAINT_DATA_DIR) + "/dino.off").mesh));
    PlanOptions po;
    po.exposure_s = 50;
    sc.plan = plan_sweep(dino, po);
    sc.model = scaled_model(dino, sc.plan.scale);
    return sc;
  }();
  return s;
}

void preview(benchmark::State& state, FrameMode mode, bool occlusion) {
  const Scene& sc = scene();
  DisplayModel display = display_model(sc.plan.display.name);
  display.spec = sc.plan.display;
  PinholeCamera camera = full_frame_camera(1920, 1080);
  place_camera(camera, View::three_quarter, sc.model.positions, sc.plan.stations);
  ExposureOptions o;
  o.frame.mode = mode;
  o.occlusion = occlusion;
  Exposure ex;
  for (auto _ : state) {
    ex = simulate_exposure(sc.model, display, sc.plan.stations, sc.plan.fps, camera, o);
    benchmark::DoNotOptimize(ex.light.data());
  }
  const ExposureFigures& f = ex.figures;
  state.counters["triangles"] = static_cast<double>(sc.model.triangles.size());
  state.counters["frames"] = static_cast<double>(f.frames);
  state.counters["lit_px_per_frame"] = f.mean_lit_pixels;
  state.counters["p95_error_mm"] = f.p95_error_mm;
  state.counters["coverage"] = f.coverage;
  state.counters["silhouette_iou"] = f.silhouette_iou;
  state.counters["haze"] = f.haze;
}

const bool registered = [] {
  for (const auto& [name, mode, occlusion] :
       {std::tuple{"preview/dino125k/contour", FrameMode::contour, false},
        std::tuple{"preview/dino125k/slab", FrameMode::slab, false},
        std::tuple{"preview/dino125k/slab+occlusion", FrameMode::slab, true}})
    benchmark::RegisterBenchmark(
        name, [mode, occlusion](benchmark::State& s) { preview(s, mode, occlusion); })
        ->Unit(benchmark::kSecond)
        ->Iterations(1);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
