// Every method must give the same contour, bit for bit: they differ only in how they find the
// crossed triangles, and the stitcher's output does not depend on the order it gets them in.
#include <gtest/gtest.h>

#include "lightpaint/io/model.hpp"
#include "lightpaint/slicing/plane_sets.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {
namespace {

void expect_same(const Contour& a, const Contour& b, const std::string& what) {
  ASSERT_EQ(a.points, b.points) << what;
  ASSERT_EQ(a.polylines.size(), b.polylines.size()) << what;
  for (std::size_t i = 0; i < a.polylines.size(); ++i) {
    EXPECT_EQ(a.polylines[i].begin, b.polylines[i].begin) << what;
    EXPECT_EQ(a.polylines[i].closed, b.polylines[i].closed) << what;
  }
  for (std::size_t i = 0; i < a.sources.size(); ++i) {
    EXPECT_EQ(a.sources[i].triangle, b.sources[i].triangle) << what;
  }
  EXPECT_EQ(a.triangles_crossed, b.triangles_crossed) << what;
}

class MethodsAgree : public ::testing::TestWithParam<const char*> {};

TEST_P(MethodsAgree, on_random_planes_every_method_and_setting_gives_identical_contours) {
  const Mesh mesh = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/" + GetParam()).mesh;
  Slicer reference(mesh, SlicerOptions{SliceMethod::traversal});
  std::vector<Slicer> others;
  for (int level = 0; level <= 5; ++level)
    others.emplace_back(mesh, SlicerOptions{SliceMethod::octree, level});
  for (int leaf : {1, 4, 16, 64}) {
    SlicerOptions o{SliceMethod::bvh};
    o.bvh_leaf_size = leaf;
    others.emplace_back(mesh, o);
  }
  Contour expected, got;
  for (const Plane& plane : random_planes(mesh, 100, 11)) {
    reference.slice(plane, expected);
    ASSERT_GT(expected.size(), 0u);
    for (std::size_t k = 0; k < others.size(); ++k) {
      others[k].slice(plane, got);
      expect_same(expected, got, std::string(GetParam()) + " slicer " + std::to_string(k));
    }
  }
}

TEST_P(MethodsAgree, on_sweeps_the_bvh_gives_the_traversals_contours_plane_after_plane) {
  // The bvh finds a sweep's leaves in a slab around a recent plane: planes close together (the
  // benchmark's sweep), a sweep run back the other way, steps too large for a slab, and two
  // sweeps interleaved (each plane far from the last) must all give what traversal gives.
  const Mesh mesh = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/" + GetParam()).mesh;
  Slicer reference(mesh, SlicerOptions{SliceMethod::traversal});
  std::vector<Slicer> bvhs;
  for (int leaf : {4, 32, 64}) {
    SlicerOptions o{SliceMethod::bvh};
    o.bvh_leaf_size = leaf;
    bvhs.emplace_back(mesh, o);
  }
  const std::vector<Plane> fine = sweep_planes(mesh, 200.0, 0.2);
  const std::vector<Plane> coarse = sweep_planes(mesh, 200.0, 5.0, 1.0);
  std::vector<Plane> planes = fine;
  planes.insert(planes.end(), fine.rbegin(), fine.rend());
  planes.insert(planes.end(), coarse.begin(), coarse.end());
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    planes.push_back(fine[i * fine.size() / coarse.size()]);
    planes.push_back(coarse[i]);
  }
  Contour expected, got;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    reference.slice(planes[i], expected);
    for (std::size_t k = 0; k < bvhs.size(); ++k) {
      bvhs[k].slice(planes[i], got);
      expect_same(
          expected, got,
          std::string(GetParam()) + " plane " + std::to_string(i) + " bvh " + std::to_string(k));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SampleModels, MethodsAgree,
                         ::testing::Values("ChineseDragon-10kv.off", "triceratops.off", "cow.off",
                                           "dino.off", "elephant.off", "elephant-with-holes.off"));

TEST(MethodsAgreeOpen, model_with_holes_gives_open_chains_through_its_holes) {
  const Mesh mesh = load_model(std::string(LIGHTPAINT_TEST_DATA) + "/elephant-with-holes.off").mesh;
  Slicer slicer(mesh);
  std::size_t open = 0;
  Contour c;
  for (const Plane& plane : random_planes(mesh, 200, 5)) {
    slicer.slice(plane, c);
    open += c.size() - c.closed_count();
    // Open chains end on boundary edges: two ends each, never one.
    for (const Contour::Range& r : c.polylines) EXPECT_GE(r.end - r.begin, 2u);
  }
  EXPECT_GT(open, 0u);
}

}  // namespace
}  // namespace lightpaint
