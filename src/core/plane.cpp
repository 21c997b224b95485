#include "lightpaint/core/plane.hpp"

#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

Plane Plane::from_normal_offset(const Vec3d& normal, double offset) {
  const double len = normal.norm();
  if (!std::isfinite(len) || !std::isfinite(offset)) {
    throw InputError("plane: the normal and offset must be finite numbers");
  }
  if (len < 1e-300) throw InputError("plane: the normal must not be the zero vector");
  return Plane{normal / len, offset / len};
}

}  // namespace lightpaint
