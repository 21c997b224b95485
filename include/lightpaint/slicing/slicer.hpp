#pragma once
#include <memory>
#include <string>
#include <string_view>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/plane.hpp"
#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {

struct SliceMesh;
class SliceIndex;
class Stitcher;

enum class SliceMethod {
  automatic,  ///< the fastest: bvh
  bvh,        ///< lightpaint's default structure (src/slicing/bvh.hpp)
  octree,     ///< the paper's AABB octree (§3.3.1)
  traversal,  ///< every triangle tested (the paper's baseline)
};

std::string_view to_string(SliceMethod method);
/// Parses "auto", "bvh", "octree" or "traversal"; throws InputError otherwise.
SliceMethod parse_slice_method(std::string_view name);

struct SlicerOptions {
  SliceMethod method = SliceMethod::automatic;
  /// Octree depth; -1 picks octree_level_for(triangle count), the level study's choice.
  int octree_level = -1;
  /// Most triangles in a BVH leaf, 1 to 64. 64 measured best or equal against 32 from 52k to
  /// 3.3M triangles (6-8% faster at 3.3M, random and sweep planes, alternate runs;
  /// docs/slicing.md): leaves are tested 16 triangles a vector on 8-bit coordinates, so wide leaves
  /// are cheap.
  int bvh_leaf_size = 64;
};

/// Slices one mesh by plane after plane: the structure is built once, in the constructor, and
/// each slice() touches only what the plane crosses (for bvh and octree). The mesh is copied into
/// the slicer's own prepared form and need not outlive it. Not thread-safe: one per thread.
class Slicer {
 public:
  explicit Slicer(const Mesh& mesh, const SlicerOptions& options = {});
  ~Slicer();
  Slicer(Slicer&&) noexcept;
  Slicer& operator=(Slicer&&) noexcept;

  /// Fills `out` (reusing its memory: no allocation once it has grown to the model's size).
  void slice(const Plane& plane, Contour& out);
  Contour slice(const Plane& plane);

  SliceMethod method() const { return method_; }
  int octree_level() const { return octree_level_; }  ///< -1 unless method() is octree
  std::size_t triangle_count() const;                 ///< after dropping degenerate ones
  std::size_t dropped_triangles() const;
  std::size_t memory_bytes() const;

 private:
  std::unique_ptr<SliceMesh> mesh_;
  std::unique_ptr<SliceIndex> index_;
  std::unique_ptr<Stitcher> stitcher_;
  SliceMethod method_;
  int octree_level_ = -1;
};

/// One-off slice: prepares the mesh, tests every triangle, stitches. For many planes of one mesh
/// build a Slicer instead.
Contour slice(const Mesh& mesh, const Plane& plane);

}  // namespace lightpaint
