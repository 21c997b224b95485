#pragma once
// Is a model real-time on this machine, and with which method: every slicing method timed on the
// same planes, the octree at each depth if asked, the contours compared across methods. What
// `lightpaint slice-bench` runs (a Release build's timings are the ones to believe).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/plane.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {

/// One slicer's timings over a set of planes, per plane the best of the repeats (the machine's
/// noise only ever adds time), in milliseconds.
struct SliceTimings {
  double build_ms = 0;
  double mean_ms = 0, median_ms = 0, p95_ms = 0, min_ms = 0, max_ms = 0;
  double mean_crossed = 0;      ///< triangles crossed per plane
  double memory_mb = 0;         ///< the slicer's structures
  int octree_level = -1;        ///< the depth built (octree), else -1
  std::vector<double> lengths;  ///< each plane's contour length, metres of the mesh's units
};

/// Builds a slicer of `mesh` with `options` and slices every plane `repeat` times; `tick()` after
/// each slice.
SliceTimings time_slicer(const Mesh& mesh, const SlicerOptions& options,
                         const std::vector<Plane>& planes, int repeat,
                         const std::function<void()>& tick = {});

struct SliceBenchmarkOptions {
  std::vector<SliceMethod> methods{SliceMethod::traversal, SliceMethod::octree, SliceMethod::bvh};
  int octree_level = -1;      ///< -1: octree_level_for(triangles)
  bool octree_study = false;  ///< the octree at every depth 0 to 7 instead
  int repeat = 3;
  double fps = 60;  ///< a method is real-time when 95 % of its planes take less than a frame
};

struct SliceBenchmarkRow {
  std::string name;  ///< "bvh", "traversal" or "octree L3" (the depth built)
  SliceMethod method = SliceMethod::bvh;
  SliceTimings timings;
  bool realtime = false;
};

struct SliceBenchmark {
  std::vector<SliceBenchmarkRow> rows;  ///< in the order of the methods (and depths)
  double frame_budget_ms = 0;
  /// The octree's fastest row (mean) when the octree was timed, else rows.size().
  std::size_t best_octree = 0;
  /// The largest difference in a plane's contour length between any method and the first, over
  /// the first's length: 0 up to rounding when the methods agree.
  double max_relative_length_difference = 0;
};

/// Counts the slices the benchmark makes: for a progress bar.
std::size_t slice_benchmark_runs(const SliceBenchmarkOptions& options, std::size_t planes);

/// Throws InputError for no method, repeats under 1, or a frame rate outside (0, 10000].
SliceBenchmark benchmark_slicing(const Mesh& mesh, const std::vector<Plane>& planes,
                                 const SliceBenchmarkOptions& options,
                                 const std::function<void()>& tick = {});

/// The benchmark as `lightpaint slice-bench --json` prints it: triangles, frame_budget_ms,
/// methods (each method's build_ms, mean_ms, median_ms, p95_ms, min_ms, max_ms,
/// mean_triangles_crossed, memory_mb, realtime; the octree's at its best level, with every
/// level and the rule's choice under `octree_study`), max_relative_length_difference.
nlohmann::json slice_benchmark_json(const SliceBenchmark& benchmark, std::size_t triangles,
                                    bool octree_study);

/// The benchmark for people: a table of the methods' timings and verdicts, the frame budget, the
/// octree's best level (with `octree_study`) and how well the methods agree.
std::string slice_benchmark_table(const SliceBenchmark& benchmark, std::size_t triangles,
                                  bool octree_study);

/// Reads planes, one `nx ny nz d` per line (# comments, blank lines); InputError with the line
/// number for anything else or a file with none.
std::vector<Plane> read_planes_file(const std::filesystem::path& file);

}  // namespace lightpaint
