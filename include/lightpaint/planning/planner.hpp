#pragma once
// Automatic path planning (the paper's §3.2): from a model to the display poses of a smooth,
// covering, checked sweep, with the paper's efficiency figure gamma (§3.2.5, Table 1).
#include <Eigen/Geometry>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lightpaint/core/curve_fit.hpp"
#include "lightpaint/core/display_spec.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/obb.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/station.hpp"
#include "lightpaint/planning/backbone.hpp"
#include "lightpaint/planning/skeleton.hpp"

namespace lightpaint {

struct PlanOptions {
  DisplaySpec display = display_preset("ipad-pro-12.9");
  double size_m = 0.2;      ///< the model is scaled so its longest OBB extent is this
  double fps = 60;          ///< display frames per second
  double speed_m_s = 0.01;  ///< display speed along the lit part; see exposure_s
  double exposure_s = 0;    ///< when > 0: the speed that makes the lit part last this long
  CovarianceKind covariance = CovarianceKind::surface;
  int degree = 3;              ///< of the backbone's polynomial fit: 3 follows a bend, no wiggles
  double clearance_m = 0.002;  ///< the extended path's end planes clear the model by this much
  /// Where the path bends, consecutive display planes cross on a line at the radius of
  /// curvature; that line must stay this far beyond the lit content (else the light folds).
  double fold_safety_m = 0.002;
  double run_up_m = 0.02;  ///< straight, unlit, before and after the lit part (robot speed-up)
  /// At each end of the fitted curve its curvature fades to zero, then the path goes straight:
  /// over at least this length, and as long as it takes for the display's turn to change no
  /// faster than `max_turn_accel_rad_s2` at the lit speed (the robot's wrists follow the
  /// display's turn: docs/planning.md). A path whose own turn changes faster is not a candidate.
  double fade_m = 0.001;
  double max_turn_accel_rad_s2 = 1.0;
  bool optimize_twist = true;  ///< turn the display about the path so cross-sections fit best
  /// Let that turn vary at a constant rate along the path when it shrinks the display area.
  bool twist_rate = true;
  /// Refine the chosen path (beyond the paper): move a cubic's control points across the major
  /// axis to reduce the display area, within this many evaluations.
  bool optimize_path = true;
  int optimize_evaluations = 250;   ///< per start (four starts)
  int optimize_control_points = 4;  ///< the optimised curve interpolates this many (a cubic: 4)
  /// Then refined on the model itself (not the skeleton's proxy), on this many stations, within
  /// this many evaluations (0: not refined). The search ends earlier when its step is down to
  /// 0.1 % of the size; 300 lets it get there on the bundled models (80 stopped it short: the
  /// elephant's gamma 0.847 against 0.822, docs/planning.md). Models over 10,000 triangles get
  /// a budget shrunk in proportion (not under 80): each evaluation slices the whole model.
  int refine_stations = 80;
  int refine_evaluations = 300;
  Eigen::Vector3d model_position_m{0.6, 0.0, 0.3};  ///< where the model's OBB centre goes in base
  /// The model's axis that points up in the robot's base frame (base +z): the model is turned
  /// by the smallest rotation that takes it there. Many files are y-up (the bundled dragon).
  Eigen::Vector3d model_up{0.0, 0.0, 1.0};
  /// The model's turn about the base's vertical axis (after `model_up`), radians; NaN (the
  /// default): turned so that the display, on its way through the lit part, heads toward the
  /// robot's base (the flange leads the display, so the arm then draws back along the sweep
  /// instead of reaching around the display: docs/planning.md).
  double heading_rad = std::numeric_limits<double>::quiet_NaN();
  /// The camera the photo is taken from, when known (issue 17): its centre in the model frame
  /// (the scaled model's, before `heading_rad`, which turns the model and its camera together).
  /// The path is then chosen so that the angle between the display's light and the direction to
  /// the camera stays within max_view_angle_rad wherever the display shows content, at the least
  /// cost in display area; each path runs away from the camera (the screen faces it).
  std::optional<Vec3d> camera_model_m;
  double max_view_angle_rad = 1.0471975511965976;  ///< 60 degrees
  /// Kinetic photography (plan --kinetic; lightpaint kinetic takes the plan): only straight
  /// sweeps, along each of the OBB's axes, and the shortest whose cross-sections fit the display
  /// wins, a level one (within 45 degrees of horizontal) before a steep one: the camera looks
  /// along the sweep, and along a steep one it would look down on the model. No curve, no path
  /// optimisation, no twist rate. The moving camera's path is the
  /// display's path seen from the display (live/kinetic.hpp): every radian the display turns
  /// swings the camera by its distance, and on a large display (a TV) the short way through the
  /// model fits.
  bool kinetic = false;
  ProxyOptions proxy;
  SkeletonOptions skeleton;
  BackboneOptions backbone;
};

/// The camera a plan was made for (recorded in plan.json; preview and the live display use it):
/// the named view it was placed by, or "camera-pose", its pose and its lens.
struct PlanCamera {
  std::string view = "camera-pose";
  Pose T_base_camera = Pose::Identity();
  int width = 1920, height = 1080;
  double fx = 2667, fy = 2667, cx = 959.5, cy = 539.5;
};

/// A plan: where the model is, where the display goes, and how good that is.
struct Plan {
  // Placement. The model frame is the model file's coordinates times `scale` (metres).
  double scale = 1;
  Pose T_base_model = Pose::Identity();
  double heading_rad = 0;  ///< the model's turn about the base's vertical (PlanOptions)
  DisplaySpec display;
  double fps = 60, speed_m_s = 0;
  CovarianceKind covariance = CovarianceKind::surface;
  OBB obb;  ///< of the scaled model

  // The pipeline's products (Figures 3 and 4), in the model frame.
  Proxy proxy;  ///< mesh not kept (cleared), only what was done
  Skeleton skeleton;
  BranchGraph branches;
  Backbone backbone;
  PolynomialCurve curve;
  int degree_used = 0;
  double extend_start_m = 0, extend_end_m = 0, run_up_m = 0;
  double path_length_m = 0, lit_length_m = 0;
  double twist_rad = 0;       ///< the display's turn about the path from the RMF, mid-path
  double twist_rate_rad = 0;  ///< how much that turn changes from the path's start to its end
  std::vector<Station> stations;

  // Checks.
  /// Fraction of the model's surface (by area: kCoverageSamples points spread over it) swept
  /// inside the display rectangle.
  double coverage = 0;
  double vertex_coverage = 0;  ///< the same counted on the model's vertices
  double multiply_swept = 0;   ///< fraction of the surface the display plane passes more than once
  bool sweep_valid = false;    ///< consecutive planes never cross inside the lit part
  double min_radius_m = 0;     ///< smallest radius of curvature along the lit part
  double lit_half_extent_m = 0;  ///< largest reach of the lit content from the path, same place
  double fold_margin_m = 0;  ///< smallest distance by which the planes' crossings clear the light
  double station_spacing_m = 0;        ///< between consecutive stations (speed / fps)
  std::size_t lit_stations = 0;        ///< display frames of the exposure (exposure x fps)
  std::size_t empty_lit_stations = 0;  ///< of them, those whose plane misses the model
  double max_turn_accel_rad_s2 = 0;    ///< the display's largest angular acceleration at speed
  double transition_start_m = 0, transition_end_m = 0;  ///< the curvature fades' lengths
  bool fits_display = false;
  double needed_display_fraction =
      0;                      ///< largest of content width / display width, height / height
  double largest_size_m = 0;  ///< the model size that would just fit the display
  Eigen::Vector2d content_extent_m = Eigen::Vector2d::Zero();  ///< in display x, y (with twist)

  // Evaluation (§3.2.5).
  double display_area_curved_m2 = 0;  ///< A_c: smallest rectangle over the curved sweep
  double display_area_linear_m2 = 0;  ///< A_OBB: the same for a straight sweep along the OBB axis
  double obb_face_area_m2 = 0;        ///< the OBB's face area (the paper's A_OBB)
  double gamma = 0;                   ///< A_c / A_OBB

  // The camera (PlanOptions::camera_model_m), when the plan was made for one.
  std::optional<PlanCamera> camera;
  double view_angle_limit_deg = 0;  ///< PlanOptions::max_view_angle_rad
  /// Over the lit cross-sections' outlines (their hulls, at every lit station): the largest angle
  /// between the display's light and the direction to the camera, and the fraction of the
  /// outlines' points seen beyond the limit.
  double max_view_angle_deg = 0, beyond_view_fraction = 0;
  /// γ of the same model planned without the camera (NaN when not planned).
  double gamma_camera_free = std::numeric_limits<double>::quiet_NaN();
  /// The photo as predicted (live/photo.hpp's predict_for_plan; NaN until then): the display's
  /// black glow over the model's light, and the silhouette's IoU, in contour mode.
  double predicted_haze = std::numeric_limits<double>::quiet_NaN();
  double predicted_silhouette_iou = std::numeric_limits<double>::quiet_NaN();

  std::vector<std::string> notes;  ///< what was done on the way (proxy, smoothing), for the user
  double seconds = 0;
  double skeleton_seconds = 0;
};

/// (stage, fraction of the stage done).
using PlanProgress = std::function<void(const std::string&, double)>;

/// Plans the sweep of `model` (any units: it is scaled to options.size_m). Throws InputError for
/// a model no path can be planned for, and for options out of range, with what to change.
Plan plan_sweep(const Mesh& model, const PlanOptions& options = {},
                const PlanProgress& progress = {});

/// The scaled model in the model frame (file coordinates times plan.scale).
Mesh scaled_model(const Mesh& model, double scale);

}  // namespace lightpaint
