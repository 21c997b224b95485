#pragma once
// Distances between the convex primitives of collision checking: points, segments, capsules and
// oriented boxes. Exact (not GJK iterations): each is the minimum over the features that can hold
// the closest pair. A negative or zero distance means the shapes touch or overlap; overlapping
// shapes report 0 for boxes and segments, and the (negative) sum of radii beyond it for capsules.
#include <array>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// A segment swept by a sphere: every point within `radius` of the segment [a, b].
struct Capsule {
  Vec3d a = Vec3d::Zero(), b = Vec3d::Zero();
  double radius = 0;
};

/// An oriented box: the points x with |(T_frame_box⁻¹ x)_i| <= half_extent_i.
struct Box {
  Pose T_frame_box = Pose::Identity();
  Vec3d half_extent = Vec3d::Zero();
  /// Its 8 corners in the frame (bit i of the index: sign along axis i).
  std::array<Vec3d, 8> corners() const;
};

/// The parameters (s, t in [0, 1]) of the closest points of segments [p0, p1] and [q0, q1], and
/// their squared distance (Ericson, Real-Time Collision Detection, §5.1.9).
double segment_segment_distance_squared(const Vec3d& p0, const Vec3d& p1, const Vec3d& q0,
                                        const Vec3d& q1, double* s = nullptr, double* t = nullptr);
double segment_segment_distance(const Vec3d& p0, const Vec3d& p1, const Vec3d& q0, const Vec3d& q1);

/// 0 inside the box.
double point_box_distance(const Vec3d& p, const Box& box);
/// Whether the segment [a, b] meets the box (slab clipping).
bool segment_intersects_box(const Vec3d& a, const Vec3d& b, const Box& box);
/// 0 when the segment meets the box.
double segment_box_distance(const Vec3d& a, const Vec3d& b, const Box& box);
/// Whether two boxes overlap (separating axes: 3 + 3 face normals, 9 edge cross products).
bool boxes_intersect(const Box& a, const Box& b);
/// 0 when they overlap.
double box_box_distance(const Box& a, const Box& b);

double capsule_capsule_distance(const Capsule& a, const Capsule& b);
double capsule_box_distance(const Capsule& c, const Box& box);
/// Height of the lowest point above the plane z = floor_z.
double capsule_floor_clearance(const Capsule& c, double floor_z);
double box_floor_clearance(const Box& box, double floor_z);

/// The capsule moved by T.
Capsule transformed(const Pose& T, const Capsule& c);
/// The box moved by T (T · T_frame_box).
Box transformed(const Pose& T, const Box& b);

}  // namespace lightpaint
