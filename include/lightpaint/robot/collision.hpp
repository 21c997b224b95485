#pragma once
// The whole-arm collision check of a sweep (docs/robot.md): the arm's links as capsules
// (arm_geometry.hpp), what the flange carries (the display, or the camera in kinetic mode) as
// boxes, and the scene: the floor the arm stands on, the camera and its tripod (or the fixed
// display), and the user's obstacles. At a joint state the checker gives the smallest distance
// between any two parts that could meet, and which two they are.
#include <limits>
#include <string>
#include <vector>

#include "lightpaint/core/display_spec.hpp"
#include "lightpaint/core/distance.hpp"
#include "lightpaint/robot/arm_geometry.hpp"

namespace lightpaint {

/// A named box: an obstacle in the base frame, or a part the flange carries (in the flange frame).
struct NamedBox {
  std::string name;
  Box box;
};

struct CollisionScene {
  double floor_z_m = 0;             ///< the table the arm stands on (the base frame's z = 0)
  std::vector<NamedBox> obstacles;  ///< fixed, in the base frame
  std::vector<NamedBox> tool;       ///< carried by the flange, in the flange (tool0) frame
};

/// The smallest distance found and its pair ("forearm", "floor").
struct Clearance {
  double distance_m = std::numeric_limits<double>::infinity();
  std::string a, b;
  /// The lowest point of the moving links (from the upper arm on) and of the tool.
  double lowest_z_m = std::numeric_limits<double>::infinity();
};

/// The display's body in its own frame (architecture.md: x right, y down, z into the screen):
/// the outer size of the display centred on the active area, from the screen (z = 0) back to
/// its thickness.
Box display_body(const DisplaySpec& display);
/// A camera with its lens in the camera frame (OpenCV: z forward): a body behind the optical
/// centre and the lens in front of it (docs/robot.md gives the sizes).
Box camera_body();
/// The tripod under a camera standing at T_base_camera: a column from the floor to the camera's
/// lowest point (nothing when the camera hangs below floor_z + 10 cm).
std::vector<NamedBox> camera_and_tripod(const Pose& T_base_camera, double floor_z_m);

class CollisionChecker {
 public:
  static constexpr std::size_t kMaxToolParts = 8;  ///< parts the flange may carry
  /// Pairs checked: every link from the upper arm on and every tool part against the floor (but
  /// for the upper arm's housing about the shoulder axis, whose height never changes); every link
  /// and tool part against every obstacle; links that are not neighbours in the chain against
  /// each other (but for housings a joint keeps at a fixed distance: collision.cpp); the tool
  /// against every link but wrist 3, which carries it.
  CollisionChecker(const URArm& arm, CollisionScene scene);
  /// The smallest clearance at joint state q, and its pair.
  Clearance clearance(const Joints& q) const;
  /// The pairs checked, by name ("wrist 1 / floor", ...), for reports and tests.
  std::vector<std::string> pairs() const;
  /// Whether capsule a of link i and capsule b of link j are skipped (kept at a fixed distance).
  bool skipped(int i, std::size_t a, int j, std::size_t b) const {
    return skip_[static_cast<std::size_t>(i * kArmLinks + j)][a * 4 + b];
  }
  /// Whether capsule a of link i is left out of the floor check (its height never changes).
  bool floor_fixed(int i, std::size_t a) const {
    return floor_skip_[static_cast<std::size_t>(i)][a];
  }
  const CollisionScene& scene() const { return scene_; }

 private:
  URArm arm_;
  CollisionScene scene_;
  std::vector<std::pair<int, int>> link_pairs_;  // link-link pairs checked
  /// Per link pair (i * 7 + j), the capsule pairs (a * 4 + b) a joint keeps at a fixed distance.
  std::array<std::array<bool, 16>, kArmLinks * kArmLinks> skip_{};
  /// Per link, the capsules whose height never changes (left out of the floor check).
  std::array<std::array<bool, 4>, kArmLinks> floor_skip_{};
};

}  // namespace lightpaint
