#pragma once
#include <limits>

#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// Axis-aligned bounding box; empty until a point is added.
struct AABB {
  Vec3d min = Vec3d::Constant(std::numeric_limits<double>::infinity());
  Vec3d max = Vec3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(min.x() <= max.x()); }
  void add(const Vec3d& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void add(const AABB& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  Vec3d center() const { return 0.5 * (min + max); }
  Vec3d extent() const { return max - min; }
};

}  // namespace lightpaint
