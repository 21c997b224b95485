#pragma once
// Random vectors drawn in a fixed order. C++ leaves unspecified the order in which a call's
// arguments are evaluated: Vec3d(d(rng), d(rng), d(rng)) is one vector under GCC (last argument
// first) and another under clang (first argument first), so a seed gave other studio scenes,
// other random planes and other test inputs with each compiler. These draw the last component
// first, as GCC did, so the seeds keep the scenes the README's figures were measured on.
#include "lightpaint/core/types.hpp"

namespace lightpaint {

template <class Distribution, class Engine>
Vec3d random_vec3(Distribution& d, Engine& rng) {
  const double z = d(rng);
  const double y = d(rng);
  const double x = d(rng);
  return {x, y, z};
}

template <class Distribution, class Engine>
Vec2d random_vec2(Distribution& d, Engine& rng) {
  const double y = d(rng);
  const double x = d(rng);
  return {x, y};
}

}  // namespace lightpaint
