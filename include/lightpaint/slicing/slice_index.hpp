#pragma once
#include <cstddef>

#include "lightpaint/core/plane.hpp"
#include "lightpaint/slicing/stitcher.hpp"

namespace lightpaint {

/// A way of finding the triangles a plane crosses: each slicing method is one. collect() offers
/// the stitcher every triangle the plane may cross (with the plane_distance() of its corners).
class SliceIndex {
 public:
  virtual ~SliceIndex() = default;
  virtual void collect(const Plane& plane, Stitcher& stitcher) = 0;
  virtual std::size_t memory_bytes() const = 0;
};

}  // namespace lightpaint
