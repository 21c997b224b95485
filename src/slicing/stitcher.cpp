#include "lightpaint/slicing/stitcher.hpp"

#include <algorithm>
#include <bit>

namespace lightpaint {
namespace {

// For a sign mask (bit k set when corner k is on the positive side), the edge where the contour
// enters the triangle and the edge where it leaves. Edge k joins corners k and k+1. The segment
// starts on the edge that goes from the positive to the negative side in the corner order and
// ends on the one that comes back: on an outward-oriented mesh that runs counter-clockwise seen
// from the positive side, and the end of one triangle's segment is the start of its neighbour's.
struct EdgePair {
  std::uint8_t start, end;
};
constexpr EdgePair kEdges[8] = {
    {0, 0},  // 000: not crossed
    {0, 2},  // 001: corner 0 alone positive
    {1, 0},  // 010: corner 1
    {1, 2},  // 011: corner 2 alone negative
    {2, 1},  // 100: corner 2
    {0, 1},  // 101: corner 1 alone negative
    {2, 0},  // 110: corner 0 alone negative
    {0, 0},  // 111: not crossed
};
}  // namespace

Stitcher::Stitcher(const SliceMesh& mesh) : mesh_(mesh) {}

void Stitcher::begin() {
  segments_.clear();
  pending_.clear();
  partner_.clear();
  table_used_ = 0;
  if (table_.empty()) {
    table_.assign(4096, EdgeSlot{0, 0, 0, {kNone, kNone}});
    table_mask_ = table_.size() - 1;
  }
  if (++frame_ == 0) {  // the stamp wrapped after 2^32 planes: forget every old stamp
    for (EdgeSlot& e : table_) e.frame = 0;
    frame_ = 1;
  }
}

void Stitcher::grow_table() {
  std::vector<EdgeSlot> old(2 * table_.size(), EdgeSlot{0, 0, 0, {kNone, kNone}});
  old.swap(table_);
  table_mask_ = table_.size() - 1;
  const std::size_t mask = table_mask_;
  for (const EdgeSlot& e : old) {
    if (e.frame != frame_) continue;
    std::size_t h = (e.key * 0x9E3779B97F4A7C15ull) >> 32 & mask;
    while (table_[h].frame == frame_) h = (h + 1) & mask;
    table_[h] = e;
  }
}

// Pairs segment ends that lie on the same mesh edge as they arrive. Inlined into add_crossed:
// the call itself was 40% of its instructions. Whether the edge is new this plane or its second
// end arrives is a coin toss per end, so both cases are written as one with selects rather than a
// branch: a mispredicted branch costs more than the whole insert.
[[gnu::always_inline]] inline void Stitcher::insert_end(std::uint64_t key, std::uint32_t end) {
  partner_.push_back(kNone);
  if (2 * (table_used_ + 1) > table_mask_) grow_table();  // keep it at most half full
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
  table_used_ += static_cast<std::size_t>(fresh);
  partner_[(end & m) | (first & ~m)] = (kNone & m) | (end & ~m);
  partner_[end] = (kNone & m) | (first & ~m);
}

void Stitcher::add_crossed(std::uint32_t t, unsigned mask, double s0, double s1, double s2) {
  const Triangle& tri = mesh_.triangles[t];
  const double s[3] = {s0, s1, s2};
  const EdgePair edges = kEdges[mask];
  Segment seg;
  seg.tri = t;
  seg.edge[0] = edges.start;
  seg.edge[1] = edges.end;
  for (int k = 0; k < 2; ++k) {
    const int e = seg.edge[k];
    constexpr int kNext[3] = {1, 2, 0};
    const int f = kNext[e];
    // Compute the crossing from the end with the lower vertex index, so that both triangles of
    // the edge get the very same point. Selects, not branches: `forward` is a coin toss.
    const bool forward = tri[e] < tri[f];
    const int fm = -static_cast<int>(forward);  // all ones when forward
    const int lo = (e & fm) | (f & ~fm);
    const int hi = e + f - lo;
    seg.key[k] = std::uint64_t{tri[lo]} << 32 | tri[hi];
    const Vec3d& a = mesh_.vertices[tri[lo]];
    const Vec3d& b = mesh_.vertices[tri[hi]];
    // The edge is crossed, so s[lo] and s[hi] have opposite signs (zero counting as positive)
    // and at most one is zero. s[lo] == 0 gives u = 0 and the point a; s[hi] == 0 gives u = 1,
    // where a + (b - a) may round away from b, so b is taken.
    const bool at_b = s[hi] == 0;
    double u = s[lo] / (s[lo] - s[hi]);
    for (int c = 0; c < 3; ++c) {
      const double q = a[c] + u * (b[c] - a[c]);
      seg.p[k][c] = at_b ? b[c] : q;
    }
    u = at_b ? 1.0 : u;
    const float along = static_cast<float>(u), back = static_cast<float>(1.0 - u);
    const std::uint32_t bits =
        (std::bit_cast<std::uint32_t>(along) & static_cast<std::uint32_t>(fm)) |
        (std::bit_cast<std::uint32_t>(back) & ~static_cast<std::uint32_t>(fm));
    seg.t[k] = std::bit_cast<float>(bits);
  }
  const std::uint32_t i = static_cast<std::uint32_t>(segments_.size());
  segments_.push_back(seg);
  insert_end(seg.key[0], 2 * i);
  insert_end(seg.key[1], 2 * i + 1);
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

void Stitcher::emit(Contour& out) const {
  auto source_of = [&](const Segment& seg, bool flipped) {
    SegmentSource src;
    src.triangle = mesh_.source[seg.tri];
    const int a = flipped ? 1 : 0;
    src.edge[0] = seg.edge[a];
    src.edge[1] = seg.edge[1 - a];
    src.t[0] = seg.t[a];
    src.t[1] = seg.t[1 - a];
    return src;
  };
  for (const Component& c : components_) {
    const std::uint32_t begin = static_cast<std::uint32_t>(out.points.size());
    auto push = [&](const Vec3d& p, const SegmentSource& src) {
      if (out.points.size() > begin && out.points.back() == p) {
        out.sources.back() = src;  // the segment that ended here had zero length
        return;
      }
      out.points.push_back(p);
      out.sources.push_back(src);
    };
    for (std::uint32_t k = 0; k < c.count; ++k) {
      const std::uint32_t entry = chain_[c.offset + k];
      const Segment& seg = segments_[entry >> 1];
      const bool flipped = entry & 1u;
      push(seg.p[flipped ? 1 : 0], source_of(seg, flipped));
    }
    if (c.closed) {
      if (out.points.size() - begin > 1 && out.points.back() == out.points[begin]) {
        out.points.pop_back();
        out.sources.pop_back();
      }
    } else {
      const std::uint32_t entry = chain_[c.offset + c.count - 1];
      const Segment& seg = segments_[entry >> 1];
      const bool flipped = entry & 1u;
      const SegmentSource last = out.sources.back();
      push(seg.p[flipped ? 0 : 1], last);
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
  link();
  walk();
  emit(out);
}

}  // namespace lightpaint
