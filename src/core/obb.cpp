#include "lightpaint/core/obb.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

void point_covariance(std::span<const Vec3d> points, Vec3d& mean, Mat3d& covariance) {
  mean.setZero();
  covariance.setZero();
  if (points.empty()) return;
  for (const Vec3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  for (const Vec3d& p : points) {
    const Vec3d d = p - mean;
    covariance += d * d.transpose();
  }
  covariance /= static_cast<double>(points.size());
}

void surface_covariance(const Mesh& mesh, Vec3d& mean, Mat3d& covariance) {
  // For a triangle (a, b, c) of area A, the second moment about the origin of its uniform area
  // distribution is A / 12 (9 m m^T + a a^T + b b^T + c c^T), m its centroid (Gottschalk's
  // formula). Sums over triangles, divided by the total area, give E[x x^T].
  double area = 0;
  Vec3d first = Vec3d::Zero();
  Mat3d second = Mat3d::Zero();
  // About a point near the surface, so that far-from-origin models keep their precision.
  const Vec3d origin = mesh.positions.empty() ? Vec3d::Zero() : mesh.positions.front();
  for (const Triangle& t : mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]] - origin, b = mesh.positions[t[1]] - origin,
                c = mesh.positions[t[2]] - origin;
    const double ta = 0.5 * (b - a).cross(c - a).norm();
    if (!(ta > 0)) continue;
    const Vec3d m = (a + b + c) / 3.0;
    area += ta;
    first += ta * m;
    second += ta / 12.0 *
              (9.0 * m * m.transpose() + a * a.transpose() + b * b.transpose() + c * c.transpose());
  }
  if (!(area > 0)) throw InputError("the mesh has zero surface area: nothing to orient a box by");
  const Vec3d mu = first / area;
  covariance = second / area - mu * mu.transpose();
  mean = mu + origin;
}

OBB obb_from_covariance(const Mat3d& covariance, std::span<const Vec3d> points) {
  Eigen::SelfAdjointEigenSolver<Mat3d> eig(covariance);
  // Eigen sorts eigenvalues increasingly: reverse for decreasing spread.
  Mat3d axes;
  for (int k = 0; k < 3; ++k) axes.col(k) = eig.eigenvectors().col(2 - k);
  for (int k = 0; k < 2; ++k) {
    Eigen::Index i;
    axes.col(k).cwiseAbs().maxCoeff(&i);
    if (axes(i, k) < 0) axes.col(k) = -axes.col(k);
  }
  axes.col(2) = axes.col(0).cross(axes.col(1));
  Vec3d lo = Vec3d::Constant(1e300), hi = Vec3d::Constant(-1e300);
  for (const Vec3d& p : points) {
    const Vec3d q = axes.transpose() * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  OBB box;
  box.axes = axes;
  if (points.empty()) return box;
  box.center = axes * (0.5 * (lo + hi));
  box.half_extent = 0.5 * (hi - lo);
  // Sort axes by decreasing extent (the covariance order need not match the extents').
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3,
            [&](int x, int y) { return box.half_extent[x] > box.half_extent[y]; });
  OBB sorted = box;
  for (int k = 0; k < 3; ++k) {
    sorted.axes.col(k) = box.axes.col(order[k]);
    sorted.half_extent[k] = box.half_extent[order[k]];
  }
  if (sorted.axes.determinant() < 0) sorted.axes.col(2) = -sorted.axes.col(2);
  return sorted;
}

OBB obb_of_points(std::span<const Vec3d> points) {
  Vec3d mean;
  Mat3d cov;
  point_covariance(points, mean, cov);
  return obb_from_covariance(cov, points);
}

OBB obb_of_mesh(const Mesh& mesh, CovarianceKind kind) {
  Vec3d mean;
  Mat3d cov;
  if (kind == CovarianceKind::surface) {
    surface_covariance(mesh, mean, cov);
  } else {
    point_covariance(mesh.positions, mean, cov);
  }
  return obb_from_covariance(cov, mesh.positions);
}

Vec3d principal_direction(std::span<const Vec3d> points) {
  if (points.size() < 2) return Vec3d::Zero();
  const Vec3d chord = points.back() - points.front();
  Vec3d dir;
  if (points.size() == 2) {
    dir = chord;
  } else {
    Vec3d mean;
    Mat3d cov;
    point_covariance(points, mean, cov);
    Eigen::SelfAdjointEigenSolver<Mat3d> eig(cov);
    dir = eig.eigenvectors().col(2);
  }
  if (dir.dot(chord) < 0) dir = -dir;
  const double n = dir.norm();
  return n > 0 ? Vec3d(dir / n) : Vec3d::Zero();
}

}  // namespace lightpaint
