// The arm's bodies and the collision check: link frames against the DH kinematics, capsules
// against UR's collision meshes, the distance primitives on cases with known answers, and the
// checker on placements that force each kind of contact.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>

#include "lightpaint/core/distance.hpp"
#include "lightpaint/core/random.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/live/cell_export.hpp"
#include "lightpaint/robot/arm_geometry.hpp"
#include "lightpaint/robot/collision.hpp"

namespace lightpaint {
namespace {

constexpr double kPi = std::numbers::pi;

Joints random_joints(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-kPi, kPi);
  Joints q;
  for (double& x : q) x = u(rng);
  return q;
}

Box axis_box(const Vec3d& center, const Vec3d& half) {
  Box b;
  b.T_frame_box.translation() = center;
  b.half_extent = half;
  return b;
}

TEST(Distance, segments_with_known_answers) {
  // Skew lines 1 apart, crossing in projection.
  EXPECT_NEAR(segment_segment_distance({-1, 0, 0}, {1, 0, 0}, {0, -1, 1}, {0, 1, 1}), 1, 1e-12);
  // Parallel, overlapping: the gap between them.
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {2, 0, 0}, {1, 0.5, 0}, {3, 0.5, 0}), 0.5, 1e-12);
  // Collinear, apart: end to end.
  EXPECT_NEAR(segment_segment_distance({0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {4, 0, 0}), 2, 1e-12);
  // A point (degenerate segment) against a segment.
  EXPECT_NEAR(segment_segment_distance({0, 3, 0}, {0, 3, 0}, {-1, 0, 0}, {1, 0, 0}), 3, 1e-12);
}

TEST(Distance, boxes_segments_and_the_floor) {
  const Box b = axis_box({0, 0, 0}, {1, 2, 3});
  EXPECT_DOUBLE_EQ(point_box_distance({0.5, 0.5, 0.5}, b), 0);
  EXPECT_NEAR(point_box_distance({4, 0, 0}, b), 3, 1e-12);
  EXPECT_NEAR(point_box_distance({4, 6, 3}, b), 5, 1e-12);  // corner: (3, 4, 0)
  // A segment passing through the box, one passing beside an edge.
  EXPECT_DOUBLE_EQ(segment_box_distance({-5, 0, 0}, {5, 0, 0}, b), 0);
  EXPECT_NEAR(segment_box_distance({2, 3, -10}, {2, 3, 10}, b), std::sqrt(2.0), 1e-12);
  // A turned box: a cube of half-size 1 turned 45 degrees about z reaches sqrt(2) along x.
  Box t = axis_box({0, 0, 0}, {1, 1, 1});
  t.T_frame_box.linear() = Eigen::AngleAxisd(kPi / 4, Vec3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(point_box_distance({3, 0, 0}, t), 3 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(box_floor_clearance(t, -5), 4, 1e-12);
  // Box to box: face to face, edge to edge (crossed), overlapping.
  EXPECT_NEAR(box_box_distance(axis_box({0, 0, 0}, {1, 1, 1}), axis_box({3, 0.5, 0}, {1, 1, 1})), 1,
              1e-12);
  Box crossed = axis_box({0, 0, 3}, {1, 1, 1});
  crossed.T_frame_box.linear() = Eigen::AngleAxisd(kPi / 4, Vec3d::UnitZ()).toRotationMatrix();
  Box under = axis_box({0, 0, 0}, {1, 1, 1});
  EXPECT_NEAR(box_box_distance(under, crossed), 1, 1e-12);
  crossed.T_frame_box.linear() = Eigen::AngleAxisd(kPi / 4, Vec3d::UnitX()).toRotationMatrix();
  crossed.T_frame_box.translation() = Vec3d(0, 0, 3);
  // Now its lower edge (along x) is at 3 - sqrt(2): above the face at 1.
  EXPECT_NEAR(box_box_distance(under, crossed), 2 - std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(box_box_distance(under, axis_box({1.5, 0, 0}, {1, 1, 1})), 0);
  const Capsule c{{0, 0, 2}, {0, 0, 5}, 0.5};
  EXPECT_NEAR(capsule_floor_clearance(c, 0), 1.5, 1e-12);
  EXPECT_NEAR(capsule_box_distance(c, b), -0.5, 1e-12);  // its end cap dips into the box top
  EXPECT_NEAR(capsule_capsule_distance(c, Capsule{{3, 0, 0}, {3, 0, 9}, 1}), 1.5, 1e-12);
}

TEST(Distance, box_distance_matches_sampling) {
  // The exact distance against a dense sampling of both boxes' surfaces, on random pairs.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 30; ++trial) {
    Box a = axis_box({0, 0, 0}, {0.3 + 0.2 * std::abs(u(rng)), 0.2, 0.1});
    Box b = axis_box({2 * u(rng), 2 * u(rng), 2 * u(rng)}, {0.1, 0.4, 0.2});
    const Vec3d axis = random_vec3(u, rng).normalized();  // drawn before the angle, as GCC did
    b.T_frame_box.linear() = Eigen::AngleAxisd(kPi * u(rng), axis).toRotationMatrix();
    const double exact = box_box_distance(a, b);
    double sampled = 1e9;
    const int n = 12;
    auto surface = [&](const Box& x, int i, int j, int f) {
      const double s = -1 + 2.0 * i / n, t = -1 + 2.0 * j / n, w = (f & 1) ? 1 : -1;
      Vec3d l;
      if (f / 2 == 0) l = {w, s, t};
      if (f / 2 == 1) l = {s, w, t};
      if (f / 2 == 2) l = {s, t, w};
      return Vec3d(x.T_frame_box * Vec3d(l.cwiseProduct(x.half_extent)));
    };
    for (int f = 0; f < 6; ++f)
      for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
          sampled = std::min(sampled, point_box_distance(surface(a, i, j, f), b));
          sampled = std::min(sampled, point_box_distance(surface(b, i, j, f), a));
        }
    EXPECT_LE(exact, sampled + 1e-12) << trial;
    EXPECT_GE(exact, sampled - 0.1) << trial;  // the sampling's spacing bounds its error
  }
}

TEST(ArmGeometry, the_urdf_link_frames_end_where_the_dh_flange_is) {
  std::mt19937 rng(1);
  for (const URArm& arm : ur_arms()) {
    for (int i = 0; i < 200; ++i) {
      const Joints q = random_joints(rng);
      const Pose F = link_frames(arm, q)[kWrist3] * T_wrist3_flange();
      const Pose D = forward_kinematics(arm, q);
      EXPECT_LT((F.translation() - D.translation()).norm(), 1e-12) << arm.name;
      EXPECT_LT((F.linear() - D.linear()).norm(), 1e-12) << arm.name;
    }
  }
}

/// UR's collision mesh of every link of the arm, placed in the link's frame by ur_macro.xacro's
/// <collision> origins (what program --export draws, too).
std::array<Mesh, kArmLinks> placed_meshes(const URArm& arm) {
  return ur_link_meshes(arm, std::filesystem::path(LIGHTPAINT_TEST_DATA) / "ur");
}

TEST(ArmGeometry, the_capsules_hold_every_vertex_of_urs_collision_meshes) {
  const char* links[kArmLinks] = {"base",    "shoulder", "upper_arm", "forearm",
                                  "wrist_1", "wrist_2",  "wrist_3"};
  for (const URArm& arm : ur_arms()) {
    const std::array<Mesh, kArmLinks> meshes = placed_meshes(arm);
    const auto& caps = link_capsules(arm);
    double volume = 0, mesh_volume = 0, worst_slack = 0;
    for (int l = 0; l < kArmLinks; ++l) {
      const Mesh& mesh = meshes[static_cast<std::size_t>(l)];
      ASSERT_FALSE(mesh.positions.empty()) << arm.name << " " << links[l];
      const auto& c = caps[static_cast<std::size_t>(l)];
      ASSERT_FALSE(c.empty()) << arm.name << " " << links[l];
      for (const Triangle& t : mesh.triangles)  // divergence theorem: the meshes are closed
        mesh_volume +=
            mesh.positions[t[0]].dot(mesh.positions[t[1]].cross(mesh.positions[t[2]])) / 6;
      double farthest_inside = -1;  // how deep the closest-to-the-surface vertex is
      for (const Vec3d& x : mesh.positions) {
        double inside = -1e9;  // the largest margin by which a capsule holds x
        for (const Capsule& k : c)
          inside = std::max(inside, k.radius - segment_segment_distance(x, x, k.a, k.b));
        EXPECT_GE(inside, 0) << arm.name << " " << links[l] << " vertex " << x.transpose();
        farthest_inside = farthest_inside < 0 ? inside : std::min(farthest_inside, inside);
      }
      worst_slack = std::max(worst_slack, farthest_inside);
      for (const Capsule& k : c)
        volume += kPi * k.radius * k.radius * ((k.b - k.a).norm() + 4 * k.radius / 3);
    }
    // Tight: on every link some vertex lies within a millimetre of the capsules' surface, and
    // the capsules hold not much more than the arm itself.
    EXPECT_LT(worst_slack, 0.001) << arm.name;
    // (e-Series: 1.6-1.7 times the meshes' volume; the CB3 meshes' flat-sided housings 2.9-3.1.)
    EXPECT_LT(volume, (arm.e_series ? 1.8 : 3.2) * std::abs(mesh_volume)) << arm.name;
  }
}

TEST(Collision, the_skipped_capsules_keep_their_distance) {
  // The checker skips the capsule pairs a joint keeps at a fixed distance (collision.cpp): among
  // them the base and the upper arm's housing about the shoulder axis, and wrist 1's housing
  // about the wrist 2 axis with wrist 3. Over random joint states each skipped pair's distance
  // does not change; every pair it checks moves by more than a centimetre.
  std::mt19937 rng(3);
  for (const URArm& arm : ur_arms()) {
    const auto& caps = link_capsules(arm);
    const CollisionChecker checker(arm, {});
    EXPECT_TRUE(checker.skipped(kBase, 0, kUpperArm, 0)) << arm.name;
    EXPECT_TRUE(checker.skipped(kWrist1, 1, kWrist3, 0)) << arm.name;
    EXPECT_TRUE(checker.floor_fixed(kUpperArm, 0)) << arm.name;
    for (std::size_t a = 1; a < caps[kUpperArm].size(); ++a)
      EXPECT_FALSE(checker.floor_fixed(kUpperArm, a)) << arm.name;
    for (int i = kForearm; i < kArmLinks; ++i)
      for (std::size_t a = 0; a < caps[static_cast<std::size_t>(i)].size(); ++a)
        EXPECT_FALSE(checker.floor_fixed(i, a)) << arm.name;
    auto d = [&](const std::array<Pose, kArmLinks>& L, int i, std::size_t a, int j, std::size_t b) {
      return capsule_capsule_distance(
          transformed(L[static_cast<std::size_t>(i)], caps[static_cast<std::size_t>(i)][a]),
          transformed(L[static_cast<std::size_t>(j)], caps[static_cast<std::size_t>(j)][b]));
    };
    double lo[kArmLinks][kArmLinks][4][4], hi[kArmLinks][kArmLinks][4][4];
    for (int i = 0; i < kArmLinks; ++i)
      for (int j = 0; j < kArmLinks; ++j)
        for (int a = 0; a < 4; ++a)
          for (int b = 0; b < 4; ++b) lo[i][j][a][b] = 1e9, hi[i][j][a][b] = -1e9;
    for (int n = 0; n < 3000; ++n) {
      const auto L = link_frames(arm, random_joints(rng));
      for (int i = 0; i < kArmLinks; ++i)
        for (int j = i + 2; j < kArmLinks; ++j)
          for (std::size_t a = 0; a < caps[static_cast<std::size_t>(i)].size(); ++a)
            for (std::size_t b = 0; b < caps[static_cast<std::size_t>(j)].size(); ++b) {
              const double x = d(L, i, a, j, b);
              lo[i][j][a][b] = std::min(lo[i][j][a][b], x);
              hi[i][j][a][b] = std::max(hi[i][j][a][b], x);
            }
    }
    for (int i = 0; i < kArmLinks; ++i)
      for (int j = i + 2; j < kArmLinks; ++j)
        for (std::size_t a = 0; a < caps[static_cast<std::size_t>(i)].size(); ++a)
          for (std::size_t b = 0; b < caps[static_cast<std::size_t>(j)].size(); ++b) {
            const double range = hi[i][j][a][b] - lo[i][j][a][b];
            if (checker.skipped(i, a, j, b))
              EXPECT_LT(range, 1e-9) << arm.name << " " << link_name(i) << " / " << link_name(j);
            else
              EXPECT_GT(range, 0.01) << arm.name << " " << link_name(i) << " / " << link_name(j);
          }
  }
}

Joints degrees(std::array<double, 6> d) {
  Joints q;
  for (int i = 0; i < 6; ++i)
    q[static_cast<std::size_t>(i)] = d[static_cast<std::size_t>(i)] * kPi / 180;
  return q;
}

TEST(Collision, an_elbow_below_the_floor_is_caught) {
  // The shoulder turned 35 degrees below horizontal: the UR10e's elbow, 613 mm out, is 170 mm
  // below the base's plane while the flange may be well above it.
  const URArm& arm = ur_arm("ur10e");
  const Joints q = degrees({0, 35, -120, -90, 90, 0});
  ASSERT_LT(link_frames(arm, q)[kForearm].translation().z(), -0.1);
  const Clearance c = CollisionChecker(arm, {}).clearance(q);
  EXPECT_LT(c.distance_m, 0);
  EXPECT_EQ(c.b, "floor");
  EXPECT_TRUE(c.a == "upper arm" || c.a == "forearm") << c.a;
  EXPECT_LT(c.lowest_z_m, -0.1);
  // The same arm with the shoulder raised is clear of the floor (and of itself).
  const Clearance up = CollisionChecker(arm, {}).clearance(degrees({0, -60, 90, -120, -90, 0}));
  EXPECT_GT(up.distance_m, 0.02) << up.a << " / " << up.b;
}

TEST(Collision, a_folded_wrist_hits_the_arm_itself) {
  // The elbow folded right back brings the wrist onto the upper arm.
  const URArm& arm = ur_arm("ur10e");
  const Clearance c = CollisionChecker(arm, {}).clearance(degrees({0, -90, 175, 0, 90, 0}));
  EXPECT_LT(c.distance_m, 0);
  EXPECT_NE(c.b, "floor");
  EXPECT_TRUE(c.a.find("wrist") != std::string::npos || c.b.find("wrist") != std::string::npos ||
              c.a == "forearm" || c.b == "forearm")
      << c.a << " / " << c.b;
}

TEST(Collision, the_display_against_the_forearm) {
  // The posture lightpaint program found for the dragon with the iPad 60 mm off a UR10's flange
  // (screen out): the flange faces up under the display and the forearm comes down past the
  // display's edge. Without the display the arm is clear.
  const URArm& arm = ur_arm("ur10");
  const Joints q = degrees({11.66, -107.39, -128.68, -10.81, -91.27, 170.99});
  CollisionScene scene;
  EXPECT_GT(CollisionChecker(arm, scene).clearance(q).distance_m, 0.02);
  const Pose mount = pose_from_ur({0, 0, 0.06, kPi, 0, 0});
  scene.tool.push_back(
      {"display", transformed(mount, display_body(display_preset("ipad-pro-12.9")))});
  const Clearance c = CollisionChecker(arm, scene).clearance(q);
  EXPECT_LT(c.distance_m, 0);
  EXPECT_EQ(c.a, "display");
  EXPECT_EQ(c.b, "forearm");
}

TEST(Collision, the_camera_and_its_tripod_are_obstacles) {
  const URArm& arm = ur_arm("ur10e");
  const Joints q = degrees({0, -90, 0, -90, 0, 0});  // standing up: the flange 1.3 m high
  const Pose F = forward_kinematics(arm, q);
  ASSERT_GT(F.translation().z(), 1.0);
  // A camera 150 mm beyond the flange along its axis, looking back at it: the flange's wrist is
  // within reach of the lens.
  Pose T_base_camera = Pose::Identity();
  T_base_camera.translation() = F * Vec3d(0, 0, 0.15);
  T_base_camera.linear() = F.linear() * Eigen::AngleAxisd(kPi, Vec3d::UnitX()).toRotationMatrix();
  CollisionScene scene;
  scene.obstacles = camera_and_tripod(T_base_camera, 0);
  ASSERT_EQ(scene.obstacles.size(), 2u);  // the camera and, under it, its tripod
  EXPECT_EQ(scene.obstacles[1].name, "tripod");
  EXPECT_NEAR(box_floor_clearance(scene.obstacles[1].box, 0), 0, 1e-12);  // it stands on the floor
  const Clearance c = CollisionChecker(arm, scene).clearance(q);
  EXPECT_LT(c.distance_m, 0.02);
  EXPECT_TRUE(c.b == "camera" || c.b == "tripod") << c.a << " / " << c.b;
  // Moved 2 m away it no longer matters.
  T_base_camera.translation() += Vec3d(2, 0, 0);
  scene.obstacles = camera_and_tripod(T_base_camera, 0);
  const Clearance far = CollisionChecker(arm, scene).clearance(q);
  EXPECT_NE(far.b, "camera");
  EXPECT_NE(far.b, "tripod");
}

}  // namespace
}  // namespace lightpaint
