#include "lightpaint/core/plane.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

TEST(Plane, normalises_normal_and_offset_together) {
  const Plane p = Plane::from_normal_offset(Vec3d(0, 0, 2), 4);
  EXPECT_EQ(p.normal, Vec3d(0, 0, 1));
  EXPECT_EQ(p.offset, 2);
  EXPECT_EQ(p.signed_distance(Vec3d(5, 5, 3)), 1);
}

TEST(Plane, rejects_zero_normal) {
  EXPECT_THROW(Plane::from_normal_offset(Vec3d::Zero(), 1), InputError);
}

TEST(Plane, rejects_non_finite_values) {
  EXPECT_THROW(Plane::from_normal_offset(Vec3d(0, std::nan(""), 1), 1), InputError);
  EXPECT_THROW(Plane::from_normal_offset(Vec3d(0, 0, 1), INFINITY), InputError);
}

}  // namespace
}  // namespace lightpaint
