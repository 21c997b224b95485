// The slicing benchmark (slicing/slice_benchmark.hpp) on a box, whose contours are known: a plane
// z = c through a 2 x 1 x 1 box cuts a 2 x 1 rectangle, 6 long.
#include "lightpaint/slicing/slice_benchmark.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"
#include "lightpaint/slicing/plane_sets.hpp"

namespace lightpaint {
namespace {

std::vector<Plane> horizontal_planes(int n) {
  std::vector<Plane> planes;
  for (int i = 0; i < n; ++i)
    planes.push_back(Plane::from_normal_offset(Vec3d::UnitZ(), 0.1 + 0.8 * i / (n - 1)));
  return planes;
}

TEST(SliceBenchmark, every_method_cuts_the_known_contours_and_the_timings_are_ordered) {
  const Mesh box = shapes::box(Vec3d(0, 0, 0), Vec3d(2, 1, 1));
  const std::vector<Plane> planes = horizontal_planes(20);
  SliceBenchmarkOptions o;
  o.repeat = 2;
  std::size_t ticks = 0;
  const SliceBenchmark b = benchmark_slicing(box, planes, o, [&] { ++ticks; });
  EXPECT_EQ(ticks, slice_benchmark_runs(o, planes.size()));
  EXPECT_EQ(ticks, 3u * 20u * 2u);
  ASSERT_EQ(b.rows.size(), 3u);
  EXPECT_EQ(b.rows[0].name, "traversal");
  EXPECT_EQ(b.rows[2].name, "bvh");
  EXPECT_EQ(b.rows[1].name, "octree L" + std::to_string(b.rows[1].timings.octree_level));
  EXPECT_EQ(b.best_octree, 1u);
  EXPECT_NEAR(b.frame_budget_ms, 1000.0 / 60, 1e-12);
  EXPECT_LT(b.max_relative_length_difference, 1e-12);
  for (const SliceBenchmarkRow& r : b.rows) {
    const SliceTimings& t = r.timings;
    for (double length : t.lengths) EXPECT_NEAR(length, 6.0, 1e-9) << r.name;
    EXPECT_LE(t.min_ms, t.median_ms);
    EXPECT_LE(t.median_ms, t.p95_ms);
    EXPECT_LE(t.p95_ms, t.max_ms);
    EXPECT_GE(t.mean_crossed, 4.0);  // a rectangle: at least one triangle per side
    EXPECT_EQ(r.realtime, t.p95_ms < b.frame_budget_ms);
  }
}

TEST(SliceBenchmark, an_octree_study_times_every_depth_and_keeps_the_fastest) {
  const Mesh ball = shapes::uv_sphere(1, 24, 48);
  SliceBenchmarkOptions o;
  o.methods = {SliceMethod::octree, SliceMethod::automatic};
  o.octree_study = true;
  o.repeat = 1;
  const SliceBenchmark b = benchmark_slicing(ball, random_planes(ball, 10, 3), o);
  ASSERT_EQ(b.rows.size(), 9u);  // depths 0-7, then bvh (automatic)
  EXPECT_EQ(b.rows.back().method, SliceMethod::bvh);
  for (int level = 0; level < 8; ++level)
    EXPECT_EQ(b.rows[static_cast<std::size_t>(level)].timings.octree_level, level);
  for (std::size_t i = 0; i < 8; ++i)
    EXPECT_LE(b.rows[b.best_octree].timings.mean_ms, b.rows[i].timings.mean_ms);
  EXPECT_LT(b.max_relative_length_difference, 1e-9);
}

TEST(SliceBenchmark, bad_requests_are_refused) {
  const Mesh box = shapes::box(Vec3d(0, 0, 0), Vec3d(1, 1, 1));
  SliceBenchmarkOptions o;
  o.methods.clear();
  EXPECT_THROW(benchmark_slicing(box, horizontal_planes(3), o), InputError);
  o = {};
  o.repeat = 0;
  EXPECT_THROW(benchmark_slicing(box, horizontal_planes(3), o), InputError);
  o = {};
  o.fps = 0;
  EXPECT_THROW(benchmark_slicing(box, horizontal_planes(3), o), InputError);
  EXPECT_THROW(benchmark_slicing(box, {}, SliceBenchmarkOptions{}), InputError);
}

TEST(SliceBenchmark, a_planes_file_is_read_and_its_errors_name_the_line) {
  const auto file = std::filesystem::temp_directory_path() / "lightpaint-planes-test.txt";
  std::ofstream(file) << "# nx ny nz d\n0 0 1 0.5\n\n0 2 0 0.25\n";
  const std::vector<Plane> planes = read_planes_file(file);
  ASSERT_EQ(planes.size(), 2u);
  EXPECT_NEAR(planes[1].normal.y(), 1.0, 1e-12);  // normalised
  std::ofstream(file) << "0 0 1 0.5\n0 0 1\n";
  try {
    read_planes_file(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  std::ofstream(file) << "0 0 0 1\n";
  EXPECT_THROW(read_planes_file(file), InputError);
  std::ofstream(file) << "# nothing\n";
  EXPECT_THROW(read_planes_file(file), InputError);
  EXPECT_THROW(read_planes_file("/nonexistent/planes.txt"), InputError);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace lightpaint
