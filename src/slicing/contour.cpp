#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {

Polyline Contour::polyline(std::size_t i) const {
  const Range& r = polylines.at(i);
  return Polyline{{points.begin() + r.begin, points.begin() + r.end}, r.closed};
}

std::size_t Contour::segment_count() const {
  std::size_t n = 0;
  for (const Range& r : polylines) n += r.closed ? r.end - r.begin : r.end - r.begin - 1;
  return n;
}

std::size_t Contour::closed_count() const {
  std::size_t n = 0;
  for (const Range& r : polylines) n += r.closed ? 1 : 0;
  return n;
}

double Contour::length() const {
  double sum = 0;
  for (const Range& r : polylines) {
    for (std::uint32_t i = r.begin; i + 1 < r.end; ++i) sum += (points[i + 1] - points[i]).norm();
    if (r.closed) sum += (points[r.begin] - points[r.end - 1]).norm();
  }
  return sum;
}

}  // namespace lightpaint
