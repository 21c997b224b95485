#include "lightpaint/robot/collision.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <random>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
constexpr double kPi = std::numbers::pi;

// Capsule pairs a joint keeps at a fixed distance at every joint state: a housing coaxial with
// a joint beside a body that is round about that joint's axis (the base and the upper arm's
// housing about the shoulder axis; wrist 1's housing about the wrist 2 axis and wrist 3; the
// forearm's housing about the wrist 1 axis and wrist 2's housing, which turns about it). They sit
// side by side closer than a clearance by construction, and no motion brings them nearer. They
// are found by sampling joint states (a distance that does not change by a micrometre over 64
// random states is fixed: a moving pair changes by centimetres), once per arm, and skipped; the
// rest of each link pair is checked. Test: Collision.the_skipped_capsules_keep_their_distance.
// The same holds for the floor: the base, the shoulder (turning about the vertical axis) and the
// upper arm's housing about the (horizontal) shoulder axis never change height.
struct FixedParts {
  std::vector<std::array<int, 4>> pairs;        // link, capsule, link, capsule
  std::vector<std::array<int, 2>> floor_fixed;  // link, capsule
};

const FixedParts& fixed_distance_pairs(const URArm& arm) {
  static std::mutex mutex;
  static std::map<std::string, FixedParts> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto it = cache.find(arm.name);
  if (it != cache.end()) return it->second;
  const auto& caps = link_capsules(arm);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  std::vector<std::array<Pose, kArmLinks>> frames;
  for (int n = 0; n < 64; ++n) {
    Joints q;
    for (double& x : q) x = u(rng);
    frames.push_back(link_frames(arm, q));
  }
  FixedParts fixed;
  for (int i = 0; i < kArmLinks; ++i)
    for (std::size_t a = 0; a < caps[static_cast<std::size_t>(i)].size(); ++a) {
      double lo = 1e9, hi = -1e9;
      for (const auto& L : frames) {
        const double z = capsule_floor_clearance(
            transformed(L[static_cast<std::size_t>(i)], caps[static_cast<std::size_t>(i)][a]), 0);
        lo = std::min(lo, z), hi = std::max(hi, z);
      }
      if (hi - lo < 1e-6) fixed.floor_fixed.push_back({i, static_cast<int>(a)});
    }
  for (int i = 0; i < kArmLinks; ++i)
    for (int j = i + 2; j < kArmLinks; ++j)
      for (std::size_t a = 0; a < caps[static_cast<std::size_t>(i)].size(); ++a)
        for (std::size_t b = 0; b < caps[static_cast<std::size_t>(j)].size(); ++b) {
          double lo = 1e9, hi = -1e9;
          for (const auto& L : frames) {
            const double d = capsule_capsule_distance(
                transformed(L[static_cast<std::size_t>(i)], caps[static_cast<std::size_t>(i)][a]),
                transformed(L[static_cast<std::size_t>(j)], caps[static_cast<std::size_t>(j)][b]));
            lo = std::min(lo, d), hi = std::max(hi, d);
          }
          if (hi - lo < 1e-6)
            fixed.pairs.push_back({i, static_cast<int>(a), j, static_cast<int>(b)});
        }
  return cache.emplace(arm.name, std::move(fixed)).first->second;
}

void keep(Clearance& best, double d, std::string_view a, std::string_view b) {
  if (d < best.distance_m) {
    best.distance_m = d;
    best.a = a;
    best.b = b;
  }
}
}  // namespace

Box display_body(const DisplaySpec& d) {
  Box b;
  b.half_extent = Vec3d(0.5 * d.outer_width_m(), 0.5 * d.outer_height_m(), 0.5 * d.thickness_m);
  b.T_frame_box.translation() = Vec3d(0, 0, 0.5 * d.thickness_m);
  return b;
}

Box camera_body() {
  // A full-frame body with a standard zoom (the paper's Canon 5D Mark II with a 24-105 mm lens:
  // body 152 x 114 x 75 mm, lens 84 mm across and 107 mm long), the optical centre taken at the
  // lens' middle: 160 x 160 mm across, from 140 mm behind the centre to 60 mm in front of it.
  Box b;
  b.half_extent = Vec3d(0.08, 0.08, 0.10);
  b.T_frame_box.translation() = Vec3d(0, 0, -0.04);
  return b;
}

std::vector<NamedBox> camera_and_tripod(const Pose& T_base_camera, double floor_z_m) {
  std::vector<NamedBox> out;
  const Box cam = transformed(T_base_camera, camera_body());
  out.push_back({"camera", cam});
  // The tripod: a 300 x 300 mm column under the camera, from the floor to the camera's lowest
  // point (its legs spread wider at the floor, where the arm does not reach).
  const double low = floor_z_m + box_floor_clearance(cam, floor_z_m);  // the camera's lowest z
  if (low > floor_z_m + 0.1) {
    Box t;
    t.half_extent = Vec3d(0.15, 0.15, 0.5 * (low - floor_z_m));
    const Vec3d c = cam.T_frame_box.translation();
    t.T_frame_box.translation() = Vec3d(c.x(), c.y(), 0.5 * (low + floor_z_m));
    out.push_back({"tripod", t});
  }
  return out;
}

CollisionChecker::CollisionChecker(const URArm& arm, CollisionScene scene)
    : arm_(arm), scene_(std::move(scene)) {
  link_capsules(arm_);  // throws for an arm without a collision model
  if (scene_.tool.size() > kMaxToolParts)
    throw InputError("the flange carries at most " + std::to_string(kMaxToolParts) +
                     " parts in the collision check");
  for (int i = 0; i < kArmLinks; ++i) {
    for (int j = i + 2; j < kArmLinks; ++j) link_pairs_.emplace_back(i, j);
  }
  const FixedParts& fixed = fixed_distance_pairs(arm_);
  for (const auto& [i, a, j, b] : fixed.pairs)
    skip_[static_cast<std::size_t>(i * kArmLinks + j)][static_cast<std::size_t>(a * 4 + b)] = true;
  for (const auto& [i, a] : fixed.floor_fixed)
    floor_skip_[static_cast<std::size_t>(i)][static_cast<std::size_t>(a)] = true;
}

std::vector<std::string> CollisionChecker::pairs() const {
  std::vector<std::string> out;
  auto add = [&](std::string_view a, std::string_view b) {
    out.push_back(std::string(a) + " / " + std::string(b));
  };
  for (int i = kUpperArm; i < kArmLinks; ++i) add(link_name(i), "floor");
  for (const NamedBox& t : scene_.tool) add(t.name, "floor");
  for (const NamedBox& o : scene_.obstacles) {
    for (int i = 0; i < kArmLinks; ++i) add(link_name(i), o.name);
    for (const NamedBox& t : scene_.tool) add(t.name, o.name);
  }
  for (const auto& [i, j] : link_pairs_) add(link_name(i), link_name(j));
  for (const NamedBox& t : scene_.tool) {
    for (int i = 0; i < kWrist3; ++i) add(t.name, link_name(i));
  }
  return out;
}

Clearance CollisionChecker::clearance(const Joints& q) const {
  const auto& caps = link_capsules(arm_);
  const std::array<Pose, kArmLinks> L = link_frames(arm_, q);
  // The capsules in the base frame (at most three per link).
  std::array<std::array<Capsule, 4>, kArmLinks> world;
  std::array<std::size_t, kArmLinks> count{};
  for (int i = 0; i < kArmLinks; ++i) {
    const auto& c = caps[static_cast<std::size_t>(i)];
    count[static_cast<std::size_t>(i)] = std::min<std::size_t>(c.size(), 4);
    for (std::size_t k = 0; k < count[static_cast<std::size_t>(i)]; ++k)
      world[static_cast<std::size_t>(i)][k] = transformed(L[static_cast<std::size_t>(i)], c[k]);
  }
  const Pose T_base_flange = L[kWrist3] * T_wrist3_flange();
  // No allocation per call: a sweep asks this at every servo step of every branch.
  std::array<Box, kMaxToolParts> tool;
  for (std::size_t t = 0; t < scene_.tool.size(); ++t)
    tool[t] = transformed(T_base_flange, scene_.tool[t].box);

  Clearance best;
  auto link_vs = [&](int i, auto&& distance) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < count[static_cast<std::size_t>(i)]; ++k)
      d = std::min(d, distance(world[static_cast<std::size_t>(i)][k]));
    return d;
  };
  // The parts whose height never changes (the base, the shoulder turning about the vertical, the
  // upper arm's housing about the shoulder axis) are left out: on the CB3 arms their capsules
  // reach below the base's top. Every link from the upper arm on can come down.
  for (int i = kUpperArm; i < kArmLinks; ++i) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < count[static_cast<std::size_t>(i)]; ++k) {
      if (floor_skip_[static_cast<std::size_t>(i)][k]) continue;
      d = std::min(
          d, capsule_floor_clearance(world[static_cast<std::size_t>(i)][k], scene_.floor_z_m));
    }
    keep(best, d, link_name(i), "floor");
    best.lowest_z_m = std::min(best.lowest_z_m, scene_.floor_z_m + d);
  }
  for (std::size_t t = 0; t < scene_.tool.size(); ++t) {
    const double d = box_floor_clearance(tool[t], scene_.floor_z_m);
    keep(best, d, scene_.tool[t].name, "floor");
    best.lowest_z_m = std::min(best.lowest_z_m, scene_.floor_z_m + d);
  }
  for (const NamedBox& o : scene_.obstacles) {
    for (int i = 0; i < kArmLinks; ++i) {
      keep(best, link_vs(i, [&](const Capsule& c) { return capsule_box_distance(c, o.box); }),
           link_name(i), o.name);
    }
    for (std::size_t t = 0; t < scene_.tool.size(); ++t)
      keep(best, box_box_distance(tool[t], o.box), scene_.tool[t].name, o.name);
  }
  for (const auto& [i, j] : link_pairs_) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < count[static_cast<std::size_t>(i)]; ++a)
      for (std::size_t b = 0; b < count[static_cast<std::size_t>(j)]; ++b)
        if (!skip_[static_cast<std::size_t>(i * kArmLinks + j)][a * 4 + b])
          d = std::min(d, capsule_capsule_distance(world[static_cast<std::size_t>(i)][a],
                                                   world[static_cast<std::size_t>(j)][b]));
    keep(best, d, link_name(i), link_name(j));
  }
  for (std::size_t t = 0; t < scene_.tool.size(); ++t) {
    for (int i = 0; i < kWrist3; ++i) {
      keep(best, link_vs(i, [&](const Capsule& c) { return capsule_box_distance(c, tool[t]); }),
           scene_.tool[t].name, link_name(i));
    }
  }
  return best;
}

}  // namespace lightpaint
