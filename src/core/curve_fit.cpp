#include "lightpaint/core/curve_fit.hpp"

#include <Eigen/QR>
#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

PolynomialCurve PolynomialCurve::fit(std::span<const Vec3d> points, int degree) {
  if (degree < 1)
    throw InputError("a curve's degree must be at least 1, got " + std::to_string(degree));
  std::vector<double> u(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i)
    u[i] = u[i - 1] + (points[i] - points[i - 1]).norm();
  const double total = points.empty() ? 0.0 : u.back();
  if (points.size() < 2 || !(total > 0)) {
    throw InputError("a curve needs at least 2 distinct points to fit, got " +
                     std::to_string(points.size()));
  }
  for (double& x : u) x /= total;
  const int deg = std::min<int>(degree, static_cast<int>(points.size()) - 1);
  const Eigen::Index n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd a(n, deg + 1);
  Eigen::MatrixXd b(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = 2 * u[static_cast<std::size_t>(i)] - 1;
    // Legendre recurrence: (k+1) P_{k+1} = (2k+1) t P_k - k P_{k-1}.
    double p0 = 1, p1 = t;
    a(i, 0) = 1;
    if (deg >= 1) a(i, 1) = t;
    for (int k = 1; k < deg; ++k) {
      const double p2 = ((2 * k + 1) * t * p1 - k * p0) / (k + 1);
      a(i, k + 1) = p2;
      p0 = p1;
      p1 = p2;
    }
    b.row(i) = points[static_cast<std::size_t>(i)].transpose();
  }
  const Eigen::MatrixXd c = a.colPivHouseholderQr().solve(b);
  PolynomialCurve curve;
  for (int k = 0; k <= deg; ++k) curve.coefficients_.push_back(c.row(k).transpose());
  double sq = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    sq += (curve.point(u[static_cast<std::size_t>(i)]) - points[static_cast<std::size_t>(i)])
              .squaredNorm();
  }
  curve.rms_ = std::sqrt(sq / static_cast<double>(n));
  return curve;
}

void PolynomialCurve::evaluate(double u, Vec3d* value, Vec3d* d1, Vec3d* d2) const {
  // P_k, P_k' and P_k'' by the recurrence differentiated; chain rule dt/du = 2.
  const double t = 2 * u - 1;
  double p0 = 1, p1 = t, dp0 = 0, dp1 = 1, ddp0 = 0, ddp1 = 0;
  Vec3d v = coefficients_[0], g = Vec3d::Zero(), h = Vec3d::Zero();
  if (coefficients_.size() > 1) {
    v += coefficients_[1] * t;
    g += coefficients_[1];
  }
  for (std::size_t k = 1; k + 1 < coefficients_.size(); ++k) {
    const double kk = static_cast<double>(k);
    const double p2 = ((2 * kk + 1) * t * p1 - kk * p0) / (kk + 1);
    const double dp2 = ((2 * kk + 1) * (p1 + t * dp1) - kk * dp0) / (kk + 1);
    const double ddp2 = ((2 * kk + 1) * (2 * dp1 + t * ddp1) - kk * ddp0) / (kk + 1);
    v += coefficients_[k + 1] * p2;
    g += coefficients_[k + 1] * dp2;
    h += coefficients_[k + 1] * ddp2;
    p0 = p1, p1 = p2, dp0 = dp1, dp1 = dp2, ddp0 = ddp1, ddp1 = ddp2;
  }
  if (value) *value = v;
  if (d1) *d1 = 2 * g;
  if (d2) *d2 = 4 * h;
}

Vec3d PolynomialCurve::point(double u) const {
  Vec3d v;
  evaluate(u, &v, nullptr, nullptr);
  return v;
}
Vec3d PolynomialCurve::first_derivative(double u) const {
  Vec3d v;
  evaluate(u, nullptr, &v, nullptr);
  return v;
}
Vec3d PolynomialCurve::second_derivative(double u) const {
  Vec3d v;
  evaluate(u, nullptr, nullptr, &v);
  return v;
}

}  // namespace lightpaint
