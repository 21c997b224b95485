#include "lightpaint/planning/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>

#include "lightpaint/core/error.hpp"
#include "lightpaint/slicing/slicer.hpp"
#include "plan_stages.hpp"

namespace lightpaint {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Clock = std::chrono::steady_clock;
using Vec2 = plan_stages::Vec2;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Andrew's monotone chain; returns the hull counter-clockwise (fewer than 3 points as they are).
// Points strictly inside the octagon of the extreme points in 8 directions cannot be on the hull
// and are dropped first (Akl-Toussaint): the sort then sees a small fraction of a contour.
std::vector<Vec2> convex_hull(std::vector<Vec2> p) {
  if (p.size() > 16) {
    constexpr double r = 0.70710678118654752;
    const Vec2 dirs[8] = {{1, 0}, {r, r}, {0, 1}, {-r, r}, {-1, 0}, {-r, -r}, {0, -1}, {r, -r}};
    Vec2 ext[8];
    double best[8];
    for (int i = 0; i < 8; ++i) best[i] = -1e300;
    for (const Vec2& q : p) {
      for (int i = 0; i < 8; ++i) {
        const double v = dirs[i].dot(q);
        if (v > best[i]) best[i] = v, ext[i] = q;
      }
    }
    auto inside = [&](const Vec2& q) {
      for (int i = 0; i < 8; ++i) {
        const Vec2& a = ext[i];
        const Vec2& b = ext[(i + 1) % 8];
        if (a == b) continue;
        if ((b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x()) <= 0)
          return false;
      }
      return true;
    };
    p.erase(std::remove_if(p.begin(), p.end(), inside), p.end());
    for (const Vec2& e : ext) p.push_back(e);
  }
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (const Vec2& q : p) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

struct Rect {
  double width = 0, height = 0;
  Vec2 center = Vec2::Zero();  // in the rotated coordinates
};

// The axis-aligned bounding rectangle of `pts` in coordinates rotated by theta:
// x' = cos x + sin y, y' = -sin x + cos y.
Rect rect_at(const std::vector<Vec2>& pts, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Vec2& p : pts) {
    const double x = c * p.x() + s * p.y(), y = -s * p.x() + c * p.y();
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (pts.empty()) return {};
  return {x1 - x0, y1 - y0, Vec2(0.5 * (x0 + x1), 0.5 * (y0 + y1))};
}

// Pattern search over control points: each point moved by +-step along each direction in turn,
// the first move that lowers `cost` kept; after a round without one the step halves, until it is
// at most `min_step` or `budget` evaluations are spent (the start's counted). `ctrl` and `best`
// (its cost) end at the best found; `round_done(evaluations)` after each round. Returns the
// evaluations.
template <typename Cost, typename Round>
int pattern_search(std::vector<Vec3d>& ctrl, double& best, std::span<const Vec3d> directions,
                   double step, double min_step, int budget, Cost&& cost, Round&& round_done) {
  int used = 1;
  while (step > min_step && used < budget) {
    bool improved = false;
    for (std::size_t i = 0; i < ctrl.size() && used < budget; ++i) {
      for (const Vec3d& dir : directions) {
        for (double sign : {1.0, -1.0}) {
          std::vector<Vec3d> c = ctrl;
          c[i] += sign * step * dir;
          const double v = cost(c);
          ++used;
          if (v < best) {
            best = v, ctrl = c, improved = true;
            break;
          }
        }
      }
    }
    round_done(used);
    if (!improved) step *= 0.5;
  }
  return used;
}

// Minimises cost(x) over [lo, hi]: a grid of `steps` intervals, then golden-section refinement
// around the best grid point.
template <typename Cost>
double minimise_on(double lo, double hi, int steps, Cost&& cost) {
  double best = lo, best_cost = cost(lo);
  for (int i = 1; i <= steps; ++i) {
    const double x = lo + (hi - lo) * i / steps;
    const double c = cost(x);
    if (c < best_cost) best_cost = c, best = x;
  }
  const double h = (hi - lo) / steps;
  double a = best - h, b = best + h;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 40; ++it) {
    const double m1 = b - g * (b - a), m2 = a + g * (b - a);
    if (cost(m1) < cost(m2)) {
      b = m2;
    } else {
      a = m1;
    }
  }
  const double refined = 0.5 * (a + b);
  return cost(refined) < best_cost ? refined : best;
}

// An angle in [0, range] on a grid of 0.5 degrees, refined.
template <typename Cost>
double minimise_angle(double range, Cost&& cost) {
  return minimise_on(0.0, range, static_cast<int>(std::ceil(range / (0.5 * kPi / 180))), cost);
}

double min_rect_area(const std::vector<Vec2>& hull, Rect* rect = nullptr) {
  const double th = minimise_angle(kPi / 2, [&](double t) {
    const Rect r = rect_at(hull, t);
    return r.width * r.height;
  });
  const Rect r = rect_at(hull, th);
  if (rect) *rect = r;
  return r.width * r.height;
}

// How much of the display `hull` needs turned by `theta`: the larger of width / W and height / H.
double display_fraction(const std::vector<Vec2>& hull, const DisplaySpec& d, double theta) {
  const Rect r = rect_at(hull, theta);
  return std::max(r.width / d.width_m, r.height / d.height_m);
}

// The turn about the path at which `hull` needs the least of the display (a grid of 0.5 degrees,
// refined).
double best_fit_turn(const std::vector<Vec2>& hull, const DisplaySpec& d) {
  return minimise_angle(kPi, [&](double t) { return display_fraction(hull, d, t); });
}

// How much of the display the cross-sections need at their best turn.
double fit_fraction(const std::vector<Vec2>& hull, const DisplaySpec& d) {
  return display_fraction(hull, d, best_fit_turn(hull, d));
}

// The unit tangent and the curvature vector (dT/ds) of a curve from its first two derivatives
// by any parameter.
void tangent_and_curvature(const Vec3d& d1, const Vec3d& d2, Vec3d& t, Vec3d& k) {
  const double n = d1.norm();
  t = d1 / n;
  k = (d2 - t * t.dot(d2)) / (n * n);
}

// Where the path leaves the fitted curve, its curvature fades linearly to zero over a length L
// (a clothoid-like transition), then the path goes straight. Without it the curvature would step
// from the curve's end value to zero, and with it the display's turn rate and (its content being
// off the path) the speed of its centre: the robot's joints would see that step as an
// acceleration spike (docs/robot.md). Outward from the curve's end point P with unit tangent T
// and curvature vector K, by the parameter c: p(c) = P + T c + K (c²/2 - c³/(6L)); tabulated by
// arc length so that stations stay evenly spaced in space.
class Fade {
 public:
  Fade() = default;
  Fade(const Vec3d& P, const Vec3d& T, const Vec3d& K, double L) : P_(P), T_(T), K_(K), L_(L) {
    const int n = 256;
    c_.resize(n + 1);
    sigma_.resize(n + 1);
    for (int i = 0; i <= n; ++i) {
      c_[i] = L_ * i / n;
      sigma_[i] = i == 0 ? 0.0 : sigma_[i - 1] + (point(c_[i]) - point(c_[i - 1])).norm();
    }
    end_ = point(L_);
    direction_ = derivative(L_).normalized();
  }
  double length() const { return sigma_.empty() ? 0.0 : sigma_.back(); }
  const Vec3d& end() const { return end_; }
  const Vec3d& direction() const { return direction_; }  ///< outward, beyond the fade
  /// Position, outward unit tangent and curvature vector at outward arc length sigma.
  void evaluate(double sigma, Vec3d& p, Vec3d& t, Vec3d& k) const {
    if (sigma >= length()) {
      p = end_ + (sigma - length()) * direction_, t = direction_, k.setZero();
      return;
    }
    const auto it = std::upper_bound(sigma_.begin(), sigma_.end(), sigma);
    const std::size_t i =
        std::min(static_cast<std::size_t>(it - sigma_.begin()), sigma_.size() - 1) - 1;
    const double f = (sigma - sigma_[i]) / std::max(sigma_[i + 1] - sigma_[i], 1e-300);
    const double c = c_[i] + f * (c_[i + 1] - c_[i]);
    p = point(c);
    tangent_and_curvature(derivative(c), K_ * (1 - c / L_), t, k);
  }

 private:
  Vec3d point(double c) const { return P_ + T_ * c + K_ * (c * c / 2 - c * c * c / (6 * L_)); }
  Vec3d derivative(double c) const { return T_ + K_ * (c - c * c / (2 * L_)); }
  Vec3d P_ = Vec3d::Zero(), T_ = Vec3d::UnitZ(), K_ = Vec3d::Zero();
  double L_ = 0;
  std::vector<double> c_, sigma_;
  Vec3d end_ = Vec3d::Zero(), direction_ = Vec3d::UnitZ();
};

// The path: the fitted polynomial by arc length, followed between two cut points c0 and c1 (its
// own arc length), where curvature fades hand over to straight lines without end on both sides.
// Arc length sigma on the path is measured from the cut point c0 (negative before it).
class SweepPath {
 public:
  SweepPath(PolynomialCurve curve, int samples = 4096) : curve_(std::move(curve)) {
    u_.resize(samples + 1);
    s_.resize(samples + 1);
    Vec3d prev = curve_.point(0);
    for (int i = 0; i <= samples; ++i) {
      u_[i] = static_cast<double>(i) / samples;
      const Vec3d p = curve_.point(u_[i]);
      s_[i] = i == 0 ? 0.0 : s_[i - 1] + (p - prev).norm();
      prev = p;
    }
    set_transitions(0, 0, curve_length(), 0);
  }
  /// The curve is followed on [c0, c1] of its arc length; before c0 a fade of length f0, after c1
  /// one of length f1 take its curvature to zero (f = 0: straight at once).
  void set_transitions(double c0, double f0, double c1, double f1) {
    c0_ = std::clamp(c0, 0.0, curve_length());
    c1_ = std::clamp(c1, c0_, curve_length());
    Vec3d p, t, k;
    curve_at(c0_, p, t, k);
    start_fade_ = Fade(p, -t, k, std::max(f0, 1e-9));
    curve_at(c1_, p, t, k);
    end_fade_ = Fade(p, t, k, std::max(f1, 1e-9));
  }
  const Fade& start_fade() const { return start_fade_; }
  const Fade& end_fade() const { return end_fade_; }
  double curve_length() const { return s_.back(); }
  /// The part of the curve followed, c1 - c0.
  double followed_length() const { return c1_ - c0_; }
  /// The curve's curvature (magnitude) at its arc length c.
  double curvature_at(double c) const {
    Vec3d p, t, k;
    curve_at(c, p, t, k);
    return k.norm();
  }

  /// Position, unit tangent and curvature vector (dT/ds) at path arc length sigma.
  void evaluate(double sigma, Vec3d& p, Vec3d& t, Vec3d& k) const {
    if (sigma <= 0) {
      start_fade_.evaluate(-sigma, p, t, k);
      t = -t;  // the fade runs outward, the path inward
      return;
    }
    if (sigma >= followed_length()) {
      end_fade_.evaluate(sigma - followed_length(), p, t, k);
      return;
    }
    curve_at(c0_ + sigma, p, t, k);
  }

 private:
  void curve_at(double c, Vec3d& p, Vec3d& t, Vec3d& k) const {
    const auto it = std::upper_bound(s_.begin(), s_.end(), c);
    const std::size_t i =
        std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - s_.begin(), 1)),
                 s_.size() - 1) -
        1;
    const double f = std::clamp((c - s_[i]) / std::max(s_[i + 1] - s_[i], 1e-300), 0.0, 1.0);
    const double u = u_[i] + f * (u_[i + 1] - u_[i]);
    p = curve_.point(u);
    tangent_and_curvature(curve_.first_derivative(u), curve_.second_derivative(u), t, k);
  }
  PolynomialCurve curve_;
  std::vector<double> u_, s_;
  double c0_ = 0, c1_ = 0;
  Fade start_fade_, end_fade_;
};

// How long a curvature fade must be for the display's turn to change no faster than
// `max_turn_accel` at speed v: the turn rate is v kappa, so fading kappa over L at speed v turns
// it at v² kappa / L per second. Scanning inward from the curve's end `from_end` (true: its end,
// false: its start), the shortest L whose starting curvature satisfies L >= v² kappa / a; at
// least `min_m`, at most `max_m`.
double fade_length(const SweepPath& path, bool from_end, double v, double max_turn_accel,
                   double min_m, double max_m) {
  const double len = path.curve_length();
  const int steps = 400;
  for (int i = 0; i <= steps; ++i) {
    const double L = max_m * i / steps;
    if (L < min_m) continue;
    const double c = from_end ? len - L : L;
    if (L >= v * v * path.curvature_at(std::clamp(c, 0.0, len)) / max_turn_accel) return L;
  }
  return max_m;
}

Vec2 rotate(const Vec2& p, double th) {
  const double c = std::cos(th), s = std::sin(th);
  return {c * p.x() + s * p.y(), -s * p.x() + c * p.y()};
}

using plan_stages::Sweep;
using plan_stages::SweepInputs;

// Where the plane at path arc length sigma cuts the model: the hull's vertices lie on both of
// its sides.
bool plane_cuts(const SweepPath& path, const std::vector<Vec3d>& hull_points, double sigma) {
  Vec3d p, t, k;
  path.evaluate(sigma, p, t, k);
  double lo = 1e300, hi = -1e300;
  for (const Vec3d& q : hull_points) {
    const double d = t.dot(q - p);
    lo = std::min(lo, d), hi = std::max(hi, d);
  }
  return lo < 0 && hi > 0;
}

// The lit part of a path and its station spacing.
struct LitSpan {
  double sa = 0, sb = 0;  // the first and last planes that cut the model (path arc length)
  double step = 0, speed = 0;
  std::size_t count = 0;  // lit stations
};

// The lit part is where the display shows content: from the first plane that cuts the model to
// the last (a, b, on the path followed by the curve with its transitions). Its stations are laid
// half a spacing before a, so at most one lit station at each end shows nothing. The transitions'
// lengths depend on the speed, the speed (for a given exposure) on b - a: two rounds settle it.
// Sets the path's transitions and the sweep's fade lengths.
LitSpan lit_span(const SweepInputs& in, SweepPath& path, int coarse_stations, Sweep& sw) {
  const PlanOptions& o = *in.options;
  const double curve_len = path.curve_length();
  LitSpan span;
  span.speed = o.exposure_s > 0 ? 0.0 : o.speed_m_s;
  auto cuts = [&](double sigma) { return plane_cuts(path, in.hull_points, sigma); };
  for (int round = 0; round < 3; ++round) {
    if (span.speed > 0) {
      const double max_fade = 0.45 * curve_len;
      const double f0 =
          fade_length(path, false, span.speed, o.max_turn_accel_rad_s2, o.fade_m, max_fade);
      const double f1 =
          fade_length(path, true, span.speed, o.max_turn_accel_rad_s2, o.fade_m, max_fade);
      path.set_transitions(f0, f0, curve_len - f1, f1);
    } else {
      path.set_transitions(o.fade_m, o.fade_m, curve_len - o.fade_m, o.fade_m);
    }
    sw.fade_start = path.start_fade().length();
    sw.fade_end = path.end_fade().length();
    // Beyond these the planes clear every vertex.
    const Fade &fs = path.start_fade(), &fe = path.end_fade();
    double beyond_start = 0, beyond_end = 0;
    for (const Vec3d& q : in.hull_points) {
      beyond_start = std::max(beyond_start, (q - fs.end()).dot(fs.direction()));
      beyond_end = std::max(beyond_end, (q - fe.end()).dot(fe.direction()));
    }
    const double lo = -(fs.length() + beyond_start + o.clearance_m);
    const double hi = path.followed_length() + fe.length() + beyond_end + o.clearance_m;
    const int grid = 400;  // then bisection: a plane that only grazes a corner may be missed
    const double h = (hi - lo) / grid;
    int first = -1, last = -1;
    for (int g = 0; g <= grid; ++g) {
      if (cuts(lo + g * h)) {
        if (first < 0) first = g;
        last = g;
      }
    }
    if (first < 0) throw InputError("no display plane along the path cuts the model");
    auto refine = [&](double out, double inside) {  // cuts(inside) holds, cuts(out) does not
      for (int it = 0; it < 40; ++it) {
        const double m = 0.5 * (out + inside);
        (cuts(m) ? inside : out) = m;
      }
      return inside;
    };
    span.sa = first > 0 ? refine(lo + (first - 1) * h, lo + first * h) : lo;
    span.sb = last < grid ? refine(lo + (last + 1) * h, lo + last * h) : hi;
    const double content = std::max(span.sb - span.sa, 1e-6);
    if (coarse_stations > 0) {
      // `coarse_stations` over the whole path, run-ups included, as the optimiser was tuned.
      span.count = static_cast<std::size_t>(
          std::max(8.0, std::round(coarse_stations * content / (content + 2 * o.run_up_m))));
      span.step = content / (static_cast<double>(span.count) - 1.5);
      span.speed = o.exposure_s > 0 ? content / o.exposure_s : o.speed_m_s;
    } else if (o.exposure_s > 0) {
      // Exactly exposure x fps frames; the last lit station lies on b.
      span.count = static_cast<std::size_t>(std::max(3L, std::lround(o.exposure_s * o.fps)));
      span.step = content / (static_cast<double>(span.count) - 1.5);
      span.speed = span.step * o.fps;
    } else {
      span.step = o.speed_m_s / o.fps;
      span.count = static_cast<std::size_t>(std::ceil(content / span.step + 1.5));
      break;  // the speed is given: the transitions do not change
    }
  }
  if (!(span.step > 0) || static_cast<double>(span.count) > 400000) {
    throw InputError("the sweep would have " + std::to_string(span.count) + " stations (speed " +
                     std::to_string(span.speed * 1000) + " mm/s at " + std::to_string(o.fps) +
                     " fps): raise the speed or lower the exposure");
  }
  return span;
}

// Stations on one grid: the run-up (at least run_up_m, unlit, for the robot to reach the speed),
// the lit ones, one interval more (the last frame is shown while the display covers it) and the
// run-out. The path follows the curve with its transitions all the way: curvature continuous, its
// rate bounded. Also how fast the display's turn changes at the lit speed: its angular velocity
// per unit speed is T x K, so its angular acceleration is v² |d(T x K)/ds|.
void lay_stations(const SweepPath& path, const LitSpan& span, double run_up_m, Sweep& sw) {
  const double step = span.step;
  const std::size_t k0 = static_cast<std::size_t>(std::ceil(run_up_m / step - 1e-9));
  const std::size_t n = k0 + span.count + 1 + k0;
  const double s_first = span.sa - 0.5 * step - static_cast<double>(k0) * step;
  sw.step = step;
  sw.speed = span.speed;
  sw.lit_first = k0;
  sw.lit_count = span.count;
  sw.run_up = static_cast<double>(k0) * step;
  sw.lit_length = static_cast<double>(span.count) * step;
  sw.length = static_cast<double>(n - 1) * step;
  sw.before = std::max(0.0, -(span.sa - 0.5 * step));
  sw.after = std::max(0.0, (span.sa - 0.5 * step + static_cast<double>(span.count) * step) -
                               path.followed_length());
  sw.s.resize(n);
  sw.origin.resize(n), sw.tangent.resize(n), sw.x_axis.resize(n), sw.y_axis.resize(n);
  sw.curvature.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sw.s[k] = static_cast<double>(k) * step;
    path.evaluate(s_first + sw.s[k], sw.origin[k], sw.tangent[k], sw.curvature[k]);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Vec3d w0 = sw.tangent[k].cross(sw.curvature[k]);
    const Vec3d w1 = sw.tangent[k + 1].cross(sw.curvature[k + 1]);
    sw.turn_accel = std::max(sw.turn_accel, span.speed * span.speed * (w1 - w0).norm() / step);
  }
}

// Rotation-minimising frame by double reflection (Wang et al. 2008), started from the OBB axis
// most across the path.
void rotation_minimising_frame(const Mat3d& obb_axes, Sweep& sw) {
  const std::size_t n = sw.s.size();
  const Vec3d& t0 = sw.tangent[0];
  Vec3d a = obb_axes.col(0);
  for (int c = 1; c < 3; ++c) {
    if (std::abs(obb_axes.col(c).dot(t0)) < std::abs(a.dot(t0))) a = obb_axes.col(c);
  }
  sw.x_axis[0] = (a - t0 * a.dot(t0)).normalized();
  sw.y_axis[0] = t0.cross(sw.x_axis[0]);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Vec3d v1 = sw.origin[k + 1] - sw.origin[k];
    const double c1 = v1.squaredNorm();
    Vec3d r = sw.x_axis[k], t = sw.tangent[k];
    if (c1 > 0) {
      r -= (2 / c1) * v1.dot(r) * v1;
      t -= (2 / c1) * v1.dot(t) * v1;
    }
    const Vec3d v2 = sw.tangent[k + 1] - t;
    const double c2 = v2.squaredNorm();
    if (c2 > 1e-30) r -= (2 / c2) * v2.dot(r) * v2;
    const Vec3d& tn = sw.tangent[k + 1];
    r = (r - tn * tn.dot(r)).normalized();
    sw.x_axis[k + 1] = r;
    sw.y_axis[k + 1] = tn.cross(r);
  }
}

// Cross-sections at every lit station (the display is dark elsewhere), as hulls in the
// stations' frames.
void cross_sections(const SweepInputs& in, Slicer& slicer, bool report, Sweep& sw) {
  const std::size_t n = sw.s.size();
  Contour& contour = *in.scratch;
  sw.hulls.assign(n, {});
  std::vector<Vec2> pts;
  for (std::size_t k = sw.lit_first; k < sw.lit_first + sw.lit_count; ++k) {
    if (k % 64 == 0 && report) in.report("cross-sections", static_cast<double>(k) / n);
    slicer.slice(Plane{sw.tangent[k], sw.tangent[k].dot(sw.origin[k])}, contour);
    if (contour.points.empty()) {
      ++sw.empty_lit;
      continue;
    }
    pts.clear();
    for (const Vec3d& p : contour.points) {
      const Vec3d d = p - sw.origin[k];
      pts.emplace_back(d.dot(sw.x_axis[k]), d.dot(sw.y_axis[k]));
    }
    sw.hulls[k] = convex_hull(pts);
  }
}

// With a camera: how the lit content is seen. A content point p of the station with tangent t
// (the display's z; its light leaves towards -z) is seen at the angle whose cosine is
// t . (p - c) / |p - c|. Over a convex cross-section the largest angle is on its outline, so the
// hull's points stand for it. Quick evaluations keep a degree's margin: their stations are
// sparse, and the frames between them may turn a little further.
void view_angles(const SweepInputs& in, double margin_rad, Sweep& sw) {
  sw.view_excess = sw.view_beyond = sw.view_max_angle = 0;
  if (!in.options->camera_model_m) return;
  const Vec3d& c = *in.options->camera_model_m;
  const double limit = in.options->max_view_angle_rad - margin_rad;
  std::size_t n = 0, beyond = 0;
  double excess = 0;
  for (std::size_t k = 0; k < sw.hulls.size(); ++k) {
    for (const Vec2& h : sw.hulls[k]) {
      const Vec3d p = sw.origin[k] + h.x() * sw.x_axis[k] + h.y() * sw.y_axis[k];
      const Vec3d v = p - c;
      const double cos_theta = sw.tangent[k].dot(v) / std::max(v.norm(), 1e-12);
      const double angle = std::acos(std::clamp(cos_theta, -1.0, 1.0));
      ++n;
      sw.view_max_angle = std::max(sw.view_max_angle, angle);
      if (angle > limit) ++beyond, excess += angle - limit;
    }
  }
  if (n == 0) return;
  sw.view_excess = excess / static_cast<double>(n);
  sw.view_beyond = static_cast<double>(beyond) / static_cast<double>(n);
}

// Where the display plane passes each point (and how often), over the lit part: from the first
// lit station to one interval past the last. `at` and `t` hold the first pass's place (RMF
// coordinates) and path fraction.
void point_passes(const SweepInputs& in, const std::vector<Vec3d>& points, bool report,
                  const Sweep& sw, std::vector<Vec2>& at, std::vector<int>& crossings,
                  std::vector<double>& t_at) {
  const std::size_t nv = points.size(), n = sw.s.size(), k0 = sw.lit_first;
  at.assign(nv, Vec2::Zero());
  t_at.assign(nv, 0.0);
  crossings.assign(nv, 0);
  std::vector<double> prev(nv);
  for (std::size_t k = k0; k <= k0 + sw.lit_count; ++k) {
    if (k % 64 == 0 && report) in.report("coverage", static_cast<double>(k) / n);
    const Vec3d& t = sw.tangent[k];
    const double off = t.dot(sw.origin[k]);
    for (std::size_t v = 0; v < nv; ++v) {
      const double d = t.dot(points[v]) - off;
      if (k > k0 && (prev[v] >= 0) != (d >= 0)) {
        if (crossings[v]++ == 0) {
          const double lam = prev[v] / (prev[v] - d);
          const Vec3d& q = points[v];
          const Vec2 a((q - sw.origin[k - 1]).dot(sw.x_axis[k - 1]),
                       (q - sw.origin[k - 1]).dot(sw.y_axis[k - 1]));
          const Vec2 b((q - sw.origin[k]).dot(sw.x_axis[k]), (q - sw.origin[k]).dot(sw.y_axis[k]));
          at[v] = (1 - lam) * a + lam * b;
          t_at[v] = ((1 - lam) * sw.s[k - 1] + lam * sw.s[k]) / sw.length;
        }
      }
      prev[v] = d;
    }
  }
}

// Fold check: the lit content of each station must lie behind the next plane, and the next
// station's ahead of this one; the planes' crossing line must clear the light by the safety
// distance wherever the path bends (a test that does not depend on the station spacing, so quick
// evaluations on coarse stations judge folds as the frame spacing will); and the turn may not
// change faster than the limit (the transitions keep to it; a tight polynomial may not), a fifth
// over allowed for the fades' approximation of a clothoid.
void check_folds(const PlanOptions& o, Sweep& sw) {
  const std::size_t n = sw.s.size();
  sw.valid = true;
  // The lit content of a station: its cross-section's hull, in 3D (a half-space holds the whole
  // cross-section exactly when it holds the hull).
  auto content = [&](std::size_t k, std::vector<Vec3d>& q) {
    q.clear();
    for (const Vec2& h : sw.hulls[k])
      q.push_back(sw.origin[k] + h.x() * sw.x_axis[k] + h.y() * sw.y_axis[k]);
  };
  std::vector<Vec3d> q;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (sw.hulls[k].size() >= 1) {
      content(k, q);
      for (const Vec3d& c : q) {
        if (sw.tangent[k + 1].dot(c - sw.origin[k + 1]) >= 0) sw.valid = false;
      }
      const double kappa = sw.curvature[k].norm();
      if (kappa > 0) {
        const Vec3d normal = sw.curvature[k] / kappa;
        double reach = 0;
        for (const Vec3d& c : q) reach = std::max(reach, (c - sw.origin[k]).dot(normal));
        const double margin = 1 / kappa - reach;
        if (1 / kappa < sw.min_radius) sw.min_radius = 1 / kappa;
        if (margin < sw.margin) sw.margin = margin, sw.half_extent = reach;
      }
    }
    if (sw.hulls[k + 1].size() >= 1) {
      content(k + 1, q);
      for (const Vec3d& c : q) {
        if (sw.tangent[k].dot(c - sw.origin[k]) <= 0) sw.valid = false;
      }
    }
  }
  if (sw.margin < o.fold_safety_m) sw.valid = false;
  if (sw.turn_accel > 1.2 * o.max_turn_accel_rad_s2) sw.valid = false;
}

// A_c: the smallest rectangle holding the cross-sections and the swept vertices, the display
// turned at `rate` over the path (by rate (t - 1/2) at path fraction t; 0: not turned).
std::vector<Vec2> swept_hull(const Sweep& sw, double rate) {
  std::vector<Vec2> pts;
  for (std::size_t k = 0; k < sw.hulls.size(); ++k) {
    if (rate == 0) {
      pts.insert(pts.end(), sw.hulls[k].begin(), sw.hulls[k].end());
      continue;
    }
    const double th = rate * (sw.s[k] / sw.length - 0.5);
    const double c = std::cos(th), sn = std::sin(th);  // once per station, not per point
    for (const Vec2& p : sw.hulls[k])
      pts.emplace_back(c * p.x() + sn * p.y(), -sn * p.x() + c * p.y());
  }
  for (std::size_t v = 0; v < sw.crossings.size(); ++v) {
    if (sw.crossings[v] == 0) continue;
    pts.push_back(rate == 0 ? sw.vertex_at[v]
                            : rotate(sw.vertex_at[v], rate * (sw.vertex_t[v] - 0.5)));
  }
  return convex_hull(std::move(pts));
}

}  // namespace

Mesh scaled_model(const Mesh& model, double scale) {
  Mesh m = model;
  for (Vec3d& p : m.positions) p *= scale;
  return m;
}

namespace plan_stages {

void check_plan_options(const PlanOptions& o) {
  if (!(o.size_m > 0.001 && o.size_m <= 10)) {
    throw InputError("model size " + std::to_string(o.size_m * 1000) +
                     " mm is out of range: give --size between 1 and 10000 mm");
  }
  if (!(o.fps > 0 && o.fps <= 1000)) {
    throw InputError("frame rate " + std::to_string(o.fps) + " is out of range (0, 1000] Hz");
  }
  if (!(o.exposure_s > 0) && !(o.speed_m_s > 0 && o.speed_m_s <= 5)) {
    throw InputError("display speed " + std::to_string(o.speed_m_s * 1000) +
                     " mm/s is out of range: give --speed between 0 and 5000 mm/s");
  }
  if (o.exposure_s < 0 || !std::isfinite(o.exposure_s)) {
    throw InputError("exposure must be a positive number of seconds");
  }
  if (!(o.display.width_m > 0 && o.display.height_m > 0)) {
    throw InputError("the display has no active area: give its size");
  }
  if (o.degree < 1 || o.degree > 12) {
    throw InputError("curve degree " + std::to_string(o.degree) + " is out of range 1..12");
  }
  if (!std::isnan(o.heading_rad) && !std::isfinite(o.heading_rad)) {
    throw InputError("the model's heading must be a finite angle (or automatic)");
  }
  if (!(o.model_up.allFinite() && o.model_up.norm() > 1e-9)) {
    throw InputError("the model's up axis must be a non-zero direction");
  }
  if (o.refine_evaluations < 0 || (o.refine_evaluations > 0 && o.refine_stations < 8)) {
    throw InputError("the path's refinement needs at least 8 stations and a non-negative budget");
  }
  if (!(o.max_view_angle_rad > 0 && o.max_view_angle_rad < kPi / 2)) {
    throw InputError(
        "the largest viewing angle must be between 0 and 90 degrees (--max-view-angle)");
  }
  if (o.camera_model_m && !o.camera_model_m->allFinite()) {
    throw InputError("the camera's position must be finite");
  }
}

Mesh place_model(const Mesh& model, const PlanOptions& o, Plan& plan) {
  const OBB raw_box = obb_of_mesh(model, o.covariance);
  const double longest = 2 * raw_box.half_extent.x();
  if (!(longest > 0)) throw InputError("the model has no extent: all its vertices coincide");
  plan.scale = o.size_m / longest;
  Mesh mesh = scaled_model(model, plan.scale);
  plan.obb = obb_of_mesh(mesh, o.covariance);
  // The model's up axis to the base's +z (the smallest turn), its OBB centre to the requested
  // position; the heading about the vertical comes once the path is known (head_toward_robot).
  plan.T_base_model = Pose::Identity();
  plan.T_base_model.linear() =
      Eigen::Quaterniond::FromTwoVectors(o.model_up.normalized(), Vec3d::UnitZ())
          .toRotationMatrix();
  plan.T_base_model.translation() =
      o.model_position_m - plan.T_base_model.linear() * plan.obb.center;
  return mesh;
}

std::vector<Vec3d> skeleton_and_backbone(const Mesh& mesh, const PlanOptions& o, Plan& plan,
                                         const Report& report) {
  const auto t_skel = Clock::now();
  report("skeleton proxy", 0);
  plan.proxy = make_skeleton_proxy(mesh, o.proxy);
  plan.notes = plan.proxy.actions;
  plan.skeleton = mean_curvature_skeleton(plan.proxy, mesh, o.skeleton,
                                          [&](double f) { report("skeleton", f); });
  plan.skeleton_seconds = seconds_since(t_skel);
  report("backbone", 0);
  const Vec3d axis = plan.obb.major_axis();
  plan.branches = make_branch_graph(plan.skeleton);
  plan.backbone = extract_backbone(plan.branches, plan.skeleton, axis, o.backbone);
  if (!plan.branches.cycle_breaks.empty()) {
    plan.notes.push_back("the skeleton has " + std::to_string(plan.branches.cycle_breaks.size()) +
                         " cycle(s): broken at their lightest branch (maximum spanning tree)");
  }
  std::vector<Vec3d> points = plan.backbone.points;
  double length = 0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  if (points.size() < 2 || length < 0.05 * o.size_m) {
    plan.notes.push_back(
        "the backbone is too short to follow: a straight sweep along the OBB's "
        "major axis is planned");
    points = {plan.obb.center - plan.obb.half_extent.x() * axis,
              plan.obb.center + plan.obb.half_extent.x() * axis};
  }
  return points;
}

double path_cost(const Sweep& sw) {
  if (!sw.valid) return std::numeric_limits<double>::infinity();
  if (sw.fit_fraction > 0)
    return sw.fit_fraction <= 1 ? sw.length + sw.kinetic_penalty : 1000 + sw.fit_fraction;
  if (sw.view_excess > 0) return 1000 + sw.view_excess;
  return sw.area;
}

Sweep evaluate_curve(const SweepInputs& in, const PolynomialCurve& curve, int coarse_stations,
                     bool on_model) {
  Sweep sw;
  sw.degree = curve.degree();
  sw.curve = curve;
  SweepPath path(sw.curve);
  const LitSpan span = lit_span(in, path, coarse_stations, sw);
  lay_stations(path, span, in.options->run_up_m, sw);
  rotation_minimising_frame(in.obb_axes, sw);
  const bool full = coarse_stations == 0;
  cross_sections(in, coarse_stations > 0 && !on_model ? *in.proxy_slicer : *in.model_slicer, full,
                 sw);
  // Where the plane passes the vertices: not for quick evaluations, which judge a path by its
  // cross-sections alone.
  if (full || on_model) {
    point_passes(in, in.mesh->positions, full, sw, sw.vertex_at, sw.crossings, sw.vertex_t);
  } else {
    const std::size_t nv = in.mesh->positions.size();
    sw.vertex_at.assign(nv, Vec2::Zero());
    sw.vertex_t.assign(nv, 0.0);
    sw.crossings.assign(nv, 0);
  }
  if (full) point_passes(in, in.samples, false, sw, sw.sample_at, sw.sample_crossings, sw.sample_t);
  // A_c of this path (the twist and the display's centre are chosen for the winner only).
  sw.area = min_rect_area(swept_hull(sw, 0.0));
  if (in.options->kinetic) sw.fit_fraction = fit_fraction(swept_hull(sw, 0.0), in.options->display);
  check_folds(*in.options, sw);
  view_angles(in, full ? 0.0 : kPi / 180, sw);
  return sw;
}

Candidates candidate_paths(const SweepInputs& in, const Plan& plan,
                           const std::vector<Vec3d>& backbone_points) {
  // The valid one that needs the smallest display wins (the straight sweep's cross-sections lie
  // inside the model's projection along the axis, so gamma never exceeds 1).
  std::vector<std::pair<std::string, std::vector<Vec3d>>> sources;
  sources.emplace_back("backbone", backbone_points);
  const std::vector<Vec3d> longest_pts =
      path_points(plan.backbone.longest, plan.branches, plan.skeleton);
  if (longest_pts.size() >= 2 && longest_pts != plan.backbone.points) {
    sources.emplace_back("longest path", longest_pts);
  }
  const Vec3d axis = plan.obb.major_axis();
  const std::vector<Vec3d> straight = {plan.obb.center - plan.obb.half_extent.x() * axis,
                                       plan.obb.center + plan.obb.half_extent.x() * axis};
  Candidates c;
  bool have = false;
  const bool kinetic = in.options->kinetic;
  auto consider = [&](Sweep cand) {
    ++c.tried;
    if (!cand.valid) ++c.folded;
    if (cand.valid) {
      c.ranked.emplace_back(cand.label, cand.curve);
      c.cost.push_back(path_cost(cand));
    }
    const bool better = !have || (cand.valid && !c.best.valid) ||
                        (cand.valid == c.best.valid &&
                         (cand.valid ? path_cost(cand) < path_cost(c.best) * (1 - 1e-9)
                                     : cand.area < c.best.area * (1 - 1e-9)));
    if (better) {
      c.best = std::move(cand);
      have = true;
    }
  };
  // With a camera the path runs away from it: the display's screen (its light) faces it.
  const std::optional<Vec3d>& camera = in.options->camera_model_m;
  auto attempt = [&](std::vector<Vec3d> points, int degree, std::string label) {
    if (camera && (points.back() - points.front()).dot(plan.obb.center - *camera) < 0)
      std::reverse(points.begin(), points.end());
    Sweep cand = evaluate_curve(in, PolynomialCurve::fit(points, degree), kCoarseStations);
    cand.label = std::move(label);
    consider(std::move(cand));
  };
  if (kinetic) {
    // Straight sweeps along each of the OBB's axes, over the model's extent along it: the
    // shortest whose cross-sections fit the display wins (path_cost), a level one before a steep
    // one (the camera looks along the sweep: along a steep one it would look down on the model).
    const char* names[3] = {"major", "middle", "minor"};
    const Vec3d up = in.options->model_up.normalized();
    for (int k = 0; k < 3; ++k) {
      const Vec3d d = plan.obb.axes.col(k);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec3d& p : in.hull_points) {
        lo = std::min(lo, (p - plan.obb.center).dot(d));
        hi = std::max(hi, (p - plan.obb.center).dot(d));
      }
      const bool steep = std::abs(d.dot(up)) > std::cos(kPi / 4);
      std::vector<Vec3d> ends = {plan.obb.center + lo * d, plan.obb.center + hi * d};
      if (camera && (ends[1] - ends[0]).dot(plan.obb.center - *camera) < 0)  // away from it
        std::swap(ends[0], ends[1]);
      Sweep cand = evaluate_curve(in, PolynomialCurve::fit(ends, 1), kCoarseStations);
      cand.label = std::string("straight, along the OBB's ") + names[k] + " axis" +
                   (steep ? " (steep)" : "");
      if (steep) cand.kinetic_penalty = 100;
      consider(std::move(cand));
    }
    return c;
  }
  for (auto& [name, pts] : sources) {
    for (int d = 1; d <= in.options->degree; ++d)
      attempt(pts, d, name + ", degree " + std::to_string(d));
  }
  attempt(straight, 1, "straight, along the OBB's major axis");
  if (camera) {
    // Straight sweeps turned from the major axis towards the camera's line of sight to the
    // model: along it the display faces the camera everywhere.
    Vec3d sight = (plan.obb.center - *camera).normalized();
    const Vec3d a = axis.dot(sight) >= 0 ? axis : Vec3d(-axis);
    const double angle = std::acos(std::clamp(a.dot(sight), -1.0, 1.0));
    const Vec3d turn_axis = a.cross(sight);
    for (int k = 1; k <= 4 && angle > 1e-3 && turn_axis.norm() > 1e-9; ++k) {
      const Vec3d d = Eigen::AngleAxisd(angle * k / 4, turn_axis.normalized()) * a;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const Vec3d& p : in.hull_points) {
        lo = std::min(lo, (p - plan.obb.center).dot(d));
        hi = std::max(hi, (p - plan.obb.center).dot(d));
      }
      attempt({plan.obb.center + lo * d, plan.obb.center + hi * d}, 1,
              "straight, turned " +
                  std::to_string(static_cast<int>(std::lround(angle * k / 4 * 180 / kPi))) +
                  " degrees towards the camera");
    }
  }
  return c;
}

namespace {

// The optimiser's starts: the three best valid candidates, and the straight sweep.
std::vector<std::size_t> optimiser_starts(const Candidates& c) {
  auto straight = [&](std::size_t i) { return c.ranked[i].first.rfind("straight, along", 0) == 0; };
  std::vector<std::size_t> starts(c.ranked.size());
  for (std::size_t i = 0; i < starts.size(); ++i) starts[i] = i;
  std::stable_sort(starts.begin(), starts.end(),
                   [&](std::size_t x, std::size_t y) { return c.cost[x] < c.cost[y]; });
  std::vector<std::size_t> straight_start;
  for (std::size_t i : starts) {
    if (straight(i)) straight_start.push_back(i);
  }
  starts.erase(std::remove_if(starts.begin(), starts.end(), straight), starts.end());
  if (starts.size() > 3) starts.resize(3);
  starts.insert(starts.end(), straight_start.begin(), straight_start.end());
  return starts;
}

// A path's cost for people: its display area, or that it shows content beyond the viewing-angle
// limit (path_cost).
std::string cost_text(double cost) {
  return cost >= 1000 ? std::string("(beyond the viewing-angle limit)")
                      : std::to_string(cost * 1e6) + " mm2";
}

PolynomialCurve through(const std::vector<Vec3d>& ctrl) {
  return PolynomialCurve::fit(ctrl, static_cast<int>(ctrl.size()) - 1);
}

constexpr double kRefineFullBudgetTriangles = 10000;

// The coarse search judges paths by the proxy's cross-sections at 80 stations, which miss a
// little of the model (on the dragon, 2% of A_c). Refine its result on the model itself, by its
// cross-sections and where the display passes each vertex (which does not depend on the station
// spacing, so A_c comes out as at the frame spacing), with small steps. Returns the refined
// control points (empty when it did not help) and A_c after over before.
std::vector<Vec3d> refine_on_model(const SweepInputs& in, const OBB& obb,
                                   const std::vector<Vec3d>& start, double& gain,
                                   std::string& note) {
  const PlanOptions& o = *in.options;
  std::vector<Vec3d> refined = start;
  auto fine_cost = [&](const std::vector<Vec3d>& c) {
    return path_cost(evaluate_curve(in, through(c), o.refine_stations, true));
  };
  double fine = fine_cost(refined);
  const double first = fine;
  const Vec3d dirs[3] = {obb.axes.col(1), obb.axes.col(2), obb.axes.col(0)};
  // An evaluation costs in proportion to the model's triangles: above 10,000 the budget shrinks
  // with them (down to 80), so that a large model's plan stays within its time (the 52k dragon
  // gets 80, as before the budget grew: 3.9 s).
  const double triangles = static_cast<double>(in.mesh->triangles.size());
  const int budget =
      std::max(std::min(80, o.refine_evaluations),
               static_cast<int>(o.refine_evaluations *
                                std::min(1.0, kRefineFullBudgetTriangles / triangles)));
  const int used = pattern_search(
      refined, fine, dirs, 0.02 * o.size_m, 0.001 * o.size_m, budget, fine_cost,
      [&](int u) { in.report("refining", std::min(1.0, static_cast<double>(u) / budget)); });
  gain = 1;
  if (!(std::isfinite(first) && fine < first)) return {};
  // The search may have pushed the path to where it folds between the refinement's stations but
  // not at the frame spacing's: then back off toward the start, to the last point that does not
  // fold at the frame spacing (bisection; the start itself is judged later, as any candidate).
  int backed = 0;
  if (!evaluate_curve(in, through(refined), 0).valid) {
    double lo = 0, hi = 1;
    for (int k = 0; k < 5; ++k, ++backed) {
      const double t = 0.5 * (lo + hi);
      std::vector<Vec3d> mid(start.size());
      for (std::size_t i = 0; i < mid.size(); ++i) mid[i] = start[i] + t * (refined[i] - start[i]);
      (evaluate_curve(in, through(mid), 0).valid ? lo : hi) = t;
    }
    if (lo == 0) return {};
    for (std::size_t i = 0; i < refined.size(); ++i)
      refined[i] = start[i] + lo * (refined[i] - start[i]);
    fine = fine_cost(refined);
    if (!(fine < first)) return {};
  }
  gain = fine / first;
  note = "refined on the model (" + std::to_string(used) + " evaluations" +
         (backed ? ", backed off where it folded at the frame spacing" : "") + "): display area " +
         cost_text(first) + " -> " + cost_text(fine);
  return refined;
}

}  // namespace

void optimise_path(const SweepInputs& in, const OBB& obb, Candidates& c,
                   std::vector<std::string>& notes) {
  // A cubic through four control points (taken on a candidate curve) is moved across the major
  // axis, coordinate by coordinate with a shrinking step, to reduce the display area A_c on
  // coarsely spaced stations (pattern search). It starts from the three best valid candidates and
  // the straight sweep, since the area has local minima.
  const PlanOptions& o = *in.options;
  in.report("optimising", 0);
  const Vec3d across[2] = {obb.axes.col(1), obb.axes.col(2)};
  auto cost = [&](const std::vector<Vec3d>& ctrl) {
    return path_cost(evaluate_curve(in, through(ctrl), kCoarseStations));
  };
  const std::vector<std::size_t> starts = optimiser_starts(c);
  const int budget = o.optimize_evaluations;
  int evaluations = 0, done_starts = 0;
  double best_area = std::numeric_limits<double>::infinity();
  std::vector<Vec3d> best_ctrl;
  for (std::size_t start : starts) {
    const int nc = o.optimize_control_points;
    std::vector<Vec3d> ctrl(static_cast<std::size_t>(nc));
    for (int i = 0; i < nc; ++i)
      ctrl[static_cast<std::size_t>(i)] = c.ranked[start].second.point(i / (nc - 1.0));
    double best = cost(ctrl);
    const int used = pattern_search(
        ctrl, best, across, 0.1 * o.size_m, 0.004 * o.size_m, budget, cost, [&](int u) {
          in.report("optimising",
                    std::min(1.0, (done_starts + static_cast<double>(u) / budget) / starts.size()));
        });
    evaluations += used;
    ++done_starts;
    if (best < best_area) best_area = best, best_ctrl = ctrl;
  }
  std::vector<Vec3d> refined;
  std::string refine_note;
  double refined_gain = 1;
  if (!best_ctrl.empty() && o.refine_evaluations > 0)
    refined = refine_on_model(in, obb, best_ctrl, refined_gain, refine_note);
  if (best_ctrl.empty() || !(best_area < path_cost(c.best))) return;
  notes.push_back("optimised the path across the major axis from " + std::to_string(starts.size()) +
                  " starts (" + std::to_string(evaluations) + " evaluations): display area " +
                  cost_text(path_cost(c.best)) + " -> " + cost_text(best_area));
  c.ranked.emplace_back("optimised curve", through(best_ctrl));
  c.cost.push_back(best_area);
  // Tried first; should it fold at the frame spacing, the coarse optimum is next.
  if (!refined.empty()) {
    notes.push_back(refine_note);
    c.ranked.emplace_back("refined curve", through(refined));
    c.cost.push_back(best_area * refined_gain);
  }
}

Sweep choose_at_frame_spacing(const SweepInputs& in, const Candidates& c, double linear_area_m2,
                              std::vector<std::string>& notes) {
  std::vector<std::size_t> order(c.ranked.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return c.cost[a] < c.cost[b]; });
  for (std::size_t i : order) {
    Sweep full = evaluate_curve(in, c.ranked[i].second, 0);
    if (!full.valid) {
      notes.push_back(c.ranked[i].first + " folds at the frame spacing: next candidate");
      continue;
    }
    // With a camera, a path within the viewing-angle limit may need more display than the
    // straight sweep along the major axis: that is the trade.
    const bool view_trade = in.options->camera_model_m && full.view_excess == 0;
    if (!view_trade && full.area > linear_area_m2 * (1 + 1e-9) &&
        c.ranked[i].first.rfind("straight", 0) != 0) {
      notes.push_back(c.ranked[i].first +
                      " needs more display than the straight sweep at the frame spacing: "
                      "next candidate");
      continue;
    }
    full.label = c.ranked[i].first;
    return full;
  }
  return evaluate_curve(in, c.best.curve, 0);
}

Twist fit_twist(const Sweep& sw, const PlanOptions& o, std::vector<std::string>& notes) {
  // A slowly varying twist (beyond a constant one): the display turns about the path at a
  // constant rate when that shrinks the display area by more than 1% (the cross-sections of a
  // model that turns along its length stay aligned). The planes, and so folds, do not change.
  Twist twist;
  std::vector<Vec2> hull_all = swept_hull(sw, 0.0);
  twist.area = min_rect_area(hull_all);
  if (o.optimize_twist && o.twist_rate && !o.kinetic) {
    auto area_at = [&](double r) { return min_rect_area(swept_hull(sw, r)); };
    // Rates up to 90 degrees over the path: a grid of 5 degrees, then refined.
    const double best_rate = minimise_on(-kPi / 2, kPi / 2, 36, area_at);
    const double best_area = area_at(best_rate);
    if (best_area < 0.99 * twist.area) {
      notes.push_back("the display turns by " + std::to_string(best_rate * 180 / kPi) +
                      " degrees along the path (display area " + std::to_string(twist.area * 1e6) +
                      " -> " + std::to_string(best_area * 1e6) + " mm2)");
      twist.rate = best_rate;
      twist.area = best_area;
      hull_all = swept_hull(sw, twist.rate);
    }
  }
  // The constant part: the display's best fit, and the content centred on it.
  if (o.optimize_twist) twist.twist0 = best_fit_turn(hull_all, o.display);
  twist.center = rect_at(hull_all, twist.twist0).center;
  return twist;
}

std::vector<Station> twisted_stations(const Sweep& sw, const Twist& twist) {
  std::vector<Station> stations(sw.s.size());
  for (std::size_t k = 0; k < sw.s.size(); ++k) {
    Station& st = stations[k];
    st.s = sw.s[k];
    st.lit = k >= sw.lit_first && k < sw.lit_first + sw.lit_count;
    const double th = twist.at(sw.s[k] / sw.length);
    const double c = std::cos(th), s = std::sin(th);
    const Vec3d X = c * sw.x_axis[k] + s * sw.y_axis[k];
    const Vec3d Y = -s * sw.x_axis[k] + c * sw.y_axis[k];
    Mat3d R;
    R.col(0) = X, R.col(1) = Y, R.col(2) = sw.tangent[k];
    st.T_model_display = Pose::Identity();
    st.T_model_display.linear() = R;
    st.T_model_display.translation() = sw.origin[k] + twist.center.x() * X + twist.center.y() * Y;
  }
  return stations;
}

void head_toward_robot(const PlanOptions& o, Plan& plan) {
  // The chord from the first lit station to the last, projected on the floor, points from the
  // model to the base axis. The sweep in the model frame is unchanged.
  const Mat3d R_up = plan.T_base_model.linear();
  double heading = o.heading_rad;
  if (std::isnan(heading)) {
    Vec3d first = Vec3d::Zero(), last = Vec3d::Zero();
    bool any = false;
    for (const Station& st : plan.stations) {
      if (!st.lit) continue;
      if (!any) first = st.T_model_display.translation();
      last = st.T_model_display.translation();
      any = true;
    }
    const Vec3d chord = R_up * (last - first);
    const Eigen::Vector2d toward_base = -o.model_position_m.head<2>();
    heading = 0;
    if (chord.head<2>().norm() > 0.2 * chord.norm() && toward_base.norm() > 1e-6) {
      heading = std::atan2(toward_base.y(), toward_base.x()) - std::atan2(chord.y(), chord.x());
      heading = std::remainder(heading, 2 * kPi);
      plan.notes.push_back("turned by " + std::to_string(heading * 180 / kPi) +
                           " degrees about the vertical so the display heads toward the "
                           "robot's base (plan --heading to choose)");
    }
  }
  plan.heading_rad = heading;
  plan.T_base_model.linear() = Eigen::AngleAxisd(heading, Vec3d::UnitZ()).toRotationMatrix() * R_up;
  plan.T_base_model.translation() =
      o.model_position_m - plan.T_base_model.linear() * plan.obb.center;
}

void coverage_figures(const Sweep& sw, const Twist& twist, const PlanOptions& o, Plan& plan) {
  const double W = o.display.width_m, H = o.display.height_m;
  std::vector<Vec2> all;
  for (std::size_t k = 0; k < sw.hulls.size(); ++k) {
    for (const Vec2& p : sw.hulls[k])
      all.push_back(rotate(p, twist.at(sw.s[k] / sw.length)) - twist.center);
  }
  // The share of points swept inside the display rectangle and of those passed more than once.
  struct Shares {
    double covered = 0, multiple = 0;
  };
  const auto shares = [&](const std::vector<Vec2>& at, const std::vector<int>& crossings,
                          const std::vector<double>& t, bool hull) {
    std::size_t covered = 0, multiple = 0;
    for (std::size_t v = 0; v < crossings.size(); ++v) {
      if (crossings[v] > 1) ++multiple;
      if (crossings[v] == 0) continue;
      const Vec2 p = rotate(at[v], twist.at(t[v])) - twist.center;
      if (hull) all.push_back(p);
      if (std::abs(p.x()) <= 0.5 * W * (1 + 1e-9) && std::abs(p.y()) <= 0.5 * H * (1 + 1e-9))
        ++covered;
    }
    const double n = std::max<double>(1, static_cast<double>(crossings.size()));
    return Shares{static_cast<double>(covered) / n, static_cast<double>(multiple) / n};
  };
  const Shares vertices = shares(sw.vertex_at, sw.crossings, sw.vertex_t, true);
  plan.vertex_coverage = vertices.covered;
  if (sw.sample_crossings.empty()) {  // no samples (a mesh of zero area): the vertices' figures
    plan.coverage = vertices.covered;
    plan.multiply_swept = vertices.multiple;
  } else {
    const Shares surface = shares(sw.sample_at, sw.sample_crossings, sw.sample_t, false);
    plan.coverage = surface.covered;
    plan.multiply_swept = surface.multiple;
  }
  const std::vector<Vec2> hull = convex_hull(all);
  const Rect used = rect_at(hull, 0.0);
  plan.content_extent_m = Vec2(used.width, used.height);
  plan.needed_display_fraction = std::max(used.width / W, used.height / H);
  plan.fits_display = plan.needed_display_fraction <= 1 + 1e-9;
  plan.largest_size_m = o.size_m / plan.needed_display_fraction;
  if (!plan.fits_display) {
    plan.notes.push_back(
        "the cross-sections need " +
        std::to_string(static_cast<int>(std::ceil(plan.needed_display_fraction * 100))) +
        "% of the display's width or height: the largest model size that fits this path is " +
        std::to_string(plan.largest_size_m * 1000) + " mm");
  }
  plan.display_area_curved_m2 = std::min(twist.area, used.width * used.height);
  plan.obb_face_area_m2 = plan.obb.face_area();
  plan.gamma = plan.display_area_curved_m2 / plan.display_area_linear_m2;
}

}  // namespace plan_stages

// The paper's pipeline (§3.2), stage by stage (plan_stages.hpp).
Plan plan_sweep(const Mesh& model, const PlanOptions& o, const PlanProgress& progress) {
  using namespace plan_stages;
  const auto t_start = Clock::now();
  const Report report = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  check_plan_options(o);
  check_mesh(model, "the model");
  Plan plan;
  plan.display = o.display;
  plan.fps = o.fps;
  plan.covariance = o.covariance;
  plan.run_up_m = o.run_up_m;

  report("placing", 0);
  const Mesh mesh = place_model(model, o, plan);
  const std::vector<Vec3d> backbone_points = skeleton_and_backbone(mesh, o, plan, report);

  // Quick evaluations (the candidates and the optimiser) slice the skeleton's proxy: the same
  // shape within the decimation's error, in a few thousand triangles. The chosen path is then
  // evaluated and checked on the model itself.
  Slicer slicer(mesh);
  Slicer proxy_slicer(plan.proxy.mesh);
  plan.proxy.mesh = Mesh{};
  Contour scratch;
  SweepInputs in;
  in.options = &o;
  in.mesh = &mesh;
  in.model_slicer = &slicer;
  in.proxy_slicer = &proxy_slicer;
  // The model's convex hull: whether a plane cuts the model is decided by its vertices alone.
  in.hull_points = convex_hull_vertices(mesh.positions);
  in.samples = surface_samples(mesh, kCoverageSamples);
  in.obb_axes = plan.obb.axes;
  in.report = report;
  in.scratch = &scratch;

  Candidates candidates = candidate_paths(in, plan, backbone_points);
  plan.notes.push_back(
      "path: " + candidates.best.label +
      (o.kinetic ? " (kinetic: the shortest straight sweep that fits the display, of "
                 : " (the smallest display of ") +
      std::to_string(candidates.tried) + " candidate paths" +
      (candidates.folded ? ", " + std::to_string(candidates.folded) + " of which fold"
                         : std::string()) +
      ")");
  if (o.optimize_path && o.degree >= 2 && !o.kinetic)
    optimise_path(in, plan.obb, candidates, plan.notes);

  // The candidates were compared on coarse stations: the best at the frame spacing, unless it
  // folds there or needs more display than the straight sweep along the OBB axis (A_OBB: the
  // model's projection along it), so gamma never exceeds 1.
  std::vector<Vec2> projected;
  projected.reserve(mesh.positions.size());
  for (const Vec3d& p : mesh.positions)
    projected.emplace_back(p.dot(plan.obb.axes.col(1)), p.dot(plan.obb.axes.col(2)));
  plan.display_area_linear_m2 = min_rect_area(convex_hull(projected));
  const Sweep sw = choose_at_frame_spacing(in, candidates, plan.display_area_linear_m2, plan.notes);

  report("evaluating", 0);
  plan.speed_m_s = sw.speed;
  plan.curve = sw.curve;
  plan.degree_used = sw.degree;
  plan.extend_start_m = sw.before;
  plan.extend_end_m = sw.after;
  plan.path_length_m = sw.length;
  plan.lit_length_m = sw.lit_length;
  plan.sweep_valid = sw.valid;
  plan.min_radius_m = sw.min_radius;
  plan.lit_half_extent_m = sw.half_extent;
  plan.fold_margin_m = sw.margin;
  plan.station_spacing_m = sw.step;
  plan.empty_lit_stations = sw.empty_lit;
  plan.lit_stations = sw.lit_count;
  plan.max_turn_accel_rad_s2 = sw.turn_accel;
  plan.transition_start_m = sw.fade_start;
  plan.transition_end_m = sw.fade_end;
  if (o.camera_model_m) {
    plan.view_angle_limit_deg = o.max_view_angle_rad * 180 / kPi;
    plan.max_view_angle_deg = sw.view_max_angle * 180 / kPi;
    plan.beyond_view_fraction = sw.view_beyond;
  }

  const Twist twist = fit_twist(sw, o, plan.notes);
  plan.twist_rad = twist.at(0.5);
  plan.twist_rate_rad = twist.rate;
  plan.stations = twisted_stations(sw, twist);
  head_toward_robot(o, plan);
  coverage_figures(sw, twist, o, plan);
  plan.seconds = seconds_since(t_start);
  report("done", 1);
  return plan;
}

}  // namespace lightpaint
