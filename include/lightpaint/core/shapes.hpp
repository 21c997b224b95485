#pragma once
// Shape generators with known geometry, for tests, benchmarks and examples. All closed shapes are
// 2-manifold with outward, consistently oriented triangles.
#include <vector>

#include "lightpaint/core/mesh.hpp"

namespace lightpaint::shapes {

/// Sphere of `radius` about `center`: `stacks` rings from pole to pole, `slices` around.
Mesh uv_sphere(double radius, int stacks, int slices, const Vec3d& center = Vec3d::Zero());

/// Torus about the z axis: distance `major` from its centre to the tube's centre, tube radius
/// `minor`, `ring_segments` around the z axis and `tube_segments` around the tube.
Mesh torus(double major, double minor, int ring_segments, int tube_segments);

/// Axis-aligned box, 12 triangles, 8 vertices.
Mesh box(const Vec3d& min, const Vec3d& max);

/// Open tube (no caps) of `radius` about the z axis from z = 0 to z = `height`: `segments`
/// around, `rings` along. Its two rims are boundaries.
Mesh open_cylinder(double radius, double height, int segments, int rings);

/// Closed tube of `radius` about a polyline centreline, `segments` around, with flat caps at
/// both ends. Bends must be gentler than the radius (no self-intersection).
Mesh tube(const std::vector<Vec3d>& centerline, double radius, int segments);
/// Unit square [0,1]^2 in the z = 0 plane, two triangles, with UVs equal to (x, y).
Mesh textured_quad();

}  // namespace lightpaint::shapes
