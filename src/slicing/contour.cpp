#include "lightpaint/slicing/contour.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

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

std::string contour_svg(const Contour& c, const Plane& plane) {
  const Vec3d n = plane.normal;
  const Vec3d helper = std::abs(n.x()) < 0.9 ? Vec3d::UnitX() : Vec3d::UnitY();
  const Vec3d u = n.cross(helper).normalized();
  const Vec3d v = n.cross(u);
  double min_u = 1e300, min_v = 1e300, max_u = -1e300, max_v = -1e300;
  for (const Vec3d& p : c.points) {
    min_u = std::min(min_u, p.dot(u));
    max_u = std::max(max_u, p.dot(u));
    min_v = std::min(min_v, -p.dot(v));
    max_v = std::max(max_v, -p.dot(v));
  }
  if (c.points.empty()) min_u = min_v = 0, max_u = max_v = 1;
  const double size = std::max({max_u - min_u, max_v - min_v, 1e-12});
  const double margin = 0.05 * size;
  std::ostringstream s;
  s.precision(10);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"" << min_u - margin << " "
    << min_v - margin << " " << max_u - min_u + 2 * margin << " " << max_v - min_v + 2 * margin
    << "\" width=\"800\" height=\""
    << static_cast<int>(800 * (max_v - min_v + 2 * margin) / (max_u - min_u + 2 * margin))
    << "\">\n<rect x=\"" << min_u - margin << "\" y=\"" << min_v - margin << "\" width=\""
    << max_u - min_u + 2 * margin << "\" height=\"" << max_v - min_v + 2 * margin
    << "\" fill=\"black\"/>\n";
  for (const Contour::Range& r : c.polylines) {
    s << (r.closed ? "<polygon" : "<polyline") << " fill=\"none\" stroke=\"#7fd4ff\" "
      << "stroke-width=\"" << size / 400 << "\" points=\"";
    for (std::uint32_t i = r.begin; i < r.end; ++i) {
      s << c.points[i].dot(u) << "," << -c.points[i].dot(v) << " ";
    }
    s << "\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace lightpaint
