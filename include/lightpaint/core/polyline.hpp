#pragma once
#include <vector>

#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// A chain of points; when `closed`, the last point joins the first (which is not repeated).
struct Polyline {
  std::vector<Vec3d> points;
  bool closed = false;

  std::size_t segment_count() const {
    if (points.size() < 2) return 0;
    return closed ? points.size() : points.size() - 1;
  }
  double length() const {
    double sum = 0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i) sum += (points[i + 1] - points[i]).norm();
    if (closed && points.size() > 1) sum += (points.front() - points.back()).norm();
    return sum;
  }
};

}  // namespace lightpaint
