// Path planning benchmarks: the whole plan (proxy, skeleton, backbone, candidate paths, optimiser,
// checks) on the sample models and on a 52k-triangle dragon (the size the planning issue's time
// bar is set at). Release build, one thread. Counters give gamma and the skeleton's share.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/planner.hpp"

namespace {

using namespace lightpaint;

const Mesh& mesh(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Mesh>> cache;
  auto& slot = cache[name];
  if (!slot) {
    const std::string dir = std::string(LIGHTPAINT_DATA_DIR) + "/";
    if (name == "dragon52k") {
      // The bundled dragon subdivided once (80k), then edge-collapsed to 52,000 triangles.
      slot = std::make_unique<Mesh>(
          decimate(loop_subdivide(load_model(dir + "ChineseDragon-10kv.off").mesh), 52000));
    } else {
      slot = std::make_unique<Mesh>(load_model(dir + name + ".off").mesh);
    }
  }
  return *slot;
}

void plan(benchmark::State& state, const std::string& name) {
  const Mesh& m = mesh(name);
  Plan p;
  for (auto _ : state) {
    p = plan_sweep(m);
    benchmark::DoNotOptimize(p.stations.data());
  }
  state.counters["triangles"] = static_cast<double>(m.triangles.size());
  state.counters["gamma"] = p.gamma;
  state.counters["coverage"] = p.coverage;
  state.counters["valid"] = p.sweep_valid ? 1 : 0;
  state.counters["skeleton_s"] = p.skeleton_seconds;
  state.counters["stations"] = static_cast<double>(p.stations.size());
}

const bool registered = [] {
  for (const char* name : {"triceratops", "cow", "dino", "elephant", "elephant-with-holes",
                           "ChineseDragon-10kv", "dragon52k"}) {
    benchmark::RegisterBenchmark((std::string("plan/") + name).c_str(),
                                 [n = std::string(name)](benchmark::State& s) { plan(s, n); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
