#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "lightpaint/core/plane.hpp"
#include "lightpaint/core/polyline.hpp"

namespace lightpaint {

/// Where one contour segment came from: a triangle of the input mesh and, for each end of the
/// segment, the triangle edge it lies on (edge e joins corners e and (e+1)%3) and the parameter
/// along that edge from corner e (0) to corner e+1 (1). Enough to interpolate any per-corner
/// attribute, such as texture coordinates (Eq. 4).
struct SegmentSource {
  std::uint32_t triangle = 0;
  std::uint8_t edge[2] = {0, 0};
  float t[2] = {0.f, 0.f};
};

/// The cut of a mesh by a plane: stitched polylines (closed loops where the mesh is closed, open
/// chains that end at its boundary), stored flat so that slicing frame after frame reuses memory.
struct Contour {
  struct Range {
    std::uint32_t begin = 0;  ///< first point in `points`
    std::uint32_t end = 0;    ///< one past the last
    bool closed = false;
  };
  std::vector<Vec3d> points;
  /// Parallel to `points`: sources[i] is the segment from points[i] to the next point of its
  /// polyline (for a closed one, the last point's segment returns to the first). The entry of an
  /// open chain's last point repeats the one before it.
  std::vector<SegmentSource> sources;
  std::vector<Range> polylines;
  std::size_t triangles_crossed = 0;  ///< triangles the plane cut (segments before dropping
                                      ///< zero-length ones at vertices on the plane)

  void clear() {
    points.clear();
    sources.clear();
    polylines.clear();
    triangles_crossed = 0;
  }
  std::size_t size() const { return polylines.size(); }
  Polyline polyline(std::size_t i) const;
  std::size_t segment_count() const;
  std::size_t closed_count() const;
  double length() const;
};

/// The contour as an SVG picture, 800 px wide: light blue lines on black, drawn in the plane's own
/// coordinates (u, v: an orthonormal basis of the plane, v up), with a 5 % margin.
std::string contour_svg(const Contour& contour, const Plane& plane);

}  // namespace lightpaint
