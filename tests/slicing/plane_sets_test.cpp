#include "lightpaint/slicing/plane_sets.hpp"

#include <gtest/gtest.h>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/shapes.hpp"

namespace lightpaint {
namespace {

TEST(PlaneSets, random_planes_have_unit_normals_and_all_cut_the_mesh) {
  const Mesh torus = shapes::torus(2.0, 0.5, 32, 16);
  const auto planes = random_planes(torus, 200, 9);
  ASSERT_EQ(planes.size(), 200u);
  for (const Plane& p : planes) {
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
    bool above = false, below = false;
    for (const Vec3d& v : torus.positions) (p.signed_distance(v) >= 0 ? above : below) = true;
    EXPECT_TRUE(above && below);
  }
  EXPECT_EQ(random_planes(torus, 5, 9)[4].offset, planes[4].offset);  // same seed, same planes
}

TEST(PlaneSets, sweep_planes_step_along_the_longest_side) {
  const Mesh box = shapes::box(Vec3d(0, 0, 0), Vec3d(10, 1, 1));
  const auto planes = sweep_planes(box, 200.0, 0.2, 0.0);  // no turn: parallel planes
  ASSERT_EQ(planes.size(), 1000u);                         // 200 mm / 0.2 mm
  for (std::size_t i = 1; i < planes.size(); ++i) {
    EXPECT_EQ(planes[i].normal, Vec3d(1, 0, 0));
    EXPECT_NEAR(planes[i].offset - planes[i - 1].offset, 0.01, 1e-12);  // 0.2 mm of 200 mm = 10
  }
  EXPECT_THROW(sweep_planes(box, 200.0, 0.0), InputError);
}

}  // namespace
}  // namespace lightpaint
