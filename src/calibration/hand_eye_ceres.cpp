// The nonlinear solvers of the hand-eye calibration. Ceres' templates stay in this one
// translation unit.
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

#include "hand_eye_solvers.hpp"
#include "lightpaint/core/error.hpp"

namespace lightpaint::detail {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;

// A transform near a start T0, with 6 parameters d = (w, v): R = R0 * Exp(w), t = t0 + v.
// The start absorbs the large motion, so the rotation vector stays small and far from its
// singularity at pi.
struct Local {
  double R[9];
  double t[3];
  explicit Local(const Pose& T0) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R[r * 3 + c] = T0.linear()(r, c);
      t[r] = T0.translation()(r);
    }
  }
  template <class T>
  void apply(const T* d, const T* p, T* out) const {
    T q[3];
    ceres::AngleAxisRotatePoint(d, p, q);
    for (int r = 0; r < 3; ++r)
      out[r] =
          T(R[r * 3]) * q[0] + T(R[r * 3 + 1]) * q[1] + T(R[r * 3 + 2]) * q[2] + T(t[r]) + d[3 + r];
  }
  template <class T>
  void apply_inverse(const T* d, const T* p, T* out) const {
    T q[3], q2[3];
    for (int r = 0; r < 3; ++r) q[r] = p[r] - T(t[r]) - d[3 + r];
    for (int c = 0; c < 3; ++c) q2[c] = T(R[c]) * q[0] + T(R[3 + c]) * q[1] + T(R[6 + c]) * q[2];
    const T minus_w[3] = {-d[0], -d[1], -d[2]};
    ceres::AngleAxisRotatePoint(minus_w, q2, out);
  }
  Pose pose(const double* d) const {
    Pose T = Pose::Identity();
    Eigen::Matrix3d R0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R0(r, c) = R[r * 3 + c];
    T.linear() = nearest_rotation(R0 * rotation_from_vector(Vec3d(d[0], d[1], d[2])));
    T.translation() = Vec3d(t[0] + d[3], t[1] + d[4], t[2] + d[5]);
    return T;
  }
};

// --- the paper's Eq. 2 ---------------------------------------------------------------------------

template <class T>
void euler_xyz(const T* e, T* R) {  // R = Rz(e2) Ry(e1) Rx(e0), row-major
  using std::cos;
  using std::sin;
  const T ca = cos(e[0]), sa = sin(e[0]), cb = cos(e[1]), sb = sin(e[1]), cg = cos(e[2]),
          sg = sin(e[2]);
  R[0] = cg * cb;
  R[1] = cg * sb * sa - sg * ca;
  R[2] = cg * sb * ca + sg * sa;
  R[3] = sg * cb;
  R[4] = sg * sb * sa + cg * ca;
  R[5] = sg * sb * ca - cg * sa;
  R[6] = -sb;
  R[7] = cb * sa;
  R[8] = cb * ca;
}

Eigen::Matrix3d euler_matrix(const double* e) {
  double R[9];
  euler_xyz(e, R);
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[r * 3 + c];
  return M;
}

struct PairCost {
  Eigen::Matrix4d Ai, Ci, Aj, Cj;
  template <class T>
  bool operator()(const T* x, T* residual) const {
    T R[9];
    euler_xyz(x, R);
    Eigen::Matrix<T, 4, 4> X = Eigen::Matrix<T, 4, 4>::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) X(r, c) = R[r * 3 + c];
      X(r, 3) = x[3 + r];
    }
    const Eigen::Matrix<T, 4, 4> D =
        Ai.cast<T>() * X * Ci.cast<T>() - Aj.cast<T>() * X * Cj.cast<T>();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) residual[r * 4 + c] = D(r, c);
    return true;
  }
};

// --- both transforms on the chain ---------------------------------------------------------------

struct ChainCost {
  const Local* x0;
  const Local* y0;
  Eigen::Matrix4d A;
  std::array<Vec3d, 4> Cp;  // C_i applied to the probe points
  std::array<Vec3d, 4> p;
  double scale;
  template <class T>
  bool operator()(const T* dx, const T* dy, T* residual) const {
    for (int k = 0; k < 4; ++k) {
      const T c[3] = {T(Cp[k].x()), T(Cp[k].y()), T(Cp[k].z())};
      T xp[3], ap[3], yp[3];
      x0->apply(dx, c, xp);
      for (int r = 0; r < 3; ++r)
        ap[r] = T(A(r, 0)) * xp[0] + T(A(r, 1)) * xp[1] + T(A(r, 2)) * xp[2] + T(A(r, 3));
      y0->apply_inverse(dy, ap, yp);
      for (int r = 0; r < 3; ++r) residual[k * 3 + r] = (yp[r] - T(p[k](r))) / T(scale);
    }
    return true;
  }
};

// --- reprojection
// ---------------------------------------------------------------------------------

struct CornerCost {
  const Local* x0;
  const Local* y0;
  Setup setup;
  double A[12];  // T_base_ee, rows of [R | t]
  double K[9];
  double dist[5];
  double point[3];  // board frame
  double pixel[2];
  double inv_sigma;
  template <class T>
  bool operator()(const T* dx, const T* dy, const T* xi, T* residual) const {
    const T p[3] = {T(point[0]), T(point[1]), T(point[2])};
    T q[3], a[3], c[3];
    if (setup == Setup::display_on_robot) {
      // camera <- base <- ee (A Exp(xi)) <- board
      x0->apply(dx, p, q);
      T e[3];
      ceres::AngleAxisRotatePoint(xi, q, e);
      for (int r = 0; r < 3; ++r) e[r] += xi[3 + r];
      for (int r = 0; r < 3; ++r)
        a[r] =
            T(A[r * 4]) * e[0] + T(A[r * 4 + 1]) * e[1] + T(A[r * 4 + 2]) * e[2] + T(A[r * 4 + 3]);
      y0->apply_inverse(dy, a, c);
    } else {
      // camera <- ee <- base ((A Exp(xi))^-1) <- board
      y0->apply(dy, p, q);
      T b[3];
      for (int r = 0; r < 3; ++r) {
        const T d = q[r] - T(A[r * 4 + 3]);
        b[r] = d;
      }
      T e[3];
      for (int col = 0; col < 3; ++col)
        e[col] = T(A[col]) * b[0] + T(A[4 + col]) * b[1] + T(A[8 + col]) * b[2];
      for (int r = 0; r < 3; ++r) e[r] -= xi[3 + r];
      const T minus_w[3] = {-xi[0], -xi[1], -xi[2]};
      ceres::AngleAxisRotatePoint(minus_w, e, a);
      x0->apply_inverse(dx, a, c);
    }
    if (c[2] <= T(1e-9)) return false;  // behind the camera: reject this step
    T uv[2];
    project_point(K, dist, c, uv);
    residual[0] = (uv[0] - T(pixel[0])) * T(inv_sigma);
    residual[1] = (uv[1] - T(pixel[1])) * T(inv_sigma);
    return true;
  }
};

struct PriorCost {
  double inv_sigma_rotation, inv_sigma_translation;
  template <class T>
  bool operator()(const T* xi, T* residual) const {
    for (int k = 0; k < 3; ++k) {
      residual[k] = xi[k] * T(inv_sigma_rotation);
      residual[3 + k] = xi[3 + k] * T(inv_sigma_translation);
    }
    return true;
  }
};

ceres::Solver::Options solver_options() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 200;
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-14;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace

Pose refine_paper(const Chain& chain, const Pose& X0, Mat6* covariance) {
  const Eigen::Matrix3d R0 = X0.linear();
  double x[6] = {std::atan2(R0(2, 1), R0(2, 2)), std::asin(std::clamp(-R0(2, 0), -1.0, 1.0)),
                 std::atan2(R0(1, 0), R0(0, 0)), X0.translation().x(),
                 X0.translation().y(),           X0.translation().z()};
  ceres::Problem problem;
  const std::size_t n = chain.A.size();
  int residuals = 0;
  for (std::size_t i = 0; i + 1 < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      auto* cost = new ceres::AutoDiffCostFunction<PairCost, 12, 6>(new PairCost{
          chain.A[i].matrix(), chain.C[i].matrix(), chain.A[j].matrix(), chain.C[j].matrix()});
      problem.AddResidualBlock(cost, nullptr, x);
      residuals += 12;
    }
  ceres::Solver::Options options = solver_options();
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;  // as the paper
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  Pose X = Pose::Identity();
  X.linear() = nearest_rotation(euler_matrix(x));
  X.translation() = Vec3d(x[3], x[4], x[5]);
  if (covariance) {
    covariance->setConstant(std::nan(""));
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{x, x}};
    if (cov.Compute(blocks, &problem)) {
      Mat6 C;
      cov.GetCovarianceBlock(x, x, C.data());
      C = C.transpose().eval();  // Ceres writes row-major
      const double dof = std::max(1, residuals - 6);
      C *= 2 * summary.final_cost / dof;  // the residual variance (final_cost is half the sum)
      // Euler angles -> the rotation vector in the local frame, by finite differences.
      Eigen::Matrix3d J;
      for (int k = 0; k < 3; ++k) {
        double e[3] = {x[0], x[1], x[2]};
        e[k] += 1e-7;
        J.col(k) = vector_from_rotation(euler_matrix(x).transpose() * euler_matrix(e)) / 1e-7;
      }
      Mat6 G = Mat6::Zero();
      G.topLeftCorner<3, 3>() = J;
      G.bottomRightCorner<3, 3>().setIdentity();
      *covariance = G * C * G.transpose();
    }
  }
  return X;
}

XY refine_chain(const Chain& chain, const XY& start, double translation_scale_m) {
  const Local x0(start.X), y0(start.Y);
  double dx[6] = {0, 0, 0, 0, 0, 0}, dy[6] = {0, 0, 0, 0, 0, 0};
  ceres::Problem problem;
  const std::array<Vec3d, 4> probes = {Vec3d(0, 0, 0), Vec3d(translation_scale_m, 0, 0),
                                       Vec3d(0, translation_scale_m, 0),
                                       Vec3d(0, 0, translation_scale_m)};
  for (std::size_t i = 0; i < chain.A.size(); ++i) {
    auto* c = new ChainCost{&x0, &y0, chain.A[i].matrix(), {}, probes, translation_scale_m};
    for (int k = 0; k < 4; ++k)
      c->Cp[static_cast<std::size_t>(k)] = chain.C[i] * probes[static_cast<std::size_t>(k)];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ChainCost, 12, 6, 6>(c), nullptr, dx,
                             dy);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), &problem, &summary);
  return {x0.pose(dx), y0.pose(dy)};
}

namespace {
void fill_corner(CornerCost& c, const BundleProblem& p, std::size_t i, std::size_t k) {
  const Eigen::Matrix4d A = p.T_base_ee[i].matrix();
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 4; ++col) c.A[r * 4 + col] = A(r, col);
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) c.K[r * 3 + col] = p.camera->K(r, col);
  for (int d = 0; d < 5; ++d) c.dist[d] = p.camera->dist[static_cast<std::size_t>(d)];
  for (int r = 0; r < 3; ++r) c.point[r] = p.board_points[k](r);
  c.pixel[0] = (*p.corners[i])[k].x();
  c.pixel[1] = (*p.corners[i])[k].y();
  c.setup = p.setup;
}
}  // namespace

std::vector<double> reprojection_rms(const BundleProblem& p, const XY& xy) {
  const Local x0(xy.X), y0(xy.Y);
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  std::vector<double> rms(p.T_base_ee.size(), 0.0);
  for (std::size_t i = 0; i < p.T_base_ee.size(); ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < p.board_points.size(); ++k) {
      CornerCost c{&x0, &y0, p.setup, {}, {}, {}, {}, {}, 1.0};
      fill_corner(c, p, i, k);
      double r[2];
      if (!c(zero, zero, zero, r)) {
        sum = std::numeric_limits<double>::infinity();
        break;
      }
      sum += r[0] * r[0] + r[1] * r[1];
    }
    rms[i] = std::sqrt(sum / static_cast<double>(p.board_points.size()));
  }
  return rms;
}

BundleSolution bundle_adjust(const BundleProblem& p, const XY& start, bool want_covariance) {
  const Local x0(start.X), y0(start.Y);
  double dx[6] = {0, 0, 0, 0, 0, 0}, dy[6] = {0, 0, 0, 0, 0, 0};
  const std::size_t n = p.T_base_ee.size();
  std::vector<std::array<double, 6>> xi(n, std::array<double, 6>{});
  const bool robot_noise = p.robot_rotation_sigma_rad > 0 && p.robot_translation_sigma_m > 0;
  ceres::Problem problem;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < p.board_points.size(); ++k) {
      auto* c = new CornerCost{&x0, &y0, p.setup, {}, {}, {}, {}, {}, 1.0 / p.corner_sigma_px};
      fill_corner(*c, p, i, k);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerCost, 2, 6, 6, 6>(c),
                               p.huber_sigmas > 0 ? new ceres::HuberLoss(p.huber_sigmas) : nullptr,
                               dx, dy, xi[i].data());
    }
    if (robot_noise)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<PriorCost, 6, 6>(
              new PriorCost{1.0 / p.robot_rotation_sigma_rad, 1.0 / p.robot_translation_sigma_m}),
          nullptr, xi[i].data());
    else
      problem.SetParameterBlockConstant(xi[i].data());
  }
  ceres::Solver::Options options = solver_options();
  if (robot_noise) {
    // The robot blocks only touch their own sample: Schur elimination keeps the solve small.
    options.linear_solver_type = ceres::DENSE_SCHUR;
    auto* ordering = new ceres::ParameterBlockOrdering;
    for (auto& x : xi) ordering->AddElementToGroup(x.data(), 0);
    ordering->AddElementToGroup(dx, 1);
    ordering->AddElementToGroup(dy, 1);
    options.linear_solver_ordering.reset(ordering);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  BundleSolution out;
  out.xy = {x0.pose(dx), y0.pose(dy)};
  out.sample_rms_px = reprojection_rms(p, out.xy);
  out.residual_count = static_cast<int>(n * p.board_points.size() * 2);
  for (double r : out.sample_rms_px)
    out.sum_squared_px += r * r * static_cast<double>(p.board_points.size());
  if (want_covariance) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;  // pseudo-inverse: a degenerate direction shows as a huge sigma
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{dx, dx}, {dy, dy}};
    if (cov.Compute(blocks, &problem)) {
      cov.GetCovarianceBlock(dx, dx, out.cov_X.data());
      cov.GetCovarianceBlock(dy, dy, out.cov_Y.data());
      out.cov_X = out.cov_X.transpose().eval();
      out.cov_Y = out.cov_Y.transpose().eval();
      out.covariance_ok = out.cov_X.allFinite() && out.cov_Y.allFinite();
    }
  }
  return out;
}

}  // namespace lightpaint::detail
