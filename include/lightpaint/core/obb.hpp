#pragma once
// Oriented bounding boxes from a covariance (Gottschalk, Lin and Manocha 1996; the paper's §3.2.3,
// Eq. 3).
#include <span>
#include <vector>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// A box with centre `center`, orthonormal axes (the columns of `axes`, a right-handed rotation,
/// sorted by decreasing extent) and half extents along them.
struct OBB {
  Vec3d center = Vec3d::Zero();
  Mat3d axes = Mat3d::Identity();
  Vec3d half_extent = Vec3d::Zero();

  Vec3d major_axis() const { return axes.col(0); }
  Vec3d extent() const { return 2 * half_extent; }
  /// Area of the face across the major axis: the display a straight sweep along it needs.
  double face_area() const { return 4 * half_extent.y() * half_extent.z(); }
};

/// Which covariance orients the box.
enum class CovarianceKind {
  vertices,  ///< of the vertex positions, as the paper: depends on how densely each part is meshed
  surface,   ///< of the surface, area-weighted: the same for any tessellation of the same shape
};

/// Mean and covariance of points (each point counted once).
void point_covariance(std::span<const Vec3d> points, Vec3d& mean, Mat3d& covariance);
/// Mean and covariance of the surface of a mesh, uniform over its area (exact for triangles).
/// Throws InputError if the mesh has zero area.
void surface_covariance(const Mesh& mesh, Vec3d& mean, Mat3d& covariance);

/// The box oriented by the eigenvectors of `covariance` that holds all `points`. The axis sign is
/// fixed (largest component positive, third axis = first × second) so results are reproducible.
OBB obb_from_covariance(const Mat3d& covariance, std::span<const Vec3d> points);
/// OBB of a point set (vertex covariance).
OBB obb_of_points(std::span<const Vec3d> points);
/// OBB of a mesh with the chosen covariance; holds every vertex.
OBB obb_of_mesh(const Mesh& mesh, CovarianceKind kind = CovarianceKind::surface);

/// The principal direction (unit) of a point sequence: its covariance's largest eigenvector; for
/// two points, the direction between them. Oriented from the first point towards the last.
Vec3d principal_direction(std::span<const Vec3d> points);

}  // namespace lightpaint
