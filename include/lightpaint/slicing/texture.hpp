#pragma once
// Texture colours along contours (§3.3.2): the UV of each contour point by linear interpolation
// along the cut edge (Eq. 4), and colours sampled bilinearly from the texture between them (or
// from the vertex or material colours of the triangle cut).
#include <array>
#include <nlohmann/json.hpp>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/slicing/contour.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {

struct SegmentUV {
  Vec2f start;
  Vec2f end;
};

/// UVs of the two ends of a contour segment, from its source triangle's corner UVs (Eq. 4).
/// Requires mesh.has_uv() and the mesh the contour was sliced from.
SegmentUV segment_uv(const Mesh& mesh, const SegmentSource& source);

/// The barycentric weights, in the source triangle, of fraction `f` (0 = start, 1 = end) along a
/// contour segment.
std::array<float, 3> segment_weights(const SegmentSource& source, float f);

/// Linear RGBA in [0, 1] at fraction `f` along a contour segment: the surface's colour there
/// (surface_color: its material's texture sampled bilinearly at the UV interpolated between the
/// segment's ends, or its vertex colours, or its material's colour).
Rgba segment_color(const Mesh& mesh, const SegmentSource& source, float f);

/// The contour's polylines as `lightpaint slice --json` prints them: each {closed, points (model
/// units), length}, with the texture coordinates of each segment's ends (segment_uvs) on a mesh
/// with them, and with `colors` the surface's colour at each segment's middle (segment_colors,
/// sRGB-encoded RGB as a texel or a picture holds it, and alpha).
nlohmann::json polylines_json(const Contour& contour, const Mesh& mesh, bool colors);

/// One slice of `mesh` (the slicer's) as `lightpaint slice --json` prints it: the plane, the
/// slicer's method, octree level (null for the others) and triangles, the polylines
/// (polylines_json), their counts and length, and the triangles the plane crossed.
nlohmann::json slice_json(const Slicer& slicer, const Mesh& mesh, const Plane& plane,
                          const Contour& contour, bool colors);

}  // namespace lightpaint
