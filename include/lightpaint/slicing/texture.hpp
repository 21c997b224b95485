#pragma once
// Texture colours along contours (§3.3.2): the UV of each contour point by linear interpolation
// along the cut edge (Eq. 4), and colours sampled bilinearly from the texture between them.
#include <array>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {

struct SegmentUV {
  Vec2f start;
  Vec2f end;
};

/// UVs of the two ends of a contour segment, from its source triangle's corner UVs (Eq. 4).
/// Requires mesh.has_uv() and the mesh the contour was sliced from.
SegmentUV segment_uv(const Mesh& mesh, const SegmentSource& source);

/// RGBA in [0, 1] at fraction `f` (0 = start, 1 = end) along a contour segment: the texture
/// sampled bilinearly at the UV interpolated between the segment's ends.
std::array<float, 4> segment_color(const Mesh& mesh, const SegmentSource& source, float f);

}  // namespace lightpaint
