#pragma once
// The stages of plan_sweep (planner.cpp), in the order the paper's pipeline runs them (§3.2):
// place the model, skeleton and backbone, candidate paths fitted to it, the optimiser (beyond the
// paper), the chosen path at the frame spacing, the display's twist about the path, the stations,
// the heading toward the robot and the figures. Each stage takes what it needs and returns what
// it makes; they are not the library's interface (planner.hpp is) but each has a test
// (tests/planning/plan_stages_test.cpp).
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lightpaint/core/curve_fit.hpp"
#include "lightpaint/planning/planner.hpp"
#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {
class Slicer;
}

namespace lightpaint::plan_stages {

using Vec2 = Eigen::Vector2d;

/// One evaluation of a curve as the display's path: its stations, their rotation-minimising
/// frames, cross-sections and where the display plane passes each vertex, and the checks.
struct Sweep {
  int degree = 0;
  PolynomialCurve curve;
  double before = 0, after = 0, run_up = 0, length = 0, lit_length = 0;
  double step = 0, fade_start = 0, fade_end = 0;
  double speed = 0;  ///< the display's speed along the lit part, m/s
  std::size_t lit_first = 0, lit_count = 0, empty_lit = 0;
  double turn_accel = 0;  ///< the display's largest angular acceleration at the lit speed, rad/s²
  std::vector<double> s;
  std::vector<Vec3d> origin, tangent, x_axis, y_axis, curvature;  ///< the RMF per station
  std::vector<std::vector<Vec2>> hulls;  ///< per station, its cross-section's hull (RMF coords)
  std::vector<Vec2> vertex_at;           ///< per vertex, RMF coords where the plane first passes
  std::vector<int> crossings;            ///< per vertex
  std::vector<double> vertex_t;          ///< per vertex, s / length where the plane first passes
  /// The same for the surface samples (SweepInputs::samples), full evaluations only.
  std::vector<Vec2> sample_at;
  std::vector<int> sample_crossings;
  std::vector<double> sample_t;
  bool valid = false;
  double min_radius = std::numeric_limits<double>::infinity();
  double half_extent = 0, margin = std::numeric_limits<double>::infinity();
  double area = 0;  ///< A_c: the smallest rectangle holding every cross-section
  /// With a camera (PlanOptions::camera_model_m): over the lit cross-sections' hull points, the
  /// mean of how far each is seen beyond the viewing-angle limit (radians), the fraction beyond
  /// it, and the largest viewing angle.
  double view_excess = 0, view_beyond = 0, view_max_angle = 0;
  /// Kinetic plans (PlanOptions::kinetic): how much of the display the cross-sections need at
  /// their best turn (> 1: they do not fit); 0 otherwise.
  double fit_fraction = 0;
  double kinetic_penalty = 0;  ///< added to a kinetic plan's length: 100 for a steep sweep
  std::string label;
};

/// What the search minimises: infinite for a sweep that folds; with a camera, a sweep that shows
/// content beyond the viewing-angle limit costs more than any display area (1000 m² plus its
/// excess), so the limit comes first and the area second; for a kinetic plan the length of a
/// sweep whose cross-sections fit the display (else 1000 + the fraction they need); otherwise A_c.
double path_cost(const Sweep& sw);

using Report = std::function<void(const std::string&, double)>;

/// What every evaluation of a curve shares: the placed model, its slicers and hull, the options.
struct SweepInputs {
  const PlanOptions* options = nullptr;
  const Mesh* mesh = nullptr;      ///< placed and scaled (metres)
  Slicer* model_slicer = nullptr;  ///< the model's
  Slicer* proxy_slicer = nullptr;  ///< the skeleton proxy's (quick evaluations)
  std::vector<Vec3d> hull_points;  ///< the model's convex hull's vertices
  /// Points spread over the surface by area (surface_samples): what coverage is measured on.
  std::vector<Vec3d> samples;
  Mat3d obb_axes = Mat3d::Identity();
  Report report;
  Contour* scratch = nullptr;  ///< reused between slices
};

/// Coverage is measured on this many points spread over the surface by area.
inline constexpr std::size_t kCoverageSamples = 20000;

/// Quick evaluations (candidates, the optimiser) space this many stations over the path.
inline constexpr int kCoarseStations = 80;

/// Throws InputError, saying what to change, for options no plan can be made with.
void check_plan_options(const PlanOptions& o);

/// The model scaled so its longest OBB extent is o.size_m, its up axis to the base's +z and its
/// OBB centre at o.model_position_m: sets plan.scale, plan.obb and plan.T_base_model, returns the
/// scaled model.
Mesh place_model(const Mesh& model, const PlanOptions& o, Plan& plan);

/// The skeleton proxy, the mean-curvature skeleton, its branch graph and backbone (into plan),
/// and the points the candidates fit: the backbone's, or the OBB's major axis when the backbone
/// is too short to follow.
std::vector<Vec3d> skeleton_and_backbone(const Mesh& mesh, const PlanOptions& o, Plan& plan,
                                         const Report& report);

/// The curve as the display's path. `coarse_stations` > 0 spaces that many stations over the path
/// (quick evaluations) and slices the proxy, without working out where the vertices are swept
/// unless `on_model`; 0 spaces them a frame apart and uses the model.
Sweep evaluate_curve(const SweepInputs& in, const PolynomialCurve& curve, int coarse_stations,
                     bool on_model = false);

/// The valid candidates by label and curve with their costs (path_cost: the area, without a
/// camera) on coarse stations, and the best one (valid before invalid, then the smallest cost).
struct Candidates {
  Sweep best;
  std::vector<std::pair<std::string, PolynomialCurve>> ranked;
  std::vector<double> cost;  ///< path_cost, parallel to ranked
  int tried = 0, folded = 0;
};

/// The paper's candidates: the backbone and the unpruned longest path, each fitted with every
/// degree up to o.degree, and the straight sweep along the OBB's major axis. With a camera, every
/// path runs away from it (the display's light side towards it), and straight sweeps turned from
/// the major axis towards the camera's line of sight join them.
Candidates candidate_paths(const SweepInputs& in, const Plan& plan,
                           const std::vector<Vec3d>& backbone_points);

/// Beyond the paper: a cubic through control points moved across the major axis to shrink the
/// display area (pattern search from the best candidates), then refined on the model itself. The
/// results join `c.ranked`; what was done goes to `notes`.
void optimise_path(const SweepInputs& in, const OBB& obb, Candidates& c,
                   std::vector<std::string>& notes);

/// The candidates in order of cost, evaluated at the frame spacing: the first that neither folds
/// nor needs more display than the straight sweep (`linear_area_m2`), else the best's curve.
Sweep choose_at_frame_spacing(const SweepInputs& in, const Candidates& c, double linear_area_m2,
                              std::vector<std::string>& notes);

/// The display's turn about the path: twist(t) = twist0 + rate (t - 1/2), t = s / length, and
/// where the content is centred on the display.
struct Twist {
  double twist0 = 0, rate = 0;
  Vec2 center = Vec2::Zero();
  double area = 0;  ///< the display area with this twist, m²
  double at(double t) const { return twist0 + rate * (t - 0.5); }
};

/// The constant twist that fits the cross-sections to the display best and, when it shrinks the
/// display area by more than 1%, a constant rate of turn.
Twist fit_twist(const Sweep& sw, const PlanOptions& o, std::vector<std::string>& notes);

/// The stations of the sweep, turned by the twist, the content centred on the display.
std::vector<Station> twisted_stations(const Sweep& sw, const Twist& twist);

/// Turns the model about the vertical so the display heads toward the robot's base along the lit
/// part (or by o.heading_rad): plan.heading_rad and plan.T_base_model.
void head_toward_robot(const PlanOptions& o, Plan& plan);

/// Coverage inside the physical display, the content's extent, the largest size that fits and γ.
void coverage_figures(const Sweep& sw, const Twist& twist, const PlanOptions& o, Plan& plan);

}  // namespace lightpaint::plan_stages
