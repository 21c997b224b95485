#include "lightpaint/render/triangle_tree.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "lightpaint/core/random.hpp"
#include "lightpaint/core/shapes.hpp"

namespace lightpaint {
namespace {

TEST(TriangleTree, the_closest_point_of_a_sphere_is_along_the_radius) {
  const double r = 0.05;
  const Mesh sphere = shapes::uv_sphere(r, 64, 128);
  const TriangleTree tree(sphere);
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Vec3d dir = random_vec3(N, rng).normalized();
    const double at = r * (0.5 + 0.01 * i);
    const auto c = tree.closest(at * dir);
    // The tessellation sits inside the sphere by at most r (1 - cos(pi / 64)) = 0.06 mm.
    EXPECT_NEAR(c.distance, std::abs(at - r), 7e-5);
    EXPECT_NEAR(c.point.norm(), r, 7e-5);
    EXPECT_LT(c.triangle, sphere.triangles.size());
  }
}

TEST(TriangleTree, the_closest_point_agrees_with_every_triangle_tried) {
  const Mesh torus = shapes::torus(0.04, 0.01, 48, 24);
  const TriangleTree tree(torus);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.06, 0.06);
  for (int i = 0; i < 50; ++i) {
    const Vec3d p = random_vec3(U, rng);
    // Brute force: the nearest of the triangle's sampled points bounds the distance above.
    double best = 1e9;
    for (const Triangle& t : torus.triangles)
      for (double a = 0; a <= 1; a += 0.125)
        for (double b = 0; a + b <= 1; b += 0.125) {
          const Vec3d q = torus.positions[t[0]] +
                          a * (torus.positions[t[1]] - torus.positions[t[0]]) +
                          b * (torus.positions[t[2]] - torus.positions[t[0]]);
          best = std::min(best, (q - p).norm());
        }
    const double d = tree.closest(p).distance;
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GT(d, best - 0.0015);  // the samples are at most ~1.3 mm apart
  }
}

TEST(TriangleTree, a_slab_query_returns_every_triangle_that_reaches_into_the_slab) {
  const Mesh sphere = shapes::uv_sphere(0.05, 32, 64);
  const TriangleTree tree(sphere);
  const Vec3d n = Vec3d(1, 2, 2).normalized();
  const double lo = 0.01, hi = 0.0105;
  std::set<std::uint32_t> got;
  tree.for_each_in_slab(n, lo, hi, [&](std::uint32_t t) { got.insert(t); });
  std::size_t expected = 0;
  for (std::uint32_t t = 0; t < sphere.triangles.size(); ++t) {
    double mn = 1e9, mx = -1e9;
    for (int k = 0; k < 3; ++k) {
      const double d = n.dot(sphere.positions[sphere.triangles[t][static_cast<std::size_t>(k)]]);
      mn = std::min(mn, d);
      mx = std::max(mx, d);
    }
    if (mx < lo || mn > hi) continue;
    ++expected;
    EXPECT_TRUE(got.count(t)) << "triangle " << t;
  }
  EXPECT_GT(expected, 10u);
  EXPECT_LT(got.size(), sphere.triangles.size() / 4);  // it does not return everything
}

}  // namespace
}  // namespace lightpaint
