#include "lightpaint/core/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lightpaint {

namespace {
constexpr double kEps = 1e-18;  // squared lengths below this are points (m², far below any part)

double clamp01(double x) {
  return std::clamp(x, 0.0, 1.0);
}

// The 12 edges of a box as pairs of corner indices: corners that differ in one bit.
constexpr std::array<std::array<int, 2>, 12> kEdges = {{{0, 1},
                                                        {2, 3},
                                                        {4, 5},
                                                        {6, 7},
                                                        {0, 2},
                                                        {1, 3},
                                                        {4, 6},
                                                        {5, 7},
                                                        {0, 4},
                                                        {1, 5},
                                                        {2, 6},
                                                        {3, 7}}};
}  // namespace

std::array<Vec3d, 8> Box::corners() const {
  std::array<Vec3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Vec3d local((i & 1) ? half_extent.x() : -half_extent.x(),
                      (i & 2) ? half_extent.y() : -half_extent.y(),
                      (i & 4) ? half_extent.z() : -half_extent.z());
    c[static_cast<std::size_t>(i)] = T_frame_box * local;
  }
  return c;
}

double segment_segment_distance_squared(const Vec3d& p0, const Vec3d& p1, const Vec3d& q0,
                                        const Vec3d& q1, double* s_out, double* t_out) {
  const Vec3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= kEps && e <= kEps) {
    s = t = 0;
  } else if (a <= kEps) {
    t = clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = clamp01(-c / a);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps * kEps ? clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = clamp01(-c / a);
      } else if (t > 1) {
        t = 1;
        s = clamp01((b - c) / a);
      }
    }
  }
  if (s_out) *s_out = s;
  if (t_out) *t_out = t;
  return ((p0 + s * d1) - (q0 + t * d2)).squaredNorm();
}

double segment_segment_distance(const Vec3d& p0, const Vec3d& p1, const Vec3d& q0,
                                const Vec3d& q1) {
  return std::sqrt(segment_segment_distance_squared(p0, p1, q0, q1));
}

double point_box_distance(const Vec3d& p, const Box& box) {
  const Vec3d q = box.T_frame_box.inverse() * p;
  const Vec3d d = (q.cwiseAbs() - box.half_extent).cwiseMax(0.0);
  return d.norm();
}

bool segment_intersects_box(const Vec3d& a, const Vec3d& b, const Box& box) {
  const Pose inv = box.T_frame_box.inverse();
  const Vec3d p = inv * a, d = inv * b - p;
  double t0 = 0, t1 = 1;
  for (int i = 0; i < 3; ++i) {
    const double h = box.half_extent[i];
    if (std::abs(d[i]) < 1e-300) {
      if (std::abs(p[i]) > h) return false;
      continue;
    }
    double ta = (-h - p[i]) / d[i], tb = (h - p[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

double segment_box_distance(const Vec3d& a, const Vec3d& b, const Box& box) {
  if (segment_intersects_box(a, b, box)) return 0;
  // Disjoint convex sets: the closest pair is an end of the segment and the box, or the segment
  // and an edge of the box (a face parallel to the segment is reached at an end too).
  double best = std::min(point_box_distance(a, box), point_box_distance(b, box));
  const std::array<Vec3d, 8> c = box.corners();
  double best2 = best * best;
  for (const auto& e : kEdges) {
    best2 =
        std::min(best2, segment_segment_distance_squared(a, b, c[static_cast<std::size_t>(e[0])],
                                                         c[static_cast<std::size_t>(e[1])]));
  }
  return std::sqrt(best2);
}

bool boxes_intersect(const Box& A, const Box& B) {
  const Mat3d Ra = A.T_frame_box.linear(), Rb = B.T_frame_box.linear();
  const Vec3d d = B.T_frame_box.translation() - A.T_frame_box.translation();
  auto separated = [&](const Vec3d& axis) {
    const double n2 = axis.squaredNorm();
    if (n2 < 1e-20) return false;  // parallel edges: covered by the face axes
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += A.half_extent[i] * std::abs(Ra.col(i).dot(axis));
      rb += B.half_extent[i] * std::abs(Rb.col(i).dot(axis));
    }
    return std::abs(d.dot(axis)) > ra + rb;
  };
  for (int i = 0; i < 3; ++i) {
    if (separated(Ra.col(i)) || separated(Rb.col(i))) return false;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (separated(Ra.col(i).cross(Rb.col(j)))) return false;
    }
  }
  return true;
}

double box_box_distance(const Box& A, const Box& B) {
  if (boxes_intersect(A, B)) return 0;
  // Disjoint boxes: the closest pair is a corner of one and the other box, or two edges (where
  // faces or an edge and a face are parallel, a corner or an edge crossing reaches it too).
  const std::array<Vec3d, 8> ca = A.corners(), cb = B.corners();
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3d& p : ca) best = std::min(best, point_box_distance(p, B));
  for (const Vec3d& p : cb) best = std::min(best, point_box_distance(p, A));
  double best2 = best * best;
  for (const auto& e : kEdges) {
    for (const auto& f : kEdges) {
      best2 = std::min(best2, segment_segment_distance_squared(ca[static_cast<std::size_t>(e[0])],
                                                               ca[static_cast<std::size_t>(e[1])],
                                                               cb[static_cast<std::size_t>(f[0])],
                                                               cb[static_cast<std::size_t>(f[1])]));
    }
  }
  return std::sqrt(best2);
}

double capsule_capsule_distance(const Capsule& a, const Capsule& b) {
  return segment_segment_distance(a.a, a.b, b.a, b.b) - a.radius - b.radius;
}

double capsule_box_distance(const Capsule& c, const Box& box) {
  return segment_box_distance(c.a, c.b, box) - c.radius;
}

double capsule_floor_clearance(const Capsule& c, double floor_z) {
  return std::min(c.a.z(), c.b.z()) - c.radius - floor_z;
}

double box_floor_clearance(const Box& box, double floor_z) {
  // The lowest corner: the centre's height less the extents along z of each axis.
  const Mat3d R = box.T_frame_box.linear();
  double reach = 0;
  for (int i = 0; i < 3; ++i) reach += box.half_extent[i] * std::abs(R(2, i));
  return box.T_frame_box.translation().z() - reach - floor_z;
}

Capsule transformed(const Pose& T, const Capsule& c) {
  return {T * c.a, T * c.b, c.radius};
}

Box transformed(const Pose& T, const Box& b) {
  return {T * b.T_frame_box, b.half_extent};
}

}  // namespace lightpaint
