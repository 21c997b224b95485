#include "lightpaint/core/morton.hpp"

#include "core/huge_pages.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

namespace lightpaint {
namespace {

constexpr double kCells = 2097151.0;  // 2^21 - 1: 3 x 21 bits fit a 64-bit code

std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

MortonEncoder::MortonEncoder(const AABB& box) : origin_(box.min) {
  const double extent = box.empty() ? 0.0 : box.extent().maxCoeff();
  scale_ = extent > 0 ? kCells / extent : 0.0;
}

std::uint64_t MortonEncoder::operator()(const Vec3d& p) const {
  std::uint64_t code = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double q = std::clamp((p[axis] - origin_[axis]) * scale_, 0.0, kCells);
    code |= spread_bits(static_cast<std::uint64_t>(q)) << axis;
  }
  return code;
}

void radix_sort_pairs(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values) {
  // 11-bit digits: 2048 buckets keep the scatter's write positions in cache (16-bit digits'
  // 65536 buckets thrashed it); all six histograms come from one read of the keys, and a pass
  // whose digit is the same for every key (high bits of small meshes) is skipped.
  constexpr int kBits = 11, kPasses = 6, kBuckets = 1 << kBits;
  const std::size_t n = keys.size();
  if (n < 2) return;
  std::vector<std::array<std::uint32_t, kBuckets>> count(kPasses);
  for (auto& c : count) c.fill(0);
  for (std::uint64_t k : keys) {
    for (int pass = 0; pass < kPasses; ++pass)
      ++count[pass][(k >> (kBits * pass)) & (kBuckets - 1)];
  }
  // Scratch without zero-filling: every element is written before it is read.
  HugeArray<std::uint64_t> keys_tmp(n);
  HugeArray<std::uint32_t> values_tmp(n);
  std::uint64_t* src_k = keys.data();
  std::uint32_t* src_v = values.data();
  std::uint64_t* dst_k = keys_tmp.data;
  std::uint32_t* dst_v = values_tmp.data;
  for (int pass = 0; pass < kPasses; ++pass) {
    auto& c = count[pass];
    const int shift = kBits * pass;
    if (c[(src_k[0] >> shift) & (kBuckets - 1)] == n) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& x : c) {
      const std::uint32_t here = x;
      x = sum;
      sum += here;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t dst = c[(src_k[i] >> shift) & (kBuckets - 1)]++;
      dst_k[dst] = src_k[i];
      dst_v[dst] = src_v[i];
    }
    std::swap(src_k, dst_k);
    std::swap(src_v, dst_v);
  }
  if (src_k != keys.data()) {
    std::copy(src_k, src_k + n, keys.data());
    std::copy(src_v, src_v + n, values.data());
  }
}

}  // namespace lightpaint
