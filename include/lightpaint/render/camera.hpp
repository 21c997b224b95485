#pragma once
// The camera of the simulated photograph: an ideal pinhole (distortion, when a calibrated
// camera has it, is applied to the finished images by the program), placed in the model frame.
#include <string_view>
#include <vector>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/station.hpp"

namespace lightpaint {

struct PinholeCamera {
  int width = 1920, height = 1080;  ///< pixels
  double fx = 2667, fy = 2667;  ///< focal length, pixels (2667 at 1920: a 50 mm lens, 36 mm sensor)
  double cx = 959.5, cy = 539.5;  ///< principal point (OpenCV: pixel (0, 0)'s centre at 0, 0)
  /// The camera frame (OpenCV: x right, y down, z forward) in the model frame.
  Pose T_model_camera = Pose::Identity();

  Vec3d center() const { return T_model_camera.translation(); }
  /// Image position (OpenCV convention) and depth z of a model-frame point; z <= 0 behind.
  Vec3d project(const Vec3d& p_model) const;
};

/// A camera of the given size with a lens of `focal_mm` on a full-frame (36 mm wide) sensor.
PinholeCamera full_frame_camera(int width, int height, double focal_mm = 50);

enum class View { front, three_quarter, side, top };
/// "front", "three-quarter", "side" or "top"; throws InputError otherwise.
View parse_view(std::string_view name);
/// Comma-separated view names ("front,side"); empty text gives none. Throws as parse_view().
std::vector<View> parse_views(std::string_view names);
std::string_view to_string(View view);

/// Places `camera` (its intrinsics kept) for a named view of the model whose points are
/// `model_points` (the scaled model), swept by the lit `stations`. A display sends its light
/// out of its screen side, towards -z of its frame (docs/plan-format.md: z points into the
/// screen for a viewer), so every view looks along the sweep's mean direction of travel from
/// before its start: front looks straight along it; three-quarter turns 35° about the vertical
/// and looks 15° down; side turns 60° (at 90° the display's light would not reach the camera at
/// all); top looks 60° down. The camera stands upright: `up_model` is the world's up in the
/// model frame (the robot base's z: plans place the model without turning it). The distance is
/// the nearest that keeps every point inside 90% of the image (and outside the model's
/// bounding sphere).
void place_camera(PinholeCamera& camera, View view, const std::vector<Vec3d>& model_points,
                  const std::vector<Station>& stations, const Vec3d& up_model = Vec3d::UnitZ());

/// Where a camera looks from, relative to the model and its sweep: turned `yaw_rad` about the
/// vertical from the front view (positive: towards the screen's right as the front camera sees
/// it), tilted `pitch_rad` to look down (negative: up), at `distance_factor` times the nearest
/// distance that frames the model (place_camera's, >= 1 keeps the whole model in the image).
struct Viewpoint {
  double yaw_rad = 0, pitch_rad = 0, distance_factor = 1;
};
/// The named view's viewpoint (place_camera's angles, at the framing distance).
Viewpoint named_viewpoint(View view);
/// place_camera() for any viewpoint; returns the camera's distance from the model's centre, m.
double place_camera(PinholeCamera& camera, const Viewpoint& viewpoint,
                    const std::vector<Vec3d>& model_points, const std::vector<Station>& stations,
                    const Vec3d& up_model = Vec3d::UnitZ());

}  // namespace lightpaint
