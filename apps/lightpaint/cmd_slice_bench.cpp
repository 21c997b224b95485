// lightpaint slice-bench MODEL: is this model real-time on this machine, with which method?
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/octree.hpp"
#include "lightpaint/slicing/plane_sets.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint::cli {
namespace {

struct BenchArgs {
  std::string model;
  int planes = 100;
  std::uint64_t seed = 1;
  std::string planes_file;
  bool sweep = false;
  double size_mm = 200;
  double step_mm = 0.2;
  std::string methods = "traversal,octree,bvh";
  int octree_level = -1;
  bool octree_study = false;
  int subdivide = 0;
  int repeat = 3;
  double fps = 60;
  bool json = false;
};

std::vector<Plane> read_planes(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError("cannot open planes file '" + file + "'");
  std::vector<Plane> planes;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::istringstream s(line);
    double nx, ny, nz, d;
    std::string rest;
    if (!(s >> nx >> ny >> nz >> d) || (s >> rest)) {
      throw InputError(file + ":" + std::to_string(number) +
                       ": expected four numbers 'nx ny nz d', got '" + line + "'");
    }
    try {
      planes.push_back(Plane::from_normal_offset(Vec3d(nx, ny, nz), d));
    } catch (const InputError& e) {
      throw InputError(file + ":" + std::to_string(number) + ": " + e.what());
    }
  }
  if (planes.empty()) throw InputError("planes file '" + file + "' holds no plane");
  return planes;
}

struct Stats {
  double build_ms = 0;
  double mean_ms = 0, median_ms = 0, p95_ms = 0, min_ms = 0, max_ms = 0;
  double mean_crossed = 0;
  double memory_mb = 0;
  std::vector<double> lengths;
};

Stats measure(const Mesh& mesh, const SlicerOptions& options, const std::vector<Plane>& planes,
              int repeat, Progress& progress, std::size_t& done, int& level_out) {
  Stats s;
  auto t0 = std::chrono::steady_clock::now();
  Slicer slicer(mesh, options);
  s.build_ms = ms_since(t0);
  level_out = slicer.octree_level();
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
      progress.update(++done);
    }
  }
  // Per plane, the best of `repeat` runs: the machine's noise only ever adds time.
  std::vector<double> sorted = best;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  double sum = 0;
  for (double x : sorted) sum += x;
  s.mean_ms = sum / n;
  s.median_ms = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  s.p95_ms = sorted[std::min(n - 1, static_cast<std::size_t>(0.95 * n))];
  s.min_ms = sorted.front();
  s.max_ms = sorted.back();
  s.mean_crossed = static_cast<double>(crossed) / n;
  return s;
}

void check_bench_args(const BenchArgs& args) {
  if (args.planes < 1) throw InputError("--planes must be at least 1");
  if (args.repeat < 1) throw InputError("--repeat must be at least 1");
  if (!(args.fps > 0) || args.fps > 10000) throw InputError("--fps takes a rate in (0, 10000]");
  if (args.subdivide < 0 || args.subdivide > 5) throw InputError("--subdivide takes 0 to 5");
  if (!(args.size_mm > 0) || !(args.step_mm > 0)) {
    throw InputError("--size-mm and --step-mm must be positive");
  }
  if (args.sweep && !args.planes_file.empty()) {
    throw InputError("--sweep and --planes-file choose the planes differently: give one");
  }
}

std::vector<SliceMethod> bench_methods(const std::string& list) {
  std::vector<SliceMethod> methods;
  {
    std::stringstream s(list);
    std::string name;
    while (std::getline(s, name, ',')) {
      const SliceMethod m = parse_slice_method(name);
      methods.push_back(m == SliceMethod::automatic ? SliceMethod::bvh : m);
    }
    if (methods.empty()) throw InputError("--methods names no method");
  }
  return methods;
}

struct BenchLine {
  std::string name;
  Stats stats;
};

void print_bench(const BenchArgs& args, const Mesh& mesh, std::size_t planes,
                 const nlohmann::json& out, const std::vector<BenchLine>& lines, double budget_ms,
                 double max_rel_diff) {
  std::printf("%s: %zu triangles, %zu %s planes, best of %d runs per plane\n", args.model.c_str(),
              mesh.triangles.size(), planes, out["plane_source"].get<std::string>().c_str(),
              args.repeat);
  std::printf("%-12s %10s %10s %10s %10s %10s  %s\n", "method", "build ms", "mean ms", "median ms",
              "p95 ms", "crossed", "real-time");
  for (const BenchLine& l : lines) {
    std::printf("%-12s %10.2f %10.4f %10.4f %10.4f %10.0f  %s\n", l.name.c_str(), l.stats.build_ms,
                l.stats.mean_ms, l.stats.median_ms, l.stats.p95_ms, l.stats.mean_crossed,
                l.stats.p95_ms < budget_ms ? "yes" : "NO");
  }
  std::printf("real-time: 95%% of planes sliced within one frame at %g fps (%.2f ms)\n", args.fps,
              budget_ms);
  if (args.octree_study) {
    std::printf("octree: best level %d, the rule picks %d for this size\n",
                out["methods"]["octree"]["level"].get<int>(),
                octree_level_for(mesh.triangles.size()));
  }
  std::printf("methods agree on contour length within %.1e (relative)\n", max_rel_diff);
}

int run_bench(const BenchArgs& args) {
  check_bench_args(args);
  const std::vector<SliceMethod> methods = bench_methods(args.methods);
  Mesh mesh = load_model(args.model).mesh;
  for (int i = 0; i < args.subdivide; ++i) mesh = loop_subdivide(mesh);
  const std::vector<Plane> planes = !args.planes_file.empty() ? read_planes(args.planes_file)
                                    : args.sweep ? sweep_planes(mesh, args.size_mm, args.step_mm)
                                                 : random_planes(mesh, args.planes, args.seed);

  std::vector<int> levels;
  if (args.octree_study) {
    for (int l = 0; l <= 7; ++l) levels.push_back(l);
  } else {
    levels.push_back(args.octree_level);
  }
  std::size_t runs = 0;
  for (SliceMethod m : methods) runs += m == SliceMethod::octree ? levels.size() : 1;
  Progress progress("slice-bench", runs * planes.size() * args.repeat);
  std::size_t done = 0;

  nlohmann::json out = {{"model", args.model},
                        {"triangles", mesh.triangles.size()},
                        {"planes", planes.size()},
                        {"plane_source", !args.planes_file.empty() ? "file"
                                         : args.sweep              ? "sweep"
                                                                   : "random"},
                        {"repeat", args.repeat}};
  nlohmann::json json_methods = nlohmann::json::object();
  std::vector<double> reference;
  double max_rel_diff = 0;
  auto compare = [&](const Stats& s) {
    if (reference.empty()) {
      reference = s.lengths;
      return;
    }
    for (std::size_t i = 0; i < planes.size(); ++i) {
      const double scale = std::max(reference[i], 1e-300);
      max_rel_diff = std::max(max_rel_diff, std::abs(s.lengths[i] - reference[i]) / scale);
    }
  };
  // A method keeps up when 95% of its planes take less than one frame (the rest of the frame's
  // work, drawing and sending, comes on top: this is a lower bound on what is needed).
  const double budget_ms = 1000.0 / args.fps;
  out["frame_budget_ms"] = budget_ms;
  auto row = [&](const Stats& s) {
    return nlohmann::json{{"build_ms", s.build_ms},
                          {"mean_ms", s.mean_ms},
                          {"median_ms", s.median_ms},
                          {"p95_ms", s.p95_ms},
                          {"min_ms", s.min_ms},
                          {"max_ms", s.max_ms},
                          {"mean_triangles_crossed", s.mean_crossed},
                          {"memory_mb", s.memory_mb},
                          {"realtime", s.p95_ms < budget_ms}};
  };
  std::vector<BenchLine> lines;
  for (SliceMethod m : methods) {
    if (m != SliceMethod::octree) {
      int level = -1;
      const Stats s = measure(mesh, SlicerOptions{m}, planes, args.repeat, progress, done, level);
      compare(s);
      json_methods[std::string(to_string(m))] = row(s);
      lines.push_back({std::string(to_string(m)), s});
      continue;
    }
    nlohmann::json study = nlohmann::json::object();
    Stats best;
    int best_level = -1;
    for (int requested : levels) {
      int level = -1;
      const Stats s =
          measure(mesh, SlicerOptions{m, requested}, planes, args.repeat, progress, done, level);
      compare(s);
      study[std::to_string(level)] = row(s);
      lines.push_back({"octree L" + std::to_string(level), s});
      if (best_level < 0 || s.mean_ms < best.mean_ms) best = s, best_level = level;
    }
    nlohmann::json r = row(best);
    r["level"] = best_level;
    if (args.octree_study) {
      r["levels"] = study;
      r["chosen_by_rule"] = octree_level_for(mesh.triangles.size());
    }
    json_methods["octree"] = r;
  }
  out["methods"] = json_methods;
  out["max_relative_length_difference"] = max_rel_diff;
  if (args.json) {
    print_json(out);
    return 0;
  }
  print_bench(args, mesh, planes.size(), out, lines, budget_ms, max_rel_diff);
  return 0;
}

}  // namespace

void add_slice_bench(CLI::App& app, Action& run) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "slice-bench", "Time slicing of a model by many planes with each method (Release build)");
  cmd->add_option("MODEL", a->model, "model file")->required();
  cmd->add_option("--planes", a->planes, "number of random planes")->capture_default_str();
  cmd->add_option("--seed", a->seed, "random seed")->capture_default_str();
  cmd->add_option("--planes-file", a->planes_file, "planes to use, one 'nx ny nz d' per line");
  cmd->add_flag("--sweep", a->sweep,
                "consecutive planes of a curved sweep instead of random planes");
  cmd->add_option("--size-mm", a->size_mm, "with --sweep: the model's longest side, mm")
      ->capture_default_str();
  cmd->add_option("--step-mm", a->step_mm, "with --sweep: distance between planes, mm")
      ->capture_default_str();
  cmd->add_option("--methods", a->methods, "comma-separated methods")->capture_default_str();
  cmd->add_option("--octree-level", a->octree_level, "octree depth (default: the rule's)");
  cmd->add_flag("--octree-study", a->octree_study, "time the octree at every level 0 to 7");
  cmd->add_option("--subdivide", a->subdivide,
                  "Loop-subdivide the model this many times first (x4 triangles each)")
      ->capture_default_str();
  cmd->add_option("--repeat", a->repeat, "runs per plane; the best is kept")->capture_default_str();
  cmd->add_option("--fps", a->fps, "display frame rate the verdict 'real-time' is judged at")
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, &run] { run = [a] { return run_bench(*a); }; });
}

}  // namespace lightpaint::cli
