// lightpaint slice-bench MODEL: is this model real-time on this machine, with which method?
#include <sstream>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/subdivide.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/plane_sets.hpp"
#include "lightpaint/slicing/slice_benchmark.hpp"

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

std::vector<SliceMethod> bench_methods(const std::string& list) {
  std::vector<SliceMethod> methods;
  std::stringstream s(list);
  std::string name;
  while (std::getline(s, name, ',')) methods.push_back(parse_slice_method(name));
  if (methods.empty()) throw InputError("--methods names no method");
  return methods;
}

int run_bench(const BenchArgs& args) {
  SliceBenchmarkOptions o;
  o.methods = bench_methods(args.methods);
  o.octree_level = args.octree_level;
  o.octree_study = args.octree_study;
  o.repeat = args.repeat;
  o.fps = args.fps;
  Mesh mesh = load_model(args.model).mesh;
  for (int i = 0; i < args.subdivide; ++i) mesh = loop_subdivide(mesh);
  const std::vector<Plane> planes = !args.planes_file.empty() ? read_planes_file(args.planes_file)
                                    : args.sweep ? sweep_planes(mesh, args.size_mm, args.step_mm)
                                                 : random_planes(mesh, args.planes, args.seed);
  Progress progress("slice-bench", slice_benchmark_runs(o, planes.size()));
  std::size_t done = 0;
  const SliceBenchmark b = benchmark_slicing(mesh, planes, o, [&] { progress.update(++done); });
  nlohmann::json out = slice_benchmark_json(b, mesh.triangles.size(), args.octree_study);
  out["model"] = args.model;
  out["planes"] = planes.size();
  out["plane_source"] = !args.planes_file.empty() ? "file" : args.sweep ? "sweep" : "random";
  out["repeat"] = args.repeat;
  if (args.json) return print_json(out);
  std::printf("%s: %zu triangles, %zu %s planes, best of %d runs per plane\n", args.model.c_str(),
              mesh.triangles.size(), planes.size(), out["plane_source"].get<std::string>().c_str(),
              args.repeat);
  std::fputs(slice_benchmark_table(b, mesh.triangles.size(), args.octree_study).c_str(), stdout);
  return 0;
}

}  // namespace

void add_slice_bench(CLI::App& app, Action& run) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "slice-bench", "Time slicing of a model by many planes with each method (Release build)");
  cmd->add_option("MODEL", a->model, "model file")->required();
  cmd->add_option("--planes", a->planes, "number of random planes")->check(in_range(1, 1e7));
  cmd->add_option("--seed", a->seed, "random seed");
  auto* file =
      cmd->add_option("--planes-file", a->planes_file, "planes to use, one 'nx ny nz d' per line");
  cmd->add_flag("--sweep", a->sweep,
                "consecutive planes of a curved sweep instead of random planes")
      ->excludes(file);
  cmd->add_option("--size-mm", a->size_mm, "with --sweep: the model's longest side, mm")
      ->check(in_range(0, 1e5, true));
  cmd->add_option("--step-mm", a->step_mm, "with --sweep: distance between planes, mm")
      ->check(in_range(0, 1e5, true));
  cmd->add_option("--methods", a->methods, "comma-separated methods");
  cmd->add_option("--octree-level", a->octree_level, "octree depth (default: the rule's)")
      ->default_str("");
  cmd->add_flag("--octree-study", a->octree_study, "time the octree at every level 0 to 7");
  cmd->add_option("--subdivide", a->subdivide,
                  "Loop-subdivide the model this many times first (x4 triangles each)")
      ->check(in_range(0, 5));
  cmd->add_option("--repeat", a->repeat, "runs per plane; the best is kept")
      ->check(in_range(1, 1000));
  cmd->add_option("--fps", a->fps, "display frame rate the verdict 'real-time' is judged at")
      ->check(in_range(0, 10000, true));
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, &run] { run = [a] { return run_bench(*a); }; });
}

}  // namespace lightpaint::cli
