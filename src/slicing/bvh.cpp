#include "slicing/bvh.hpp"

#include <immintrin.h>
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "core/huge_pages.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

// Corners are quantised to 8 bits within their leaf's box: a step of 1/255 of a leaf (a few
// triangles across) makes few false candidates, and a leaf of 64 triangles is 576 bytes.
constexpr double kLevels = 255.0;

float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The triangles of a leaf's quantised block that the plane m . q + c = 0 may cut, within
// `margin`, as bit j for triangle j. Each version runs in whole vectors (lanes past `count` read
// the next block or the padding and are masked off) and takes the bits straight from the vector
// compare, with no branch per triangle: such a branch would be mispredicted about as often as the
// plane is near.
using LeafTest = std::uint64_t (*)(const std::uint8_t*, std::uint32_t, float, float, float, float,
                                   float);

std::uint64_t low_bits(std::uint32_t count) {
  return count >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << count) - 1;
}

std::uint64_t leaf_bits_scalar(const std::uint8_t* block, std::uint32_t count, float mx, float my,
                               float mz, float cf, float margin) {
  std::uint64_t bits = 0;
  for (std::uint32_t j = 0; j < count; ++j) {
    const std::uint8_t* q = block + j;
    const float s0 = mx * float(q[0]) + my * float(q[count]) + mz * float(q[2 * count]) + cf;
    const float s1 =
        mx * float(q[3 * count]) + my * float(q[4 * count]) + mz * float(q[5 * count]) + cf;
    const float s2 =
        mx * float(q[6 * count]) + my * float(q[7 * count]) + mz * float(q[8 * count]) + cf;
    const float lo = std::min(s0, std::min(s1, s2));
    const float hi = std::max(s0, std::max(s1, s2));
    bits |= std::uint64_t((lo <= margin) & (hi >= -margin)) << j;
  }
  return bits;
}

// A row of 8 (or 16) quantised values as floats, and one corner's distance m . q + c.
__attribute__((target("avx2,fma"), always_inline)) inline __m256 row8(const std::uint8_t* p) {
  return _mm256_cvtepi32_ps(
      _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
__attribute__((target("avx2,fma"), always_inline)) inline __m256 corner8(const std::uint8_t* p,
                                                                         std::uint32_t count,
                                                                         __m256 vx, __m256 vy,
                                                                         __m256 vz, __m256 vc) {
  return _mm256_fmadd_ps(
      vx, row8(p),
      _mm256_fmadd_ps(vy, row8(p + count), _mm256_fmadd_ps(vz, row8(p + 2 * count), vc)));
}
__attribute__((target("avx512f"), always_inline)) inline __m512 row16(const std::uint8_t* p) {
  return _mm512_cvtepi32_ps(
      _mm512_cvtepu8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
}
__attribute__((target("avx512f"), always_inline)) inline __m512 corner16(const std::uint8_t* p,
                                                                         std::uint32_t count,
                                                                         __m512 vx, __m512 vy,
                                                                         __m512 vz, __m512 vc) {
  return _mm512_fmadd_ps(
      vx, row16(p),
      _mm512_fmadd_ps(vy, row16(p + count), _mm512_fmadd_ps(vz, row16(p + 2 * count), vc)));
}

__attribute__((target("avx2,fma"))) std::uint64_t leaf_bits_avx2(const std::uint8_t* block,
                                                                 std::uint32_t count, float mx,
                                                                 float my, float mz, float cf,
                                                                 float margin) {
  const __m256 vx = _mm256_set1_ps(mx), vy = _mm256_set1_ps(my), vz = _mm256_set1_ps(mz);
  const __m256 vc = _mm256_set1_ps(cf), vlo = _mm256_set1_ps(margin), vhi = _mm256_set1_ps(-margin);
  std::uint64_t bits = 0;
  for (std::uint32_t j = 0; j < count; j += 8) {
    const std::uint8_t* p = block + j;
    const __m256 s0 = corner8(p, count, vx, vy, vz, vc);
    const __m256 s1 = corner8(p + 3 * count, count, vx, vy, vz, vc);
    const __m256 s2 = corner8(p + 6 * count, count, vx, vy, vz, vc);
    const __m256 lo = _mm256_min_ps(s0, _mm256_min_ps(s1, s2));
    const __m256 hi = _mm256_max_ps(s0, _mm256_max_ps(s1, s2));
    const __m256 in =
        _mm256_and_ps(_mm256_cmp_ps(lo, vlo, _CMP_LE_OQ), _mm256_cmp_ps(hi, vhi, _CMP_GE_OQ));
    bits |= std::uint64_t(unsigned(_mm256_movemask_ps(in))) << j;
  }
  return bits & low_bits(count);
}

__attribute__((target("avx512f"))) std::uint64_t leaf_bits_avx512(const std::uint8_t* block,
                                                                  std::uint32_t count, float mx,
                                                                  float my, float mz, float cf,
                                                                  float margin) {
  const __m512 vx = _mm512_set1_ps(mx), vy = _mm512_set1_ps(my), vz = _mm512_set1_ps(mz);
  const __m512 vc = _mm512_set1_ps(cf), vlo = _mm512_set1_ps(margin), vhi = _mm512_set1_ps(-margin);
  std::uint64_t bits = 0;
  for (std::uint32_t j = 0; j < count; j += 16) {
    const std::uint8_t* p = block + j;
    const __m512 s0 = corner16(p, count, vx, vy, vz, vc);
    const __m512 s1 = corner16(p + 3 * count, count, vx, vy, vz, vc);
    const __m512 s2 = corner16(p + 6 * count, count, vx, vy, vz, vc);
    const __m512 lo = _mm512_min_ps(s0, _mm512_min_ps(s1, s2));
    const __m512 hi = _mm512_max_ps(s0, _mm512_max_ps(s1, s2));
    const __mmask16 in =
        _mm512_cmp_ps_mask(lo, vlo, _CMP_LE_OQ) & _mm512_cmp_ps_mask(hi, vhi, _CMP_GE_OQ);
    bits |= std::uint64_t(in) << j;
  }
  return bits & low_bits(count);
}

// The widest this processor runs; the same bits from each (the margin covers the rounding of
// either order of operations).
LeafTest pick_leaf_test() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return leaf_bits_avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return leaf_bits_avx2;
  return leaf_bits_scalar;
}

}  // namespace

Bvh::Bvh(const SliceMesh& mesh, int leaf_size) : mesh_(mesh), leaf_size_(leaf_size) {
  if (leaf_size < 1 || leaf_size > 64) {  // a leaf's candidates are bits of one word
    throw InputError("bvh leaf size must be between 1 and 64, got " + std::to_string(leaf_size));
  }
  const std::size_t n = mesh.triangles.size();
  // Halving runs of at least leaf_size / 2 triangles makes at most 4 n / leaf_size nodes.
  reserve_huge(nodes_, 4 * (n / static_cast<std::size_t>(leaf_size) + 1));
  // Padded so the leaf test may run in whole vectors of 16 past a leaf's last triangle.
  reserve_huge(quantized_, 9 * n + 9 * 16);
  quantized_.resize(9 * n + 9 * 16);
  leaf_test_ = pick_leaf_test();
  build(0, static_cast<std::uint32_t>(n));
  stack_.reserve(128);
}

std::uint32_t Bvh::build(std::uint32_t begin, std::uint32_t end) {
  const std::uint32_t id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{});
  if (end - begin <= static_cast<std::uint32_t>(leaf_size_)) {
    AABB box;
    for (std::uint32_t t = begin; t < end; ++t) {
      for (std::uint32_t v : mesh_.triangles[t]) box.add(mesh_.vertices[v]);
    }
    Node& node = nodes_[id];
    for (int a = 0; a < 3; ++a) {
      node.lo[a] = round_down(box.min[a]);
      node.hi[a] = round_up(box.max[a]);
    }
    node.index = begin;
    node.count = end - begin;
    // The leaf's block of quantised corners: coordinate-major, so that a coordinate of all its
    // triangles is contiguous (SIMD) and the whole block is one stretch of memory.
    const std::uint32_t count = end - begin;
    std::uint8_t* block = quantized_.data() + 9 * std::size_t{begin};
    double lo[3], scale[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = node.lo[a];
      const double span = double(node.hi[a]) - lo[a];
      scale[a] = span > 0 ? kLevels / span : 0.0;
    }
    for (std::uint32_t j = 0; j < count; ++j) {
      const Triangle& tri = mesh_.triangles[begin + j];
      for (int k = 0; k < 3; ++k) {
        const Vec3d& p = mesh_.vertices[tri[k]];
        for (int a = 0; a < 3; ++a) {
          const double q = (p[a] - lo[a]) * scale[a] + 0.5;
          block[(3 * k + a) * count + j] = static_cast<std::uint8_t>(std::clamp(q, 0.0, kLevels));
        }
      }
    }
    return id;
  }
  // Split where the highest Morton bit that differs across the run changes (as in Karras'
  // LBVH): the halves are the two halves of an octree cell, compact boxes. Halving the count
  // instead cuts the curve anywhere and leaves L-shaped, loosely boxed pieces. A run of equal
  // codes (a dense spot) is halved.
  const std::uint64_t* code = mesh_.morton.data();
  std::uint32_t mid = begin + (end - begin) / 2;
  if (code[begin] != code[end - 1]) {
    const int bit = 63 - __builtin_clzll(code[begin] ^ code[end - 1]);
    const std::uint64_t mask = std::uint64_t{1} << bit;
    mid = static_cast<std::uint32_t>(
        std::partition_point(code + begin, code + end,
                             [&](std::uint64_t c) { return (c & mask) == 0; }) -
        code);
  }
  const std::uint32_t left = build(begin, mid);
  const std::uint32_t right = build(mid, end);
  Node& node = nodes_[id];
  for (int a = 0; a < 3; ++a) {
    node.lo[a] = std::min(nodes_[left].lo[a], nodes_[right].lo[a]);
    node.hi[a] = std::max(nodes_[left].hi[a], nodes_[right].hi[a]);
  }
  node.index = right;
  node.count = 0;
  return id;
}

void Bvh::descend(const Plane& plane, double tol, std::vector<std::uint32_t>& leaves) {
  const double nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z();
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  leaves.clear();
  stack_.clear();
  std::uint32_t id = 0;
  for (;;) {
    const Node& node = nodes_[id];
    const double cx = 0.5 * (double(node.lo[0]) + double(node.hi[0]));
    const double cy = 0.5 * (double(node.lo[1]) + double(node.hi[1]));
    const double cz = 0.5 * (double(node.lo[2]) + double(node.hi[2]));
    const double radius = 0.5 * (ax * (double(node.hi[0]) - double(node.lo[0])) +
                                 ay * (double(node.hi[1]) - double(node.lo[1])) +
                                 az * (double(node.hi[2]) - double(node.lo[2])));
    const double center = nx * cx + ny * cy + nz * cz - plane.offset;
    const bool cut = center - radius <= tol && center + radius >= -tol;
    if (cut && node.count == 0) {
      // The left child is next in memory; the right one is far: fetch it while the left
      // subtree is walked.
      __builtin_prefetch(&nodes_[node.index]);
      stack_.push_back(node.index);
      ++id;
      continue;
    }
    if (cut) leaves.push_back(id);
    if (stack_.empty()) break;
    id = stack_.back();
    stack_.pop_back();
  }
}

double Bvh::shift(const Plane& a, const Plane& b) const {
  // The largest change of the signed distance over the model's box: a linear function of x, so
  // its largest magnitude is at a corner: at the centre plus the half extents weighted by the
  // normal's change. With a margin for the rounding of either plane's distances.
  const Vec3d dn = b.normal - a.normal;
  const Vec3d c = mesh_.bbox.center(), h = 0.5 * mesh_.bbox.extent();
  return std::abs(dn.dot(c) - (b.offset - a.offset)) + dn.cwiseAbs().dot(h) +
         1e-12 * (std::abs(a.offset) + std::abs(b.offset) + 6 * mesh_.max_abs_coordinate);
}

void Bvh::build_slab(const Plane& plane, double reach) {
  slab_plane_ = plane;
  slab_reach_ = reach;
  descend(plane, reach, slab_leaves_);
  const std::size_t n = slab_leaves_.size();
  for (auto& v : slab_box_) v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Node& node = nodes_[slab_leaves_[i]];
    for (int a = 0; a < 3; ++a) {
      // Centre to the nearest float (the filter's margin covers it), half extent rounded up.
      slab_box_[a][i] = static_cast<float>(0.5 * (double(node.lo[a]) + double(node.hi[a])));
      slab_box_[3 + a][i] = round_up(0.5 * (double(node.hi[a]) - double(node.lo[a])));
    }
  }
}

void Bvh::filter_slab(const Plane& plane, double tol) {
  const std::size_t n = slab_leaves_.size();
  leaves_.resize(n);
  const float nx = float(plane.normal.x()), ny = float(plane.normal.y()),
              nz = float(plane.normal.z()), d = float(plane.offset);
  const float ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  // Float rounding of the normal, the offset and the sums, relative to the coordinates' size: a
  // few units of 2^-24 of it; far more is allowed, since a leaf kept in vain costs little and
  // one dropped would lose triangles.
  const float margin =
      float(tol + 1e-5 * (std::abs(plane.offset) + 3.0 * mesh_.max_abs_coordinate));
  const float* __restrict cx = slab_box_[0].data();
  const float* __restrict cy = slab_box_[1].data();
  const float* __restrict cz = slab_box_[2].data();
  const float* __restrict ex = slab_box_[3].data();
  const float* __restrict ey = slab_box_[4].data();
  const float* __restrict ez = slab_box_[5].data();
  std::uint32_t* out = leaves_.data();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {  // branch-free: written always, kept by the count
    const float center = nx * cx[i] + ny * cy[i] + nz * cz[i] - d;
    const float radius = ax * ex[i] + ay * ey[i] + az * ez[i] + margin;
    out[kept] = slab_leaves_[i];
    kept += static_cast<std::size_t>(std::abs(center) <= radius);
  }
  leaves_.resize(kept);
}

void Bvh::collect(const Plane& plane, Stitcher& stitcher) {
  const double tol = cull_tolerance(mesh_, plane);
  const double nx = plane.normal.x(), ny = plane.normal.y(), nz = plane.normal.z();

  // Pass 1: the leaves whose boxes the plane cuts. Consecutive planes of a sweep are close, so
  // rather than descend the tree for each, descend once for a slab around the plane, wide enough
  // for the next few, and test only the slab's leaves (in the tree's order, so the leaves come
  // out as a descent would give them) while the planes stay inside it.
  const double moved = has_last_ ? shift(last_plane_, plane) : kInfinity;
  last_plane_ = plane;
  has_last_ = true;
  const double diagonal = mesh_.bbox.extent().norm();
  if (has_slab_ && shift(slab_plane_, plane) + tol <= slab_reach_) {
    filter_slab(plane, tol);
  } else if (moved <= kSweepStep * diagonal) {
    build_slab(plane, tol + std::max(kSlabPlanes * moved, kSlabMin * diagonal));
    has_slab_ = true;
    filter_slab(plane, tol);
  } else {
    has_slab_ = false;
    descend(plane, tol, leaves_);
  }

  // Pass 2: the leaves' triangles on their quantised corners, the data of leaves a few ahead
  // fetched meanwhile, so that the cache misses overlap instead of following one another.
  // Passes 2 and 3 are split from the descent because each of its steps depends on the last.
  constexpr std::size_t kAhead = 8;
  const std::size_t nl = leaves_.size();
  // Room for every triangle of the cut leaves; grown, never cleared, so no per-plane fill.
  if (candidates_.size() < nl * static_cast<std::size_t>(leaf_size_)) {
    candidates_.resize(nl * static_cast<std::size_t>(leaf_size_));
  }
  std::uint32_t* out = candidates_.data();
  for (std::size_t i = 0; i < nl; ++i) {
    // Leaf nodes twice as far ahead: from a slab, unlike a descent, they are not in cache yet.
    if (i + 2 * kAhead < nl) __builtin_prefetch(&nodes_[leaves_[i + 2 * kAhead]]);
    if (i + kAhead < nl) {
      const Node& ahead = nodes_[leaves_[i + kAhead]];
      const std::uint8_t* block = quantized_.data() + 9 * std::size_t{ahead.index};
      for (std::uint32_t b = 0; b < 9 * ahead.count; b += 64) __builtin_prefetch(block + b);
    }
    const Node& node = nodes_[leaves_[i]];
    // The plane in the leaf's quantised coordinates: s(q) = m . q + c. Rounding to the grid
    // moves a corner by at most half a step per axis, so s by at most 0.5 sum |m|; the float
    // arithmetic below adds ~1e-7 of |c| + 255 sum |m|. A triangle farther than that from the
    // plane at all three corners surely is not cut.
    double m[3], abs_m = 0;
    for (int a = 0; a < 3; ++a) {
      m[a] = plane.normal[a] * ((double(node.hi[a]) - double(node.lo[a])) / kLevels);
      abs_m += std::abs(m[a]);
    }
    const double c = nx * node.lo[0] + ny * node.lo[1] + nz * node.lo[2] - plane.offset;
    const float mx = float(m[0]), my = float(m[1]), mz = float(m[2]), cf = float(c);
    const float margin = float(0.5 * abs_m + 1e-6 * (std::abs(c) + kLevels * abs_m) + tol);
    const std::uint32_t first = node.index;
    // The candidates as bits, visited by their lowest set bit.
    std::uint64_t bits =
        leaf_test_(quantized_.data() + 9 * std::size_t{first}, node.count, mx, my, mz, cf, margin);
    while (bits != 0) {
      const std::uint32_t j = static_cast<std::uint32_t>(std::countr_zero(bits));
      bits &= bits - 1;
      *out++ = first + j;
      __builtin_prefetch(&mesh_.triangles[first + j]);
      stitcher.prefetch(first + j);
    }
  }
  const std::uint32_t* const candidates = candidates_.data();
  const std::size_t nc = static_cast<std::size_t>(out - candidates);

  // Pass 3: the candidates' vertices fetched together; pass 4: the exact test and the segment
  // of each candidate, its data now in cache.
  for (std::size_t i = 0; i < nc; ++i) {
    for (std::uint32_t v : mesh_.triangles[candidates[i]]) __builtin_prefetch(&mesh_.vertices[v]);
  }
  for (std::size_t i = 0; i < nc; ++i) stitcher.add_triangle(plane, candidates[i]);
}

}  // namespace lightpaint
