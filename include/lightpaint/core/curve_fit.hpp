#pragma once
// Least-squares polynomial curves in 3D (the paper's §3.2.4).
#include <span>
#include <vector>

#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// x(u) = sum_k c_k P_k(2u - 1) for u in [0, 1], P_k the Legendre polynomials (well conditioned
/// where a monomial basis is not).
class PolynomialCurve {
 public:
  PolynomialCurve() = default;
  /// Fits points parameterised by chord length (u = length so far / total length) in the least
  /// squares sense, with the given degree (lowered to points - 1 when there are fewer points).
  /// Throws InputError for fewer than 2 distinct points or a degree below 1.
  static PolynomialCurve fit(std::span<const Vec3d> points, int degree);

  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  Vec3d point(double u) const;
  Vec3d first_derivative(double u) const;   ///< d/du
  Vec3d second_derivative(double u) const;  ///< d2/du2
  /// Root-mean-square distance from the fitted points to the curve at their parameters.
  double rms_residual() const { return rms_; }

 private:
  std::vector<Vec3d> coefficients_;
  double rms_ = 0;
  void evaluate(double u, Vec3d* value, Vec3d* d1, Vec3d* d2) const;
};

}  // namespace lightpaint
