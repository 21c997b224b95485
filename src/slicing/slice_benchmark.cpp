#include "lightpaint/slicing/slice_benchmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/text.hpp"
#include "lightpaint/slicing/octree.hpp"

namespace lightpaint {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<int> octree_levels(const SliceBenchmarkOptions& o) {
  if (!o.octree_study) return {o.octree_level};
  return {0, 1, 2, 3, 4, 5, 6, 7};
}

}  // namespace

SliceTimings time_slicer(const Mesh& mesh, const SlicerOptions& options,
                         const std::vector<Plane>& planes, int repeat,
                         const std::function<void()>& tick) {
  SliceTimings s;
  if (planes.empty() || repeat < 1) throw InputError("time_slicer: no plane or no run");
  auto t0 = std::chrono::steady_clock::now();
  Slicer slicer(mesh, options);
  s.build_ms = ms_since(t0);
  s.octree_level = slicer.octree_level();
  s.memory_mb = static_cast<double>(slicer.memory_bytes()) / (1 << 20);
  Contour contour;
  std::vector<double> best(planes.size(), 1e300);
  s.lengths.resize(planes.size());
  std::size_t crossed = 0;
  for (int r = 0; r < repeat; ++r) {
    for (std::size_t i = 0; i < planes.size(); ++i) {
      t0 = std::chrono::steady_clock::now();
      slicer.slice(planes[i], contour);
      best[i] = std::min(best[i], ms_since(t0));
      if (r == 0) {
        s.lengths[i] = contour.length();
        crossed += contour.triangles_crossed;
      }
      if (tick) tick();
    }
  }
  std::sort(best.begin(), best.end());
  const std::size_t n = best.size();
  double sum = 0;
  for (double x : best) sum += x;
  s.mean_ms = sum / static_cast<double>(n);
  s.median_ms = n % 2 ? best[n / 2] : 0.5 * (best[n / 2 - 1] + best[n / 2]);
  s.p95_ms = best[std::min(n - 1, static_cast<std::size_t>(0.95 * static_cast<double>(n)))];
  s.min_ms = best.front();
  s.max_ms = best.back();
  s.mean_crossed = static_cast<double>(crossed) / static_cast<double>(n);
  return s;
}

std::size_t slice_benchmark_runs(const SliceBenchmarkOptions& o, std::size_t planes) {
  std::size_t runs = 0;
  for (SliceMethod m : o.methods) runs += m == SliceMethod::octree ? octree_levels(o).size() : 1;
  return runs * planes * static_cast<std::size_t>(std::max(o.repeat, 0));
}

SliceBenchmark benchmark_slicing(const Mesh& mesh, const std::vector<Plane>& planes,
                                 const SliceBenchmarkOptions& o,
                                 const std::function<void()>& tick) {
  if (o.methods.empty()) throw InputError("the benchmark names no slicing method");
  if (o.repeat < 1) throw InputError("the benchmark needs at least one run per plane");
  if (!(o.fps > 0 && o.fps <= 10000)) throw InputError("the frame rate must be in (0, 10000]");
  if (planes.empty()) throw InputError("the benchmark has no plane to slice");
  SliceBenchmark b;
  // A method keeps up when 95% of its planes take less than one frame (drawing and sending come
  // on top: this is a lower bound on what is needed).
  b.frame_budget_ms = 1000.0 / o.fps;
  auto add = [&](SliceMethod m, std::string name, SliceTimings t) {
    if (!b.rows.empty()) {
      const std::vector<double>& ref = b.rows.front().timings.lengths;
      for (std::size_t i = 0; i < planes.size(); ++i)
        b.max_relative_length_difference =
            std::max(b.max_relative_length_difference,
                     std::abs(t.lengths[i] - ref[i]) / std::max(ref[i], 1e-300));
    }
    const bool realtime = t.p95_ms < b.frame_budget_ms;
    b.rows.push_back({std::move(name), m, std::move(t), realtime});
  };
  for (SliceMethod requested : o.methods) {
    const SliceMethod m = requested == SliceMethod::automatic ? SliceMethod::bvh : requested;
    if (m != SliceMethod::octree) {
      add(m, std::string(to_string(m)),
          time_slicer(mesh, SlicerOptions{m}, planes, o.repeat, tick));
      continue;
    }
    for (int level : octree_levels(o)) {
      SliceTimings t = time_slicer(mesh, SlicerOptions{m, level}, planes, o.repeat, tick);
      const std::string name = "octree L" + std::to_string(t.octree_level);
      add(m, name, std::move(t));
    }
  }
  b.best_octree = b.rows.size();
  for (std::size_t i = 0; i < b.rows.size(); ++i)
    if (b.rows[i].method == SliceMethod::octree &&
        (b.best_octree == b.rows.size() ||
         b.rows[i].timings.mean_ms < b.rows[b.best_octree].timings.mean_ms))
      b.best_octree = i;
  return b;
}

std::vector<Plane> read_planes_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot open planes file '" + file.string() + "'");
  std::vector<Plane> planes;
  std::string line;
  const std::string name = file.string();
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream s(line);
    double nx, ny, nz, d;
    std::string rest;
    if (!(s >> nx >> ny >> nz >> d) || (s >> rest))
      throw InputError(name + ":" + std::to_string(number) +
                       ": expected four numbers 'nx ny nz d', got '" + line + "'");
    try {
      planes.push_back(Plane::from_normal_offset(Vec3d(nx, ny, nz), d));
    } catch (const InputError& e) {
      throw InputError(name + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  if (planes.empty()) throw InputError("planes file '" + name + "' holds no plane");
  return planes;
}

namespace {

nlohmann::json row_json(const SliceBenchmarkRow& r) {
  const SliceTimings& s = r.timings;
  return {{"build_ms", s.build_ms},
          {"mean_ms", s.mean_ms},
          {"median_ms", s.median_ms},
          {"p95_ms", s.p95_ms},
          {"min_ms", s.min_ms},
          {"max_ms", s.max_ms},
          {"mean_triangles_crossed", s.mean_crossed},
          {"memory_mb", s.memory_mb},
          {"realtime", r.realtime}};
}

}  // namespace

nlohmann::json slice_benchmark_json(const SliceBenchmark& b, std::size_t triangles,
                                    bool octree_study) {
  nlohmann::json out = {{"triangles", triangles}, {"frame_budget_ms", b.frame_budget_ms}};
  nlohmann::json methods = nlohmann::json::object(), study = nlohmann::json::object();
  for (const SliceBenchmarkRow& r : b.rows) {
    if (r.method != SliceMethod::octree)
      methods[std::string(to_string(r.method))] = row_json(r);
    else
      study[std::to_string(r.timings.octree_level)] = row_json(r);
  }
  if (b.best_octree < b.rows.size()) {
    nlohmann::json r = row_json(b.rows[b.best_octree]);
    r["level"] = b.rows[b.best_octree].timings.octree_level;
    if (octree_study) {
      r["levels"] = study;
      r["chosen_by_rule"] = octree_level_for(triangles);
    }
    methods["octree"] = r;
  }
  out["methods"] = methods;
  out["max_relative_length_difference"] = b.max_relative_length_difference;
  return out;
}

std::string slice_benchmark_table(const SliceBenchmark& b, std::size_t triangles,
                                  bool octree_study) {
  std::string s;
  s += format_text("%-12s %10s %10s %10s %10s %10s  %s\n", "method", "build ms", "mean ms",
                   "median ms", "p95 ms", "crossed", "real-time");
  for (const SliceBenchmarkRow& r : b.rows) {
    const SliceTimings& t = r.timings;
    s += format_text("%-12s %10.2f %10.4f %10.4f %10.4f %10.0f  %s\n", r.name.c_str(), t.build_ms,
                     t.mean_ms, t.median_ms, t.p95_ms, t.mean_crossed, r.realtime ? "yes" : "NO");
  }
  s += format_text("real-time: 95%% of planes sliced within one frame at %g fps (%.2f ms)\n",
                   1000 / b.frame_budget_ms, b.frame_budget_ms);
  if (octree_study && b.best_octree < b.rows.size()) {
    s += format_text("octree: best level %d, the rule picks %d for this size\n",
                     b.rows[b.best_octree].timings.octree_level, octree_level_for(triangles));
  }
  s += format_text("methods agree on contour length within %.1e (relative)\n",
                   b.max_relative_length_difference);
  return s;
}

}  // namespace lightpaint
