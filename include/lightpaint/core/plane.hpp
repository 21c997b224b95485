#pragma once
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// The plane n·x = d with unit normal n. Points with n·x >= d are on its positive side.
struct Plane {
  Vec3d normal{0, 0, 1};
  double offset = 0;

  /// Normalises `normal` (and scales `offset` with it, so the same set of points is meant).
  /// Throws InputError for a zero or non-finite normal or a non-finite offset.
  static Plane from_normal_offset(const Vec3d& normal, double offset);

  double signed_distance(const Vec3d& p) const { return normal.dot(p) - offset; }
};

}  // namespace lightpaint
