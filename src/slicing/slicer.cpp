#include "lightpaint/slicing/slicer.hpp"

#include "lightpaint/core/error.hpp"
#include "lightpaint/slicing/octree.hpp"
#include "lightpaint/slicing/slice_mesh.hpp"
#include "lightpaint/slicing/stitcher.hpp"
#include "lightpaint/slicing/traversal.hpp"
#include "slicing/bvh.hpp"

namespace lightpaint {

std::string_view to_string(SliceMethod method) {
  switch (method) {
    case SliceMethod::automatic:
      return "auto";
    case SliceMethod::bvh:
      return "bvh";
    case SliceMethod::octree:
      return "octree";
    case SliceMethod::traversal:
      return "traversal";
  }
  return "?";
}

SliceMethod parse_slice_method(std::string_view name) {
  for (SliceMethod m :
       {SliceMethod::automatic, SliceMethod::bvh, SliceMethod::octree, SliceMethod::traversal}) {
    if (name == to_string(m)) return m;
  }
  throw InputError("unknown slicing method '" + std::string(name) +
                   "': use auto, bvh, octree or traversal");
}

Slicer::Slicer(const Mesh& mesh, const SlicerOptions& options)
    : mesh_(std::make_unique<SliceMesh>(mesh)),
      stitcher_(std::make_unique<Stitcher>(*mesh_)),
      method_(options.method == SliceMethod::automatic ? SliceMethod::bvh : options.method) {
  switch (method_) {
    case SliceMethod::bvh:
      index_ = std::make_unique<Bvh>(*mesh_, options.bvh_leaf_size);
      break;
    case SliceMethod::octree:
      octree_level_ = options.octree_level == -1 ? octree_level_for(mesh_->triangles.size())
                                                 : options.octree_level;
      index_ = std::make_unique<Octree>(*mesh_, octree_level_);
      break;
    case SliceMethod::traversal:
    case SliceMethod::automatic:
      index_ = std::make_unique<TraversalIndex>(*mesh_);
      break;
  }
  std::vector<std::uint64_t>().swap(mesh_->morton);  // only the index's build needed them
}

Slicer::~Slicer() = default;
Slicer::Slicer(Slicer&&) noexcept = default;
Slicer& Slicer::operator=(Slicer&&) noexcept = default;

void Slicer::slice(const Plane& plane, Contour& out) {
  stitcher_->begin();
  index_->collect(plane, *stitcher_);
  stitcher_->finish(out);
}

Contour Slicer::slice(const Plane& plane) {
  Contour out;
  slice(plane, out);
  return out;
}

std::size_t Slicer::triangle_count() const {
  return mesh_->triangles.size();
}
std::size_t Slicer::dropped_triangles() const {
  return mesh_->dropped_triangles;
}

std::size_t Slicer::memory_bytes() const {
  const SliceMesh& m = *mesh_;
  return m.vertices.capacity() * sizeof(Vec3d) + m.triangles.capacity() * sizeof(Triangle) +
         m.source.capacity() * sizeof(std::uint32_t) +
         m.neighbours.capacity() * sizeof(std::uint32_t) + index_->memory_bytes() +
         stitcher_->memory_bytes();
}

Contour slice(const Mesh& mesh, const Plane& plane) {
  Slicer slicer(mesh, SlicerOptions{SliceMethod::traversal});
  return slicer.slice(plane);
}

}  // namespace lightpaint
