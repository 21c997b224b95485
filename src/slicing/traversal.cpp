#include "lightpaint/slicing/traversal.hpp"

namespace lightpaint {

TraversalIndex::TraversalIndex(const SliceMesh& mesh)
    : mesh_(mesh), distance_(mesh.vertices.size()) {}

void TraversalIndex::collect(const Plane& plane, Stitcher& stitcher) {
  const std::size_t nv = mesh_.vertices.size();
  for (std::size_t v = 0; v < nv; ++v) distance_[v] = plane_distance(plane, mesh_.vertices[v]);
  const std::size_t nt = mesh_.triangles.size();
  for (std::size_t t = 0; t < nt; ++t) {
    const Triangle& tri = mesh_.triangles[t];
    stitcher.add(static_cast<std::uint32_t>(t), distance_[tri[0]], distance_[tri[1]],
                 distance_[tri[2]]);
  }
}

}  // namespace lightpaint
