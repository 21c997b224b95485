#pragma once
#include <cstdint>
#include <vector>

#include "lightpaint/slicing/contour.hpp"
#include "lightpaint/slicing/slice_mesh.hpp"

namespace lightpaint {

/// Turns the crossed triangles of one plane into stitched polylines. Every slicing method finds
/// the crossed triangles its own way and hands each to add(); the stitcher records the segment
/// and joins segments whose ends lie on the same mesh edge: through the mesh's edge neighbours
/// (SliceMesh::neighbours) and a per-triangle stamp of this plane's segment, or, on non-manifold
/// edges, through a small hash table of the plane's such edges keyed by their welded vertices. So
/// all methods give the same contour, bit for bit. A method should prefetch() each candidate's
/// lines while it works: on large meshes they are cache misses otherwise.
///
/// Robustness: a vertex exactly on the plane counts as on its positive side (as if the plane were
/// moved by an infinitesimal toward its negative side). Each triangle then has either no crossed
/// edge or exactly two, every crossed edge's point is computed once from its two end vertices in
/// a fixed order, and a closed manifold mesh always gives closed loops; zero-length segments that
/// this makes at vertices on the plane are dropped from the output.
///
/// Loops run counter-clockwise seen from the plane's positive side for an outward-oriented mesh.
/// Not thread-safe: one stitcher per thread. Allocates nothing once its buffers have grown.
class Stitcher {
 public:
  explicit Stitcher(const SliceMesh& mesh);

  void begin();
  /// Offers triangle t with the plane_distance() of its three corners; adds its segment if the
  /// plane crosses it.
  void add(std::uint32_t t, double s0, double s1, double s2) {
    const unsigned mask = (s0 >= 0 ? 1u : 0u) | (s1 >= 0 ? 2u : 0u) | (s2 >= 0 ? 4u : 0u);
    if (mask != 0u && mask != 7u) add_crossed(t, mask, s0, s1, s2);
  }
  /// Offers triangle t of the SliceMesh.
  void add_triangle(const Plane& plane, std::uint32_t t) {
    const Triangle& tri = mesh_.triangles[t];
    const Vec3d* v = mesh_.vertices.data();
    add(t, plane_distance(plane, v[tri[0]]), plane_distance(plane, v[tri[1]]),
        plane_distance(plane, v[tri[2]]));
  }
  void finish(Contour& out);
  /// Its per-triangle stamps and the per-plane buffers grown so far.
  std::size_t memory_bytes() const {
    return segment_of_.capacity() * sizeof(SegmentOf) + table_.capacity() * sizeof(EdgeSlot) +
           segments_.capacity() * sizeof(Segment) + partner_.capacity() * sizeof(std::uint32_t);
  }
  /// Fetches what add() and finish() will read and write for triangle t, so that a method may
  /// overlap those cache misses with its own work.
  void prefetch(std::uint32_t t) const {
    __builtin_prefetch(&segment_of_[t], 1);
    __builtin_prefetch(&mesh_.neighbours[3 * std::size_t{t}]);
    __builtin_prefetch(&mesh_.source[t]);
  }

 private:
  struct Segment {  // 32 bytes: what a triangle's segment is, computed only in emit()
    double s[3];    // plane_distance() of the triangle's corners
    std::uint32_t tri;
    std::uint8_t edge[2];  // the triangle edge of each end (start, end)
  };
  struct EdgeSlot {  // one crossed edge of this plane
    std::uint64_t key;
    std::uint32_t frame;
    std::uint32_t count;
    std::uint32_t end[2];  // the first two segment ends on it (2 * segment + 0 start / 1 end)
  };
  struct SegmentOf {        // per mesh triangle: its segment this plane
    std::uint32_t frame;    // the plane that wrote it
    std::uint32_t segment;  // 4 * segment index + the triangle edge its segment starts on
  };
  struct Pending {
    std::uint64_t edge_key;
    std::uint32_t tri;
    std::uint32_t endpoint;
    bool operator<(const Pending& o) const {
      return edge_key != o.edge_key ? edge_key < o.edge_key : tri < o.tri;
    }
  };
  struct Component {
    std::uint32_t offset, count, min_tri;
    bool closed;
  };
  static constexpr std::uint32_t kNone = 0xffffffffu;

  // For a sign mask (bit k set when corner k is on the positive side), the edge where the
  // segment starts and the one where it ends; edge k joins corners k and k + 1. The segment
  // starts on the edge that goes from the positive to the negative side in the corner order and
  // ends on the one that comes back: on an outward-oriented mesh that runs counter-clockwise seen
  // from the positive side, and one triangle's end is its neighbour's start. Masks 0 and 7 (not
  // crossed) never get here. By mask: 001 corner 0 alone positive: edges 0 to 2; 010: 1 to 0;
  // 011 (corner 2 alone negative): 1 to 2; 100: 2 to 1; 101: 0 to 1; 110: 2 to 0.
  static constexpr std::uint8_t kStart[8] = {0, 0, 1, 1, 2, 0, 2, 0};
  static constexpr std::uint8_t kEnd[8] = {0, 2, 0, 2, 1, 1, 0, 0};
  void add_crossed(std::uint32_t t, unsigned mask, double s0, double s1, double s2) {
    const std::uint32_t i = static_cast<std::uint32_t>(segments_.size());
    segments_.push_back(Segment{{s0, s1, s2}, t, {kStart[mask], kEnd[mask]}});
    segment_of_[t] = SegmentOf{frame_, i << 2 | kStart[mask]};
  }
  /// The mesh edge of end k: its two welded vertex indices, lower first.
  std::uint64_t edge_key(const Segment& seg, int k) const;
  void insert_end(std::uint64_t key, std::uint32_t end);
  void pair_ends();
  /// The crossing point of end k, and its parameter u from the edge's lower-index vertex.
  double end_point(const Segment& seg, int k, Vec3d& point) const;
  /// The parameter of end k from its triangle edge's first corner (SegmentSource::t), given u.
  float end_param(const Segment& seg, int k, double u) const;
  void link();
  void walk();
  void emit(Contour& out);

  const SliceMesh& mesh_;
  std::uint32_t frame_ = 0;
  std::vector<EdgeSlot> table_;  // open addressing, a power of two in size
  std::size_t table_mask_ = 0;   // table_.size() - 1
  std::vector<Segment> segments_;
  std::vector<SegmentOf> segment_of_;   // per mesh triangle
  std::vector<std::uint32_t> partner_;  // per segment end point (2i start, 2i+1 end)
  std::vector<Pending> pending_;        // ends on non-manifold edges
  std::vector<char> visited_;
  std::vector<std::uint32_t> chain_;  // segment * 2 + flipped, per component
  std::vector<std::uint32_t> back_;
  std::vector<Component> components_;
  std::vector<double> u_;  // per point of a polyline: its u along its edge
  std::vector<Vec3d> points_;
};

}  // namespace lightpaint
