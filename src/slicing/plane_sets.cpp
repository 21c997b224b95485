#include "lightpaint/slicing/plane_sets.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/random.hpp"

namespace lightpaint {
namespace {

std::pair<double, double> extent_along(const Mesh& mesh, const Vec3d& n) {
  double lo = 1e300, hi = -1e300;
  for (const Vec3d& p : mesh.positions) {
    lo = std::min(lo, n.dot(p));
    hi = std::max(hi, n.dot(p));
  }
  return {lo, hi};
}

}  // namespace

std::vector<Plane> random_planes(const Mesh& mesh, int count, std::uint64_t seed) {
  if (mesh.positions.empty()) throw InputError("random_planes: the mesh has no vertices");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<Plane> planes;
  while (static_cast<int>(planes.size()) < count) {
    const Vec3d n = random_vec3(gauss, rng);
    if (n.norm() < 1e-9) continue;
    const Vec3d unit = n.normalized();
    const auto [lo, hi] = extent_along(mesh, unit);
    planes.push_back(Plane{unit, std::uniform_real_distribution<double>(lo, hi)(rng)});
  }
  return planes;
}

std::vector<Plane> sweep_planes(const Mesh& mesh, double size_mm, double step_mm, double turn_rad) {
  if (mesh.positions.empty()) throw InputError("sweep_planes: the mesh has no vertices");
  if (!(size_mm > 0) || !(step_mm > 0)) {
    throw InputError("sweep_planes: the size and the step must be positive");
  }
  AABB box;
  for (const Vec3d& p : mesh.positions) box.add(p);
  int axis = 0;
  box.extent().maxCoeff(&axis);
  const double step = step_mm / size_mm * box.extent()[axis];
  const Vec3d start = Vec3d::Unit(axis);
  const Vec3d turn_axis = Vec3d::Unit((axis + 1) % 3);
  const auto [lo, hi] = extent_along(mesh, start);
  const int count = std::max(2, static_cast<int>((hi - lo) / step));
  std::vector<Plane> planes;
  planes.reserve(count);
  const Vec3d c = box.center();
  for (int i = 0; i < count; ++i) {
    const double f = static_cast<double>(i) / (count - 1);
    const Vec3d n = Eigen::AngleAxisd((f - 0.5) * turn_rad, turn_axis) * start;
    // The plane advances along the model's centre line at a constant step.
    const Vec3d point = c + (lo + step * i - start.dot(c)) * start;
    planes.push_back(Plane{n, n.dot(point)});
  }
  return planes;
}

}  // namespace lightpaint
