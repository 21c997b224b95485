// The live loop's figures (issue 15's bars), Release, in real time on the bundled dragon planned
// with the defaults (iPad Pro 12.9", 2732 x 2048):
// - pose arrival -> frame ready to send, p50/p99/max, with poses at 500 Hz for 60 s, on the
//   dragon and on the dragon Loop-subdivided 4 times (5.1M triangles, more than the 3.3M bar);
// - bytes per lit frame on the wire, contour and slab mode, for every lit station;
// - how far the light lands from the display's true place along the path, with 50 ms of
//   injected delay at 20 mm/s (1 mm uncompensated), with and without prediction.
// The display is the simulated 60 Hz one (live_loop.hpp); the browser's figures come from
// tests/live/browser_test.py (make bench runs it).
#include <benchmark/benchmark.h>

#include <algorithm>

#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/live/wire.hpp"
#include "lightpaint/planning/planner.hpp"

namespace {

using namespace lightpaint;

struct Scene {
  Plan plan;
  Mesh model, big;  // in the plan's model frame
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    const Mesh dragon =
        load_model(std::string(LIGHTPAINT_DATA_DIR) + "/ChineseDragon-10kv.off").mesh;
    sc.plan = plan_sweep(dragon, PlanOptions{});
    sc.model = scaled_model(dragon, sc.plan.scale);
    sc.big = sc.model;
    for (int k = 0; k < 4; ++k) sc.big = loop_subdivide(sc.big);
    return sc;
  }();
  return s;
}

LiveScene live_scene(const Mesh& model, FrameMode mode = FrameMode::contour) {
  const Scene& sc = scene();
  LiveScene ls;
  ls.model = &model;
  ls.display = display_model(sc.plan.display.name);
  ls.display.spec = sc.plan.display;
  ls.stations = sc.plan.stations;
  ls.T_base_model = sc.plan.T_base_model;
  ls.frame.mode = mode;
  return ls;
}

void ready_latency(benchmark::State& state, bool big) {
  const Scene& sc = scene();
  LiveLoop loop(live_scene(big ? sc.big : sc.model));
  LiveSummary sum;
  for (auto _ : state) {
    // The whole path in 60 s, poses at 500 Hz.
    const double speed = (loop.path().end() - loop.path().start()) / 60.0;
    ScheduledStream stream(
        plan_speed_source(loop.path(), speed, loop.lit_start(), loop.lit_end(), 500));
    SimulatedDisplay display(60, std::chrono::milliseconds(2));
    LiveOptions o;
    o.expected_frames = 31000;
    sum = loop.run(stream, display, o);
  }
  state.counters["triangles"] = static_cast<double>((big ? sc.big : sc.model).triangles.size());
  state.counters["poses"] = static_cast<double>(sum.samples);
  state.counters["lit"] = static_cast<double>(sum.lit);
  state.counters["ready_p50_ms"] = sum.ready_ms.p50;
  state.counters["ready_p99_ms"] = sum.ready_ms.p99;
  state.counters["ready_max_ms"] = sum.ready_ms.max;
  state.counters["late_wakes"] = static_cast<double>(sum.late_wakes);
  state.counters["realtime"] = sum.realtime ? 1 : 0;
}

void bandwidth(benchmark::State& state, FrameMode mode) {
  const Scene& sc = scene();
  DisplayModel d = display_model(sc.plan.display.name);
  d.spec = sc.plan.display;
  FrameOptions fo;
  fo.mode = mode;
  FrameRenderer renderer(sc.model, d, fo);
  VectorFrame v;
  std::vector<std::uint8_t> bytes;
  std::vector<double> sizes;
  for (auto _ : state) {
    sizes.clear();
    const std::vector<Station>& st = sc.plan.stations;
    for (std::size_t i = 0; i < st.size(); ++i) {
      if (!st[i].lit) continue;
      const Pose* prev = i > 0 ? &st[i - 1].T_model_display : nullptr;
      const Pose* next = i + 1 < st.size() ? &st[i + 1].T_model_display : nullptr;
      renderer.render_vector(st[i].T_model_display, v, prev, next);
      encode_frame(WireHeader{i, true, 0, 0}, v, bytes);
      sizes.push_back(static_cast<double>(bytes.size()));
    }
  }
  const Percentiles p = percentiles(sizes);
  state.counters["frames"] = static_cast<double>(p.count);
  state.counters["median_kb"] = p.p50 / 1000;
  state.counters["p99_kb"] = p.p99 / 1000;
  state.counters["max_kb"] = p.max / 1000;
  state.counters["mb_per_s_at_60fps"] = p.p50 * 60 / 1e6;
}

void prediction(benchmark::State& state, bool predict) {
  const Scene& sc = scene();
  LiveLoop loop(live_scene(sc.model));
  LiveSummary sum;
  for (auto _ : state) {
    ScheduledStreamOptions so;
    so.delay = std::chrono::milliseconds(50);
    ScheduledStream stream(
        plan_speed_source(loop.path(), 0.020, loop.lit_start(), loop.lit_end(), 500), so);
    SimulatedDisplay display(60, std::chrono::milliseconds(2));
    LiveOptions o;
    o.auto_latency = true;
    o.predict = predict;
    sum = loop.run(stream, display, o);
  }
  state.counters["presented"] = static_cast<double>(sum.presented);
  state.counters["mean_displacement_mm"] = sum.mean_displacement_mm;
  state.counters["max_displacement_mm"] = sum.max_displacement_mm;
  state.counters["photon_p50_ms"] = sum.photon_ms.p50;
  state.counters["photon_p99_ms"] = sum.photon_ms.p99;
}

BENCHMARK_CAPTURE(ready_latency, dragon, false)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(ready_latency, dragon_5M, true)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(bandwidth, contour, FrameMode::contour)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(bandwidth, slab, FrameMode::slab)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(prediction, predicted, true)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(prediction, not_predicted, false)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
