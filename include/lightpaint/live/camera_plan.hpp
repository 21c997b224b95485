#pragma once
// Planning for the photograph (issue 17): the user chooses the viewpoint first, and the sweep is
// planned so that the display faces that camera wherever it shows content. A named view is
// placed as `preview` places it (render/camera.hpp), on the sweep planned without the camera;
// a pose is in the robot's base frame (as preview's --camera-pose, or a calibrated
// T_base_camera). What `lightpaint plan --view / --camera-pose` runs.
#include <functional>
#include <optional>
#include <string>

#include "lightpaint/calibration/camera_model.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/render/camera.hpp"

namespace lightpaint {

struct CameraRequest {
  std::optional<View> view;           ///< a named view of the model, or
  std::optional<Pose> T_base_camera;  ///< where the camera stands (z forward)
  /// The lens: calibrated intrinsics, or a full-frame camera of width x height and focal_mm.
  std::optional<CameraModel> camera;
  int width = 1920, height = 1080;
  double focal_mm = 50;
};

/// The camera as `lightpaint plan` is told of it, each empty when not given: where it stands (a
/// named view, a pose "x,y,z,rx,ry,rz" in mm and rad, or handeye.json's fixed camera) and its
/// lens (camera.json, or a full-frame camera's image size "WxH").
struct CameraFlags {
  std::string view, pose, handeye, lens, image_size;
};

/// The camera of `flags`, its place and lens as far as given (the preview's: without a place,
/// the plan's camera or a named view). Throws InputError for more than one place ("give the
/// camera one way, not both"), a lens given twice (camera.json and a size), a bad value or file,
/// and a camera-on-robot calibration (it has no fixed camera).
CameraRequest read_camera_flags(const CameraFlags& flags);

/// The request of `flags`, or nothing when no place is given. Throws InputError for more than
/// one place, a lens without a place, a bad value or file, a camera-on-robot calibration (it has
/// no fixed camera), and a fixed pose for a plan that is then placed for an arm (the placement
/// turns the model away from it: `for_arm`).
std::optional<CameraRequest> camera_request(const CameraFlags& flags, bool for_arm = false);

/// The pinhole (no distortion) of a calibrated camera's intrinsics.
PinholeCamera pinhole_camera(const CameraModel& camera);

/// The pinhole (no distortion) of `request`'s lens. Throws InputError for a size or focal length
/// out of range.
PinholeCamera request_lens(const CameraRequest& request);

/// Plans `model`'s sweep for the camera of `request` (PlanOptions::camera_model_m): first without
/// it (the model's heading, gamma_camera_free and, for a named view, where the camera stands),
/// then for it with that heading kept. The plan records the camera (Plan::camera) and how the
/// content is seen; a note says what to change when some is seen beyond the limit. Throws
/// InputError for a request with neither or both of a view and a pose, a camera inside the
/// model's bounding sphere or one that does not see the model, and for what plan_sweep throws.
Plan plan_for_camera(const Mesh& model, PlanOptions options, const CameraRequest& request,
                     const PlanProgress& progress = {});

/// After the model was moved (plan --robot's placement turns it): the camera of a named view
/// moves with the model (it was placed relative to it). `T_base_model_before` is where it was.
void follow_model(Plan& plan, const Pose& T_base_model_before);

}  // namespace lightpaint
