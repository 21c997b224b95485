#include "lightpaint/core/morton.hpp"

#include <algorithm>
#include <array>
#include <cmath>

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
  const std::size_t n = keys.size();
  std::vector<std::uint64_t> keys_tmp(n);
  std::vector<std::uint32_t> values_tmp(n);
  std::vector<std::size_t> count(1 << 16);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = 16 * pass;
    std::fill(count.begin(), count.end(), 0);
    for (std::uint64_t k : keys) ++count[(k >> shift) & 0xffff];
    if (count[keys.empty() ? 0 : (keys[0] >> shift) & 0xffff] == n) continue;  // all equal digits
    std::size_t sum = 0;
    for (std::size_t& c : count) {
      const std::size_t here = c;
      c = sum;
      sum += here;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t dst = count[(keys[i] >> shift) & 0xffff]++;
      keys_tmp[dst] = keys[i];
      values_tmp[dst] = values[i];
    }
    keys.swap(keys_tmp);
    values.swap(values_tmp);
  }
}

}  // namespace lightpaint
