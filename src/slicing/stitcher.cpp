#include "lightpaint/slicing/stitcher.hpp"

#include <algorithm>
#include <bit>

namespace lightpaint {
namespace {

constexpr int kNext[3] = {1, 2, 0};  // edge e joins corners e and kNext[e]
}  // namespace

Stitcher::Stitcher(const SliceMesh& mesh)
    : mesh_(mesh), segment_of_(mesh.triangles.size(), SegmentOf{0, 0}) {}

void Stitcher::begin() {
  segments_.clear();
  pending_.clear();
  if (++frame_ == 0) {  // the stamp wrapped after 2^32 planes: forget every old stamp
    for (EdgeSlot& e : table_) e.frame = 0;
    for (SegmentOf& s : segment_of_) s.frame = 0;
    frame_ = 1;
  }
}

// Pairs the segment ends on non-manifold edges (three or more triangles), in the order they were
// added, through a hash table of this plane's such edges. Whether
// the edge is new this plane or its second end arrives is a coin toss per end, so both cases are
// written as one with selects rather than a branch: a mispredicted branch costs more than the
// whole insert.
[[gnu::always_inline]] inline void Stitcher::insert_end(std::uint64_t key, std::uint32_t end) {
  const std::size_t mask = table_mask_;
  std::size_t h = (key * 0x9E3779B97F4A7C15ull) >> 32 & mask;
  while ((table_[h].frame == frame_) & (table_[h].key != key)) h = (h + 1) & mask;
  EdgeSlot& e = table_[h];
  const bool fresh = e.frame != frame_;
  if (!fresh && e.count >= 2) [[unlikely]] {
    // Three or more ends on one edge (a non-manifold edge): undo the pair, sort them out in
    // link().
    if (++e.count == 3) {
      partner_[e.end[0]] = partner_[e.end[1]] = kNone;
      for (std::uint32_t x : e.end) pending_.push_back(Pending{key, segments_[x >> 1].tri, x});
    }
    partner_[end] = kNone;
    pending_.push_back(Pending{key, segments_[end >> 1].tri, end});
    return;
  }
  // All ones when fresh: the selects below as masks, since the compiler makes branches of `?:`.
  const std::uint32_t m = 0u - static_cast<std::uint32_t>(fresh);
  const std::uint32_t first = e.end[0];  // a stale value when fresh: then not used
  e.key = key;
  e.frame = frame_;
  e.count = 2 - static_cast<std::uint32_t>(fresh);
  e.end[0] = (end & m) | (first & ~m);
  e.end[1] = (kNone & m) | (end & ~m);
  partner_[(end & m) | (first & ~m)] = (kNone & m) | (end & ~m);
  partner_[end] = (kNone & m) | (first & ~m);
}

void Stitcher::pair_ends() {
  const std::size_t ends = 2 * segments_.size();
  partner_.resize(ends);
  // Sized for every end, a bound on the non-manifold ones: at most half full, so a probe soon
  // meets a free slot. Grown once to the largest plane; only non-manifold ends touch it.
  if (2 * ends > table_.size()) {
    std::size_t size = 4096;
    while (size < 2 * ends) size *= 2;
    table_.assign(size, EdgeSlot{0, 0, 0, {kNone, kNone}});  // stamps 0: free this plane
    table_mask_ = size - 1;
  }
  // An end on an edge two triangles share meets the other triangle's segment through the mesh's
  // neighbours, the segment of that triangle this plane through segment_of_: two loads near
  // where this triangle's own data lie (Morton order), no hashing. Ends on boundary edges stay
  // open; those on non-manifold edges go through the hash table.
  const std::uint32_t* neighbours = mesh_.neighbours.data();
  const SegmentOf* segment_of = segment_of_.data();
  std::uint32_t* partner = partner_.data();
  const std::uint32_t frame = frame_;
  const std::uint32_t n = static_cast<std::uint32_t>(segments_.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    const Segment& seg = segments_[i];
    for (std::uint32_t k = 0; k < 2; ++k) {
      const std::uint32_t end = 2 * i + k;
      const std::uint32_t h = neighbours[3 * std::size_t{seg.tri} + seg.edge[k]];
      if (h >= SliceMesh::kShared) [[unlikely]] {
        if (h == SliceMesh::kShared) {
          insert_end(edge_key(seg, k), end);
        } else {
          partner[end] = kNone;
        }
        continue;
      }
      // The other triangle shares the crossed edge's two vertices, hence their sides: it is
      // crossed and was added this plane, with the shared edge as one of its two ends.
      const SegmentOf other = segment_of[h >> 2];
      const std::uint32_t j = other.segment >> 2;
      const std::uint32_t its_end =
          2 * j + static_cast<std::uint32_t>((other.segment & 3u) != (h & 3u));
      partner[end] = other.frame == frame ? its_end : kNone;
    }
  }
}

std::uint64_t Stitcher::edge_key(const Segment& seg, int k) const {
  const Triangle& tri = mesh_.triangles[seg.tri];
  const std::uint32_t a = tri[seg.edge[k]], b = tri[kNext[seg.edge[k]]];
  return std::uint64_t{std::min(a, b)} << 32 | std::max(a, b);
}

double Stitcher::end_point(const Segment& seg, int k, Vec3d& point) const {
  const Triangle& tri = mesh_.triangles[seg.tri];
  const int e = seg.edge[k];
  const int f = kNext[e];
  // The crossing is computed from the end with the lower vertex index, so that both triangles of
  // the edge get the very same point. Selects, not branches: `forward` is a coin toss.
  const int fm = -static_cast<int>(tri[e] < tri[f]);  // all ones when forward
  const int lo = (e & fm) | (f & ~fm);
  const int hi = e + f - lo;
  // The edge is crossed, so s[lo] and s[hi] have opposite signs (zero counting as positive)
  // and at most one is zero. s[lo] == 0 gives u = 0 and the point a; s[hi] == 0 gives u = 1,
  // where a + (b - a) may round away from b, so b is taken.
  const double slo = seg.s[lo], shi = seg.s[hi];
  const bool at_b = shi == 0;
  const double u = slo / (slo - shi);
  const Vec3d& a = mesh_.vertices[tri[lo]];
  const Vec3d& b = mesh_.vertices[tri[hi]];
  for (int c = 0; c < 3; ++c) {
    const double q = a[c] + u * (b[c] - a[c]);
    point[c] = at_b ? b[c] : q;
  }
  return at_b ? 1.0 : u;
}

float Stitcher::end_param(const Segment& seg, int k, double u) const {
  // u runs from the edge's lower-index end; the parameter from corner e is u when that is e.
  const Triangle& tri = mesh_.triangles[seg.tri];
  const int e = seg.edge[k];
  const std::uint32_t m = 0u - static_cast<std::uint32_t>(tri[e] < tri[kNext[e]]);
  const std::uint32_t along = std::bit_cast<std::uint32_t>(static_cast<float>(u));
  const std::uint32_t back = std::bit_cast<std::uint32_t>(static_cast<float>(1.0 - u));
  return std::bit_cast<float>((along & m) | (back & ~m));
}

void Stitcher::link() {
  // Three or more triangles on one edge: pair their ends in order of triangle index, so every
  // method pairs them alike; an odd one out ends a chain.
  std::sort(pending_.begin(), pending_.end());
  for (std::size_t i = 0; i + 1 < pending_.size();) {
    if (pending_[i].edge_key == pending_[i + 1].edge_key) {
      partner_[pending_[i].endpoint] = pending_[i + 1].endpoint;
      partner_[pending_[i + 1].endpoint] = pending_[i].endpoint;
      i += 2;
    } else {
      ++i;
    }
  }
}

void Stitcher::walk() {
  const std::uint32_t n = static_cast<std::uint32_t>(segments_.size());
  visited_.assign(n, 0);
  chain_.clear();
  components_.clear();
  for (std::uint32_t first = 0; first < n; ++first) {
    if (visited_[first]) continue;
    const std::uint32_t offset = static_cast<std::uint32_t>(chain_.size());
    visited_[first] = 1;
    chain_.push_back(2 * first);
    bool closed = false;
    // Forward: leave each segment by its far end (its end point, or its start when flipped).
    for (std::uint32_t cur = 2 * first;;) {
      const std::uint32_t exit = (cur & ~1u) + ((cur & 1u) ? 0u : 1u);
      const std::uint32_t q = partner_[exit];
      if (q == kNone) break;
      const std::uint32_t j = q >> 1;
      if (j == first) {
        closed = true;
        break;
      }
      if (visited_[j]) break;
      visited_[j] = 1;
      cur = 2 * j + ((q & 1u) ? 1u : 0u);  // entered at its end: traversed flipped
      chain_.push_back(cur);
    }
    if (!closed) {
      // Backward from the first segment's start, then put those in front, in forward order.
      back_.clear();
      for (std::uint32_t q = partner_[2 * first]; q != kNone;) {
        const std::uint32_t j = q >> 1;
        if (visited_[j]) break;
        visited_[j] = 1;
        const bool flipped = (q & 1u) == 0;  // its exit, going forward, is the end we met
        back_.push_back(2 * j + (flipped ? 1u : 0u));
        q = partner_[2 * j + (flipped ? 1u : 0u)];
      }
      chain_.insert(chain_.begin() + offset, back_.rbegin(), back_.rend());
    }
    const auto begin = chain_.begin() + offset;
    auto min_it = std::min_element(begin, chain_.end(), [&](std::uint32_t x, std::uint32_t y) {
      return segments_[x >> 1].tri < segments_[y >> 1].tri;
    });
    // Canonical form, whatever order the method found the triangles in: the segment of the
    // lowest triangle index runs in its own direction, and a loop starts there.
    if (*min_it & 1u) {
      std::reverse(begin, chain_.end());
      for (auto it = begin; it != chain_.end(); ++it) *it ^= 1u;
      min_it = std::min_element(begin, chain_.end(), [&](std::uint32_t x, std::uint32_t y) {
        return segments_[x >> 1].tri < segments_[y >> 1].tri;
      });
    }
    const std::uint32_t min_tri = segments_[*min_it >> 1].tri;
    if (closed) std::rotate(begin, min_it, chain_.end());
    components_.push_back(
        Component{offset, static_cast<std::uint32_t>(chain_.size() - offset), min_tri, closed});
  }
  std::sort(components_.begin(), components_.end(),
            [](const Component& x, const Component& y) { return x.min_tri < y.min_tri; });
}

void Stitcher::emit(Contour& out) {
  for (const Component& c : components_) {
    const std::uint32_t n = c.count;
    // Each point once: consecutive segments of a polyline meet on one mesh edge, so the end of
    // one is the start of the next, the same point and the same u along the edge.
    u_.resize(n + 1);
    points_.resize(n + 1);
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t entry = chain_[c.offset + k];  // entered by end 1 when flipped
      u_[k] = end_point(segments_[entry >> 1], static_cast<int>(entry & 1u), points_[k]);
    }
    const std::uint32_t last = chain_[c.offset + n - 1];
    if (c.closed) {
      u_[n] = u_[0];
      points_[n] = points_[0];
    } else {
      u_[n] = end_point(segments_[last >> 1], 1 - static_cast<int>(last & 1u), points_[n]);
    }
    const std::uint32_t begin = static_cast<std::uint32_t>(out.points.size());
    auto push = [&](const Vec3d& p, const SegmentSource& src) {
      if (out.points.size() > begin && out.points.back() == p) {
        out.sources.back() = src;  // the segment that ended here had zero length
        return;
      }
      out.points.push_back(p);
      out.sources.push_back(src);
    };
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t entry = chain_[c.offset + k];
      const Segment& seg = segments_[entry >> 1];
      const int a = static_cast<int>(entry & 1u);
      SegmentSource src;
      src.triangle = mesh_.source[seg.tri];
      src.edge[0] = seg.edge[a];
      src.edge[1] = seg.edge[1 - a];
      src.t[0] = end_param(seg, a, u_[k]);
      src.t[1] = end_param(seg, 1 - a, u_[k + 1]);
      push(points_[k], src);
    }
    if (c.closed) {
      if (out.points.size() - begin > 1 && out.points.back() == out.points[begin]) {
        out.points.pop_back();
        out.sources.pop_back();
      }
    } else {
      const SegmentSource final_source = out.sources.back();
      push(points_[n], final_source);
    }
    const std::uint32_t end = static_cast<std::uint32_t>(out.points.size());
    if (end - begin < 2) {  // the plane only touched the mesh at a point
      out.points.resize(begin);
      out.sources.resize(begin);
      continue;
    }
    out.polylines.push_back(Contour::Range{begin, end, c.closed});
  }
}

void Stitcher::finish(Contour& out) {
  out.clear();
  out.triangles_crossed = segments_.size();
  pair_ends();
  link();
  walk();
  emit(out);
}

}  // namespace lightpaint
