#include "lightpaint/calibration/hand_eye.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "hand_eye_solvers.hpp"
#include "lightpaint/calibration/camera_calibration.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
constexpr double kDeg = M_PI / 180.0;

const std::pair<HandEyeMethod, std::string_view> kMethods[] = {
    {HandEyeMethod::bundle, "bundle"},
    {HandEyeMethod::paper, "paper"},
    {HandEyeMethod::tsai, "tsai"},
    {HandEyeMethod::park, "park"},
    {HandEyeMethod::horaud, "horaud"},
    {HandEyeMethod::andreff, "andreff"},
    {HandEyeMethod::daniilidis, "daniilidis"},
    {HandEyeMethod::shah, "shah"},
    {HandEyeMethod::li, "li"}};
}  // namespace

std::string_view to_string(Setup setup) {
  return setup == Setup::display_on_robot ? "display-on-robot" : "camera-on-robot";
}

std::string_view to_string(HandEyeMethod method) {
  for (const auto& [m, name] : kMethods)
    if (m == method) return name;
  return "?";
}

Setup parse_setup(std::string_view name) {
  if (name == "display-on-robot") return Setup::display_on_robot;
  if (name == "camera-on-robot") return Setup::camera_on_robot;
  throw InputError("unknown setup \"" + std::string(name) +
                   "\": use display-on-robot (light painting) or camera-on-robot (kinetic "
                   "photography)");
}

HandEyeMethod parse_hand_eye_method(std::string_view name) {
  std::string names;
  for (const auto& [m, n] : kMethods) {
    if (n == name) return m;
    names += (names.empty() ? "" : ", ") + std::string(n);
  }
  throw InputError("unknown hand-eye method \"" + std::string(name) + "\": use one of " + names);
}

std::vector<HandEyeMethod> all_hand_eye_methods() {
  std::vector<HandEyeMethod> all;
  for (const auto& [m, n] : kMethods) all.push_back(m);
  return all;
}

std::pair<std::string, std::string> transform_names(Setup setup) {
  if (setup == Setup::display_on_robot) return {"T_ee_display", "T_base_camera"};
  return {"T_ee_camera", "T_base_display"};
}

namespace detail {

namespace {
// Fresh matrices each call: eigen2cv writes into an existing buffer of the right size, which a
// cv::Mat already pushed into a vector would share.
void to_cv(const Pose& T, cv::Mat& R, cv::Mat& t) {
  const Eigen::Matrix3d Rm = T.linear();
  const Eigen::Vector3d tv = T.translation();
  R = cv::Mat();
  t = cv::Mat();
  cv::eigen2cv(Rm, R);
  cv::eigen2cv(tv, t);
}

Pose from_cv(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d Rm;
  Eigen::Vector3d tv;
  cv::cv2eigen(R, Rm);
  cv::cv2eigen(t, tv);
  Pose T = Pose::Identity();
  T.linear() = Rm.allFinite() ? nearest_rotation(Rm) : Rm;
  T.translation() = tv;
  return T;
}
}  // namespace

Pose mean_y(const Chain& chain, const Pose& X) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Vec3d t = Vec3d::Zero();
  for (std::size_t i = 0; i < chain.A.size(); ++i) {
    const Pose Yi = chain.A[i] * X * chain.C[i];
    sum += Yi.linear();
    t += Yi.translation();
  }
  Pose Y = Pose::Identity();
  Y.linear() = sum.allFinite() ? nearest_rotation(sum) : sum;
  Y.translation() = t / static_cast<double>(chain.A.size());
  return Y;
}

XY opencv_hand_eye(const Chain& chain, HandEyeMethod method) {
  // calibrateHandEye solves T_base_gripper_i * X * T_cam_target_i = const for X = T_gripper_cam:
  // our A_i and C_i as they are.
  std::vector<cv::Mat> Ra, ta, Rc, tc;
  for (std::size_t i = 0; i < chain.A.size(); ++i) {
    cv::Mat R, t;
    to_cv(chain.A[i], R, t);
    Ra.push_back(R);
    ta.push_back(t);
    to_cv(chain.C[i], R, t);
    Rc.push_back(R);
    tc.push_back(t);
  }
  cv::HandEyeCalibrationMethod m = cv::CALIB_HAND_EYE_TSAI;
  switch (method) {
    case HandEyeMethod::tsai:
      m = cv::CALIB_HAND_EYE_TSAI;
      break;
    case HandEyeMethod::park:
      m = cv::CALIB_HAND_EYE_PARK;
      break;
    case HandEyeMethod::horaud:
      m = cv::CALIB_HAND_EYE_HORAUD;
      break;
    case HandEyeMethod::andreff:
      m = cv::CALIB_HAND_EYE_ANDREFF;
      break;
    case HandEyeMethod::daniilidis:
      m = cv::CALIB_HAND_EYE_DANIILIDIS;
      break;
    default:
      throw Error("opencv_hand_eye: not a calibrateHandEye method");
  }
  cv::Mat R, t;
  cv::calibrateHandEye(Ra, ta, Rc, tc, R, t, m);
  XY out;
  out.X = from_cv(R, t);
  out.Y = mean_y(chain, out.X);
  return out;
}

XY opencv_robot_world(const Chain& chain, HandEyeMethod method) {
  // calibrateRobotWorldHandEye solves T_cam_world_i * T_world_base = T_cam_gripper *
  // T_gripper_base_i. From A_i X C_i = Y: C_i * Y^-1 = X^-1 * A_i^-1, so world2cam = C_i,
  // base2gripper = A_i^-1, and it returns base2world = Y^-1 and gripper2cam = X^-1.
  std::vector<cv::Mat> Rw, tw, Rb, tb;
  for (std::size_t i = 0; i < chain.A.size(); ++i) {
    cv::Mat R, t;
    to_cv(chain.C[i], R, t);
    Rw.push_back(R);
    tw.push_back(t);
    to_cv(chain.A[i].inverse(), R, t);
    Rb.push_back(R);
    tb.push_back(t);
  }
  const auto m = method == HandEyeMethod::shah ? cv::CALIB_ROBOT_WORLD_HAND_EYE_SHAH
                                               : cv::CALIB_ROBOT_WORLD_HAND_EYE_LI;
  cv::Mat R_bw, t_bw, R_gc, t_gc;
  cv::calibrateRobotWorldHandEye(Rw, tw, Rb, tb, R_bw, t_bw, R_gc, t_gc, m);
  return {from_cv(R_gc, t_gc).inverse(), from_cv(R_bw, t_bw).inverse()};
}

XY linear_closed_form(const Chain& chain) {
  const std::size_t n = chain.A.size();
  // R_Ai R_X R_Ci = R_Y  <=>  (R_Ci^T kron R_Ai) vec(R_X) - vec(R_Y) = 0 (column-major vec).
  Eigen::MatrixXd M(9 * n, 18);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d Ra = chain.A[i].linear(), Rc = chain.C[i].linear();
    Eigen::Matrix<double, 9, 9> kron;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) kron.block<3, 3>(3 * a, 3 * b) = Rc(b, a) * Ra;
    M.block<9, 9>(static_cast<Eigen::Index>(9 * i), 0) = kron;
    M.block<9, 9>(static_cast<Eigen::Index>(9 * i), 9) = -Eigen::Matrix<double, 9, 9>::Identity();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(17);
  Eigen::Matrix3d Rx = Eigen::Map<const Eigen::Matrix3d>(v.data());
  Eigen::Matrix3d Ry = Eigen::Map<const Eigen::Matrix3d>(v.data() + 9);
  if (Rx.determinant() < 0) {
    Rx = -Rx;
    Ry = -Ry;
  }
  XY out;
  out.X.linear() = nearest_rotation(Rx);
  out.Y.linear() = nearest_rotation(Ry);
  // R_Ai t_X - t_Y = -t_Ai - R_Ai R_X t_Ci.
  Eigen::MatrixXd L(3 * n, 6);
  Eigen::VectorXd rhs(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<Eigen::Index>(3 * i);
    L.block<3, 3>(r, 0) = chain.A[i].linear();
    L.block<3, 3>(r, 3) = -Eigen::Matrix3d::Identity();
    rhs.segment<3>(r) =
        -chain.A[i].translation() - chain.A[i].linear() * out.X.linear() * chain.C[i].translation();
  }
  const Eigen::VectorXd t = L.colPivHouseholderQr().solve(rhs);
  out.X.translation() = t.head<3>();
  out.Y.translation() = t.tail<3>();
  return out;
}

}  // namespace detail

namespace {

using detail::Chain;
using detail::XY;

struct Motion {
  double angle_a, angle_b;  // rotation angles of the two sides of AX = XB
  Vec3d axis_a;
  double pitch_a, pitch_b;  // translation along the screw axis: invariant under conjugation
};

// The motions between consecutive samples (and from the first to each): A_ij X = X B_ij with
// A_ij = A_j^-1 A_i and B_ij = C_j C_i^-1.
std::vector<Motion> motions(const Chain& chain) {
  std::vector<Motion> out;
  const std::size_t n = chain.A.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Pose Aij = chain.A[j].inverse() * chain.A[i];
      const Pose Bij = chain.C[j] * chain.C[i].inverse();
      const Vec3d ra = vector_from_rotation(Aij.linear()), rb = vector_from_rotation(Bij.linear());
      Motion m;
      m.angle_a = ra.norm();
      m.angle_b = rb.norm();
      m.axis_a = m.angle_a > 0 ? Vec3d(ra / m.angle_a) : Vec3d::UnitZ();
      const Vec3d axis_b = m.angle_b > 0 ? Vec3d(rb / m.angle_b) : Vec3d::UnitZ();
      m.pitch_a = Aij.translation().dot(m.axis_a);
      m.pitch_b = Bij.translation().dot(axis_b);
      out.push_back(m);
    }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Refuses what no method can solve, and what is solvable only with the wrong units.
int check_motions(const Chain& chain, const HandEyeOptions& o, std::vector<std::string>& warnings) {
  const std::size_t n = chain.A.size();
  if (n < 3)
    throw InputError("hand-eye calibration needs at least 3 usable robot poses (2 motions); got " +
                     std::to_string(n) + ". Record more poses with the board in view");
  const auto ms = motions(chain);
  std::vector<Vec3d> axes;
  std::vector<double> angle_diff, pitch_ratio;
  int informative = 0;
  for (const Motion& m : ms) {
    if (m.angle_a < o.min_motion_deg * kDeg) continue;
    ++informative;
    axes.push_back(m.axis_a);
    angle_diff.push_back(std::abs(m.angle_a - m.angle_b));
    if (std::abs(m.pitch_a) > 0.01 && std::abs(m.pitch_b) > 1e-6)
      pitch_ratio.push_back(std::abs(m.pitch_a / m.pitch_b));
  }
  if (informative == 0)
    throw InputError(
        "the robot poses differ by translations only (no motion turns the tool by more than " +
        std::to_string(o.min_motion_deg) +
        " degrees): the rotation of the mount cannot be found. Turn the tool between poses, "
        "about at least two different axes (10 to 40 degrees)");
  double spread = 0;
  for (std::size_t a = 0; a < axes.size(); ++a)
    for (std::size_t b = a + 1; b < axes.size(); ++b)
      spread = std::max(spread, std::asin(std::min(1.0, axes[a].cross(axes[b]).norm())));
  if (spread < o.min_axis_spread_deg * kDeg)
    throw InputError(
        "every motion between the robot poses turns about the same axis (spread " +
        std::to_string(spread / kDeg) +
        " degrees): the mount's position along that axis cannot be found. Add poses turned "
        "about a second axis, at least " +
        std::to_string(o.min_axis_spread_deg) + " degrees apart");
  // A motion turns by the same angle seen from the robot and from the camera.
  const double angle_gap = median(angle_diff);
  if (angle_gap > 2 * kDeg)
    throw InputError("the robot's and the camera's motions turn by different angles (median gap " +
                     std::to_string(angle_gap / kDeg) +
                     " degrees): robot_pose rotations must be UR's rotation vector in radians, "
                     "and each sample's robot pose must match its image");
  // ... and moves by the same distance along its screw axis.
  if (pitch_ratio.size() >= 2) {
    const double ratio = median(pitch_ratio);
    if (ratio > 3 || ratio < 1.0 / 3)
      throw InputError("the robot's motions are " + std::to_string(ratio) +
                       " times the size the camera saw: inconsistent units. robot_pose must be "
                       "in metres and the board's square_mm in millimetres");
    // A few per cent: the square size of another board (25 mm printed, 21.84 mm on the iPad).
    if (pitch_ratio.size() >= 20 && std::abs(ratio - 1) > 0.04)
      warnings.push_back("the robot's motions are " + std::to_string(ratio) +
                         " times the size the camera saw: check board.square_mm (calibrate "
                         "pattern prints the displayed square's size)");
  }
  if (informative < static_cast<int>(ms.size()) / 2)
    warnings.push_back(std::to_string(ms.size() - static_cast<std::size_t>(informative)) + " of " +
                       std::to_string(ms.size()) + " motions turn by less than " +
                       std::to_string(o.min_motion_deg) + " degrees and inform little");
  return informative;
}

Chain make_chain(Setup setup, const std::vector<PoseSample>& samples) {
  Chain c;
  for (const PoseSample& s : samples) {
    c.A.push_back(s.T_base_ee);
    c.C.push_back(setup == Setup::display_on_robot ? s.T_camera_board.inverse() : s.T_camera_board);
  }
  return c;
}

bool finite(const XY& xy) {
  return xy.X.matrix().allFinite() && xy.Y.matrix().allFinite();
}

// Closed forms and the paper's method on poses.
XY solve_poses(const Chain& chain, HandEyeMethod method, Eigen::Matrix<double, 6, 6>* paper_cov) {
  switch (method) {
    case HandEyeMethod::tsai:
    case HandEyeMethod::park:
    case HandEyeMethod::horaud:
    case HandEyeMethod::andreff:
    case HandEyeMethod::daniilidis:
      return detail::opencv_hand_eye(chain, method);
    case HandEyeMethod::shah:
    case HandEyeMethod::li:
      return detail::opencv_robot_world(chain, method);
    case HandEyeMethod::paper: {
      // §3.1.2: a closed-form Tsai-Lenz start, then LM on Eq. 2.
      const XY start = detail::opencv_hand_eye(chain, HandEyeMethod::tsai);
      XY out;
      out.X = detail::refine_paper(chain, start.X, paper_cov);
      out.Y = detail::mean_y(chain, out.X);
      return out;
    }
    case HandEyeMethod::bundle: {
      const XY start = detail::linear_closed_form(chain);
      double scale = 0;  // the chain's own size, so rotation and translation weigh alike
      for (const Pose& c : chain.C) scale += c.translation().norm();
      scale = std::max(0.05, scale / static_cast<double>(chain.C.size()));
      return detail::refine_chain(chain, start, scale);
    }
  }
  return {};
}

double sqrt_trace(const Eigen::Matrix3d& m) {
  return std::sqrt(std::max(0.0, m.trace()));
}

void set_std(HandEyeResult& r, int which, const Eigen::Matrix<double, 6, 6>& cov) {
  r.rotation_std_deg[which] = sqrt_trace(cov.topLeftCorner<3, 3>()) / kDeg;
  r.translation_std_mm[which] = sqrt_trace(cov.bottomRightCorner<3, 3>()) * 1000;
}

// Moves a covariance of (local rotation, translation) of T to that of T * F.
Eigen::Matrix<double, 6, 6> right_multiplied(const Eigen::Matrix<double, 6, 6>& cov, const Pose& T,
                                             const Pose& F) {
  Eigen::Matrix<double, 6, 6> G = Eigen::Matrix<double, 6, 6>::Zero();
  const Vec3d f = F.translation();
  Eigen::Matrix3d fx;
  fx << 0, -f.z(), f.y(), f.z(), 0, -f.x(), -f.y(), f.x(), 0;
  G.topLeftCorner<3, 3>() = F.linear().transpose();
  G.bottomLeftCorner<3, 3>() = -T.linear() * fx;
  G.bottomRightCorner<3, 3>().setIdentity();
  return G * cov * G.transpose();
}

}  // namespace

HandEyeResult solve_hand_eye_poses(Setup setup, const std::vector<PoseSample>& samples,
                                   HandEyeMethod method, const HandEyeOptions& options) {
  HandEyeResult r;
  r.setup = setup;
  r.method = method;
  const Chain chain = make_chain(setup, samples);
  r.pairs_used = check_motions(chain, options, r.warnings);
  Eigen::Matrix<double, 6, 6> cov;
  cov.setConstant(std::nan(""));
  const XY xy = solve_poses(chain, method, &cov);
  if (!finite(xy)) throw Error(std::string(to_string(method)) + " returned no finite solution");
  r.T_ee_mounted = xy.X;
  r.T_base_fixed = xy.Y;
  r.samples_used = static_cast<int>(samples.size());
  if (method == HandEyeMethod::paper && cov.allFinite()) set_std(r, 0, cov);
  for (std::size_t i = 0; i < samples.size(); ++i)
    r.samples.push_back({"sample " + std::to_string(i + 1), true, 0, ""});
  return r;
}

namespace {

// The samples whose corners are the whole board inside the image (the others get a reason), and
// their robot and board poses.
std::vector<std::size_t> usable_samples(const Board& board, const CameraModel& camera,
                                        const std::vector<HandEyeSample>& samples, HandEyeResult& r,
                                        std::vector<PoseSample>& poses) {
  std::vector<std::size_t> usable;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const HandEyeSample& s = samples[i];
    r.samples[i].name = s.name;
    if (s.corners.size() != static_cast<std::size_t>(board.corner_count())) {
      r.samples[i].reason = s.corners.empty()
                                ? "board not found"
                                : "has " + std::to_string(s.corners.size()) +
                                      " corners, the board " + std::to_string(board.corner_count());
      continue;
    }
    bool inside = true;
    for (const Vec2d& c : s.corners)
      inside = inside && c.allFinite() && c.x() >= -0.5 && c.y() >= -0.5 &&
               c.x() <= camera.width - 0.5 && c.y() <= camera.height - 0.5;
    if (!inside) {
      r.samples[i].reason = "corners outside the " + std::to_string(camera.width) + " x " +
                            std::to_string(camera.height) + " image (board not fully visible)";
      continue;
    }
    usable.push_back(i);
    poses.push_back({s.T_base_ee, board_pose(camera, board, s.corners)});
  }
  return usable;
}

// The bundle adjustment from the closed-form start: pass 1 with pixels as they are and robot
// poses exact, leaving out samples that do not fit (up to a fifth); the corners' noise from the
// residuals; pass 2 with whitened corners and, when asked, the robot's own pose errors, and the
// covariance at the minimum. `used` (indices into the samples) loses the outliers.
XY bundle_refine(detail::BundleProblem& bp, XY xy, const HandEyeOptions& options,
                 const Board& board, Setup setup, std::vector<std::size_t>& used,
                 HandEyeResult& r) {
  bp.corner_sigma_px = 1;
  bp.huber_sigmas = options.huber_sigmas;
  detail::BundleSolution sol = detail::bundle_adjust(bp, xy, false);
  const std::size_t max_rejected = used.size() / 5;
  std::size_t rejected = 0;
  while (true) {
    const double med = median(sol.sample_rms_px);
    const auto worst = std::max_element(sol.sample_rms_px.begin(), sol.sample_rms_px.end());
    const double limit = std::max(options.outlier_factor * med, options.outlier_min_px);
    if (*worst <= limit || rejected >= max_rejected || used.size() <= 3) break;
    const auto k = static_cast<std::size_t>(worst - sol.sample_rms_px.begin());
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "outlier: %.2f px RMS, over %.1f x the median sample's (%.2f px)", *worst,
                  options.outlier_factor, med);
    r.samples[used[k]].reason = buf;
    used.erase(used.begin() + static_cast<long>(k));
    bp.T_base_ee.erase(bp.T_base_ee.begin() + static_cast<long>(k));
    bp.corners.erase(bp.corners.begin() + static_cast<long>(k));
    ++rejected;
    sol = detail::bundle_adjust(bp, sol.xy, false);
  }
  // 12 unknowns.
  const double dof = std::max(1, sol.residual_count - 12);
  r.corner_sigma_px = std::max(1e-6, std::sqrt(sol.sum_squared_px / dof));
  bp.corner_sigma_px = r.corner_sigma_px;
  bp.robot_rotation_sigma_rad = options.robot_rotation_sigma_deg * kDeg;
  bp.robot_translation_sigma_m = options.robot_translation_sigma_mm / 1000;
  sol = detail::bundle_adjust(bp, sol.xy, true);
  if (sol.covariance_ok) {
    set_std(r, 0, sol.cov_X);
    set_std(r, 1, sol.cov_Y);
  } else {
    r.warnings.push_back("the covariance at the minimum could not be computed");
  }
  // The covariances in the display frame.
  if (board.origin_display_m && sol.covariance_ok) {
    const Pose F = board.T_display_board().inverse();
    if (setup == Setup::display_on_robot)
      set_std(r, 0, right_multiplied(sol.cov_X, sol.xy.X, F));
    else
      set_std(r, 1, right_multiplied(sol.cov_Y, sol.xy.Y, F));
  }
  return sol.xy;
}

}  // namespace

HandEyeResult calibrate_hand_eye(Setup setup, const Board& board, const CameraModel& camera,
                                 const std::vector<HandEyeSample>& samples,
                                 const HandEyeOptions& options) {
  if ((board.cols + board.rows) % 2 == 0)
    throw InputError("a board of " + std::to_string(board.cols) + " x " +
                     std::to_string(board.rows) +
                     " inner corners looks the same turned by 180 degrees, so its pose is "
                     "ambiguous: use one odd and one even count (9 x 6)");
  HandEyeResult r;
  r.setup = setup;
  r.method = options.method;
  r.samples.resize(samples.size());
  std::vector<PoseSample> poses;
  const std::vector<std::size_t> usable = usable_samples(board, camera, samples, r, poses);
  if (usable.size() < 3) {
    std::string why;
    for (const auto& s : r.samples)
      if (!s.reason.empty()) why += "\n  " + s.name + ": " + s.reason;
    throw InputError(
        "hand-eye calibration needs at least 3 samples with the whole board in view; " +
        std::to_string(usable.size()) + " of " + std::to_string(samples.size()) + " usable." + why);
  }
  const Chain chain = make_chain(setup, poses);
  r.pairs_used = check_motions(chain, options, r.warnings);

  detail::BundleProblem bp;
  bp.setup = setup;
  bp.camera = &camera;
  bp.board_points = board.corners();
  for (std::size_t i : usable) {
    bp.T_base_ee.push_back(samples[i].T_base_ee);
    bp.corners.push_back(&samples[i].corners);
  }

  Eigen::Matrix<double, 6, 6> paper_cov;
  paper_cov.setConstant(std::nan(""));
  XY xy = solve_poses(chain, options.method, &paper_cov);
  if (!finite(xy))
    throw Error(std::string(to_string(options.method)) +
                " returned no finite solution on these samples; try --method bundle");
  std::vector<std::size_t> used = usable;  // indices into samples
  if (options.method == HandEyeMethod::bundle) {
    xy = bundle_refine(bp, xy, options, board, setup, used, r);
  } else if (options.method == HandEyeMethod::paper && paper_cov.allFinite()) {
    set_std(r, 0,
            board.origin_display_m && setup == Setup::display_on_robot
                ? right_multiplied(paper_cov, xy.X, board.T_display_board().inverse())
                : paper_cov);
  }
  const std::vector<double> rms = detail::reprojection_rms(bp, xy);
  double sum = 0;
  for (std::size_t k = 0; k < used.size(); ++k) {
    r.samples[used[k]].used = true;
    r.samples[used[k]].rms_px = rms[k];
    sum += rms[k] * rms[k];
  }
  r.samples_used = static_cast<int>(used.size());
  r.rms_px = std::sqrt(sum / static_cast<double>(used.size()));
  // The board frame to the display frame, when the board's placement is known.
  r.T_ee_mounted = xy.X;
  r.T_base_fixed = xy.Y;
  if (board.origin_display_m) {
    r.in_display_frame = true;
    const Pose T_board_display = board.T_display_board().inverse();
    if (setup == Setup::display_on_robot)
      r.T_ee_mounted = xy.X * T_board_display;
    else
      r.T_base_fixed = xy.Y * T_board_display;
  } else if (setup == Setup::display_on_robot) {
    r.warnings.push_back(
        "the board's placement on the display is not known: T_ee_display is "
        "given for the board frame (origin at its first inner corner)");
  }
  if (r.rms_px > 2.0)
    r.warnings.push_back("RMS reprojection error " + std::to_string(r.rms_px) +
                         " px is high: check the robot poses match the images, and the camera "
                         "calibration");
  return r;
}

}  // namespace lightpaint
