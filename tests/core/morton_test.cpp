#include "lightpaint/core/morton.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace lightpaint {
namespace {

TEST(RadixSort, sorts_keys_and_carries_values_stably) {
  std::mt19937_64 rng(7);
  std::vector<std::uint64_t> keys(10000);
  std::vector<std::uint32_t> values(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    keys[i] = rng() % 5000 * 0x0001000100010001ull;  // equal keys occur; every digit varies
    values[i] = static_cast<std::uint32_t>(i);
  }
  std::vector<std::pair<std::uint64_t, std::uint32_t>> expected;
  for (std::size_t i = 0; i < keys.size(); ++i) expected.emplace_back(keys[i], values[i]);
  std::stable_sort(expected.begin(), expected.end(),
                   [](auto& a, auto& b) { return a.first < b.first; });
  radix_sort_pairs(keys, values);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    ASSERT_EQ(keys[i], expected[i].first);
    ASSERT_EQ(values[i], expected[i].second);
  }
}

TEST(Morton, interleaves_bits_x_lowest) {
  AABB box;
  box.add(Vec3d(0, 0, 0));
  box.add(Vec3d(2097151, 2097151, 2097151));
  const MortonEncoder encode(box);
  EXPECT_EQ(encode(Vec3d(1, 0, 0)), 1u);
  EXPECT_EQ(encode(Vec3d(0, 1, 0)), 2u);
  EXPECT_EQ(encode(Vec3d(0, 0, 1)), 4u);
  EXPECT_EQ(encode(Vec3d(3, 0, 0)), 9u);
  EXPECT_EQ(encode(Vec3d(2097151, 2097151, 2097151)), (std::uint64_t{1} << 63) - 1);
}

}  // namespace
}  // namespace lightpaint
