#include "lightpaint/live/camera_plan.hpp"

#include <cmath>
#include <numbers>

#include "lightpaint/calibration/calibration_files.hpp"
#include "lightpaint/calibration/camera_formats.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/core/parse.hpp"

namespace lightpaint {

CameraRequest read_camera_flags(const CameraFlags& a) {
  if (!a.view.empty() + !a.pose.empty() + !a.handeye.empty() > 1)
    throw InputError("give the camera one way (--view, --camera-pose or --handeye), not both");
  CameraRequest r;
  if (!a.view.empty()) r.view = parse_view(a.view);
  if (!a.pose.empty()) r.T_base_camera = parse_pose_mm(a.pose, "--camera-pose");
  if (!a.handeye.empty()) {
    const HandEyeFile he = read_hand_eye_file(a.handeye);
    if (he.setup != Setup::display_on_robot)
      throw InputError("--handeye " + a.handeye +
                       ": a camera-on-robot calibration has no fixed camera to plan for");
    r.T_base_camera = he.T_base_fixed;
  }
  if (!a.lens.empty() && !a.image_size.empty())
    throw InputError("--image-size: the image size comes from " + a.lens +
                     " (its intrinsics are for that size); leave --image-size out");
  if (!a.lens.empty()) r.camera = read_camera_any(a.lens);
  if (!a.image_size.empty()) std::tie(r.width, r.height) = parse_image_size(a.image_size);
  return r;
}

std::optional<CameraRequest> camera_request(const CameraFlags& a, bool for_arm) {
  if (a.view.empty() && a.pose.empty() && a.handeye.empty()) {
    if (!a.lens.empty() || !a.image_size.empty())
      throw InputError(
          "--camera and --image-size are the lens of the camera the plan is for: "
          "give where it stands too (--view, --camera-pose or --handeye)");
    return std::nullopt;
  }
  CameraRequest r = read_camera_flags(a);
  if (for_arm && r.T_base_camera)
    throw InputError(
        "--robot turns the model to place it for the arm, away from a camera fixed "
        "in the room: with --robot name a view (--view), or place the model "
        "yourself (--position, --heading)");
  return r;
}

PinholeCamera pinhole_camera(const CameraModel& camera) {
  PinholeCamera c;
  c.width = camera.width;
  c.height = camera.height;
  c.fx = camera.K(0, 0);
  c.fy = camera.K(1, 1);
  c.cx = camera.K(0, 2);
  c.cy = camera.K(1, 2);
  return c;
}

PinholeCamera request_lens(const CameraRequest& r) {
  return r.camera ? pinhole_camera(*r.camera) : full_frame_camera(r.width, r.height, r.focal_mm);
}

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// The camera must stand outside the model and see it: its OBB centre in front of it and inside
// the image.
void check_camera_sees(const PinholeCamera& camera, const Plan& plan, const std::string& name) {
  const Vec3d centre = plan.obb.center;
  if ((camera.center() - centre).norm() <= plan.obb.half_extent.norm())
    throw InputError("the camera (" + name + ") stands inside the model's bounding sphere (" +
                     std::to_string(plan.obb.half_extent.norm() * 1000) +
                     " mm from its centre): move it farther away");
  const Vec3d uvz = camera.project(centre);
  if (!(uvz.z() > 0) || uvz.x() < 0 || uvz.y() < 0 || uvz.x() > camera.width ||
      uvz.y() > camera.height)
    throw InputError("the camera (" + name +
                     ") does not see the model: its centre is behind the camera or outside the "
                     "image; turn the camera towards the model or name a view (--view)");
}

}  // namespace

Plan plan_for_camera(const Mesh& model, PlanOptions o, const CameraRequest& r,
                     const PlanProgress& progress) {
  if (r.view.has_value() == r.T_base_camera.has_value())
    throw InputError("give the camera as a named view or as a pose, one of them");
  PinholeCamera camera = request_lens(r);
  auto stage = [&](const std::string& prefix) -> PlanProgress {
    if (!progress) return {};
    return [&progress, prefix](const std::string& s, double f) { progress(prefix + s, f); };
  };
  o.camera_model_m.reset();
  const Plan free = plan_sweep(model, o, stage("without the camera: "));
  const Mesh scaled = scaled_model(model, free.scale);
  std::string name = "camera-pose";
  if (r.view) {
    name = std::string(to_string(*r.view));
    place_camera(camera, *r.view, scaled.positions, free.stations,
                 free.T_base_model.linear().transpose() * Vec3d::UnitZ());
  } else {
    camera.T_model_camera = free.T_base_model.inverse() * *r.T_base_camera;
  }
  check_camera_sees(camera, free, name);
  o.heading_rad = free.heading_rad;  // the camera was placed for this heading: keep it
  o.camera_model_m = camera.center();
  Plan plan = plan_sweep(model, o, stage("for the camera: "));
  plan.gamma_camera_free = free.gamma;
  plan.seconds += free.seconds;  // both plans
  plan.skeleton_seconds += free.skeleton_seconds;
  PlanCamera pc;
  pc.view = name;
  pc.T_base_camera = plan.T_base_model * camera.T_model_camera;
  pc.width = camera.width;
  pc.height = camera.height;
  pc.fx = camera.fx;
  pc.fy = camera.fy;
  pc.cx = camera.cx;
  pc.cy = camera.cy;
  plan.camera = pc;
  if (plan.beyond_view_fraction > 0) {
    plan.notes.push_back(
        std::to_string(plan.beyond_view_fraction * 100) + "% of the content's outline is seen " +
        "beyond " + std::to_string(o.max_view_angle_rad / kDeg) + " degrees (up to " +
        std::to_string(plan.max_view_angle_deg) +
        "): it will be dim in the photo. Choose another view, a camera farther away, a straight "
        "path (--degree 1), a display with wider viewing angles (an OLED preset: ipad-pro-13), "
        "or raise --max-view-angle");
  }
  return plan;
}

void follow_model(Plan& plan, const Pose& T_base_model_before) {
  if (!plan.camera) return;
  plan.camera->T_base_camera =
      plan.T_base_model * T_base_model_before.inverse() * plan.camera->T_base_camera;
}

}  // namespace lightpaint
