#include "lightpaint/robot/joint_spline.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

namespace {
constexpr double kDeg = std::numbers::pi / 180;

/// The quintic Hermite polynomial of one joint from (p0, v0, a0) to (p1, v1, a1) over T:
/// p(x) = p0 + v0 x + a0/2 x² + c3 x³ + c4 x⁴ + c5 x⁵. The program evaluates the same formula.
struct Quintic {
  double c0, c1, c2, c3, c4, c5;
  Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double T) {
    const double d = p1 - p0, T2 = T * T, T3 = T2 * T;
    c0 = p0, c1 = v0, c2 = a0 / 2;
    c3 = (20 * d - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3);
    c4 = (-30 * d + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T3 * T);
    c5 = (12 * d - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T3 * T2);
  }
  double p(double x) const { return c0 + x * (c1 + x * (c2 + x * (c3 + x * (c4 + x * c5)))); }
  double v(double x) const { return c1 + x * (2 * c2 + x * (3 * c3 + x * (4 * c4 + x * 5 * c5))); }
  double a(double x) const { return 2 * c2 + x * (6 * c3 + x * (12 * c4 + x * 20 * c5)); }
};

std::array<Quintic, 6> segment(const SplineKnot& a, const SplineKnot& b) {
  const double T = b.t - a.t;
  auto q = [&](int i) { return Quintic(a.q[i], a.qd[i], a.qdd[i], b.q[i], b.qd[i], b.qdd[i], T); };
  return {q(0), q(1), q(2), q(3), q(4), q(5)};
}

SplineKnot knot_at(const Sweep& sw, std::size_t k) {
  const auto& S = sw.samples;
  SplineKnot n;
  n.sample = k;
  n.t = S[k].t;
  n.q = S[k].q;
  if (k == 0 || k + 1 == S.size()) return n;  // at rest: no speed, no acceleration
  const double dt = sw.sample_dt;
  for (int i = 0; i < 6; ++i) {
    n.qd[i] = (S[k + 1].q[i] - S[k - 1].q[i]) / (2 * dt);
    n.qdd[i] = (S[k + 1].q[i] - 2 * S[k].q[i] + S[k - 1].q[i]) / (dt * dt);
  }
  return n;
}

struct Errors {
  double m = 0, rad = 0;
};

Errors segment_errors(const Sweep& sw, const SplineKnot& a, const SplineKnot& b) {
  const auto poly = segment(a, b);
  Errors e;
  for (std::size_t m = a.sample + 1; m < b.sample; ++m) {
    const SweepSample& s = sw.samples[m];
    Joints q;
    for (int i = 0; i < 6; ++i) q[i] = poly[static_cast<std::size_t>(i)].p(s.t - a.t);
    const Pose T = forward_kinematics(sw.arm, q) * sw.T_ee_tool;
    e.m = std::max(e.m, (T.translation() - s.T_base_tool.translation()).norm());
    e.rad = std::max(e.rad, rotation_angle_between(T.linear(), s.T_base_tool.linear()));
  }
  return e;
}

}  // namespace

Joints JointSpline::at(double t) const {
  if (knots.empty()) return {};
  if (t <= knots.front().t) return knots.front().q;
  if (t >= knots.back().t) return knots.back().q;
  const auto it = std::upper_bound(knots.begin(), knots.end(), t,
                                   [](double x, const SplineKnot& k) { return x < k.t; });
  const SplineKnot& b = *it;
  const SplineKnot& a = *(it - 1);
  const auto poly = segment(a, b);
  Joints q;
  for (int i = 0; i < 6; ++i) q[i] = poly[static_cast<std::size_t>(i)].p(t - a.t);
  return q;
}

Joints JointSpline::velocity(double t) const {
  if (knots.size() < 2 || t <= knots.front().t || t >= knots.back().t) return {};
  const auto it = std::upper_bound(knots.begin(), knots.end(), t,
                                   [](double x, const SplineKnot& k) { return x < k.t; });
  const auto poly = segment(*(it - 1), *it);
  Joints v;
  for (int i = 0; i < 6; ++i) v[i] = poly[static_cast<std::size_t>(i)].v(t - (it - 1)->t);
  return v;
}

JointSpline fit_joint_spline(const Sweep& sw, const JointSplineOptions& o) {
  const auto& S = sw.samples;
  if (S.size() < 2) throw InputError("the sweep has no motion to fit");
  // Knots one sample before the lit state changes: the register write between the segments
  // then comes with the period that brings the arm onto the first sample of the new state.
  std::vector<std::size_t> forced;
  for (std::size_t k = 2; k < S.size(); ++k)
    if (S[k].lit != S[k - 1].lit) forced.push_back(k - 1);
  forced.push_back(S.size() - 1);
  const double tol_rad = o.tolerance_deg * kDeg;
  auto fits = [&](const SplineKnot& a, std::size_t j) {
    const Errors e = segment_errors(sw, a, knot_at(sw, j));
    return e.m <= o.tolerance_m && e.rad <= tol_rad;
  };
  const auto max_len =
      std::max<std::size_t>(1, static_cast<std::size_t>(o.max_segment_s / sw.sample_dt));
  JointSpline out;
  out.knots.push_back(knot_at(sw, 0));
  std::size_t i = 0;
  for (std::size_t limit : forced) {
    while (i < limit) {
      const std::size_t most = std::min(limit, i + max_len);
      const SplineKnot a = out.knots.back();
      // Doubling, then bisection between the longest that fits and the shortest that does not.
      std::size_t good = i + 1, bad = 0;
      for (std::size_t len = 8;; len *= 2) {
        const std::size_t j = std::min(most, i + len);
        if (!fits(a, j)) {
          bad = j;
          break;
        }
        good = j;
        if (j == most) break;
      }
      while (bad > good + 1) {
        const std::size_t mid = good + (bad - good) / 2;
        (fits(a, mid) ? good : bad) = mid;
      }
      out.knots.push_back(knot_at(sw, good));
      i = good;
    }
  }
  // The figures of what the controller will play.
  const URArm& arm = sw.arm;
  Joints v_prev{};
  for (std::size_t k = 1; k < out.knots.size(); ++k) {
    const Errors e = segment_errors(sw, out.knots[k - 1], out.knots[k]);
    out.max_error_mm = std::max(out.max_error_mm, e.m * 1000);
    out.max_error_deg = std::max(out.max_error_deg, e.rad / kDeg);
  }
  for (std::size_t m = 0; m < S.size(); ++m) {
    const Joints v = out.velocity(S[m].t);
    for (int i2 = 0; i2 < 6; ++i2) {
      out.max_joint_speed_fraction =
          std::max(out.max_joint_speed_fraction, std::abs(v[i2]) / arm.max_speed[i2]);
      if (m > 0)
        out.max_joint_accel_rad_s2 =
            std::max(out.max_joint_accel_rad_s2, std::abs(v[i2] - v_prev[i2]) / sw.sample_dt);
    }
    v_prev = v;
  }
  return out;
}

}  // namespace lightpaint
