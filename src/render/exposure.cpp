#include "lightpaint/render/exposure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "lightpaint/core/aabb.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/render/model_view.hpp"
#include "lightpaint/render/triangle_tree.hpp"

namespace lightpaint {

namespace {

constexpr double kNear = 0.001;  // m: light closer to the camera than this is not imaged

// The robot's motion: arc length at time t, and the pose at an arc length, from the stations.
class Motion {
 public:
  Motion(const std::vector<Station>& stations, double fps, const ExposureOptions& o)
      : stations_(stations), fps_(fps), ripple_(o.speed_ripple), ripple_hz_(o.ripple_hz) {
    const double duration = (stations.size() - 1) / fps;
    speed_ = duration > 0 ? (stations.back().s - stations.front().s) / duration : 0;
  }

  /// The plan's arc length at time t (stations at index / fps), extrapolated at the ends.
  double planned_s(double t) const {
    const double f = t * fps_;
    const auto last = static_cast<double>(stations_.size() - 1);
    if (f <= 0) return stations_.front().s + f / fps_ * speed_;
    if (f >= last) return stations_.back().s + (f - last) / fps_ * speed_;
    const auto i = static_cast<std::size_t>(f);
    const double w = f - static_cast<double>(i);
    return (1 - w) * stations_[i].s + w * stations_[std::min(i + 1, stations_.size() - 1)].s;
  }

  /// The robot's actual arc length: the plan's, plus the integral of a sinusoidal speed ripple
  /// (zero at t = 0).
  double actual_s(double t) const {
    if (ripple_ == 0) return planned_s(t);
    const double w = 2 * std::numbers::pi * ripple_hz_;
    return planned_s(t) + ripple_ * speed_ * (1 - std::cos(w * t)) / w;
  }

  Pose pose_at_s(double s) const {
    const auto it = std::lower_bound(stations_.begin(), stations_.end(), s,
                                     [](const Station& st, double v) { return st.s < v; });
    std::size_t j = static_cast<std::size_t>(it - stations_.begin());
    j = std::clamp<std::size_t>(j, 1, stations_.size() - 1);
    const Station& a = stations_[j - 1];
    const Station& b = stations_[j];
    const double len = b.s - a.s;
    const double w = len > 0 ? (s - a.s) / len : 0;
    return interpolate(a.T_model_display, b.T_model_display, w);
  }

 private:
  const std::vector<Station>& stations_;
  double fps_, ripple_, ripple_hz_, speed_ = 0;
};

// Falloff by table: pow() per pixel would cost more than the rest of the work.
class FalloffTable {
 public:
  explicit FalloffTable(const DisplayModel& d) {
    for (int i = 0; i <= kSize; ++i)
      table_[static_cast<std::size_t>(i)] = static_cast<float>(d.falloff(i / double(kSize)));
  }
  float operator()(double cos_theta) const {
    if (!(cos_theta > 0)) return 0;
    const double f = std::min(cos_theta, 1.0) * kSize;
    const auto i = std::min(static_cast<int>(f), kSize - 1);
    const double w = f - i;
    return static_cast<float>((1 - w) * table_[static_cast<std::size_t>(i)] +
                              w * table_[static_cast<std::size_t>(i + 1)]);
  }

 private:
  static constexpr int kSize = 1024;
  std::array<float, kSize + 1> table_{};
};

// The display's black level in the camera, accumulated at a coarse resolution (the display moves
// between frames, so the haze is smooth): each frame, the display rectangle's image is filled,
// each coarse pixel getting black x falloff(angle of its ray to the display's normal) x time.
class BlackLevel {
 public:
  BlackLevel(const PinholeCamera& camera, int downsample)
      : camera_(camera),
        ds_(downsample),
        wc_((camera.width + downsample - 1) / downsample),
        hc_((camera.height + downsample - 1) / downsample),
        sum_(static_cast<std::size_t>(wc_) * hc_, 0.f),
        ray_(sum_.size()) {
    for (int j = 0; j < hc_; ++j)
      for (int i = 0; i < wc_; ++i) {
        const double u = (i + 0.5) * ds_ - 0.5, v = (j + 0.5) * ds_ - 0.5;  // OpenCV coordinates
        ray_[static_cast<std::size_t>(j) * wc_ + i] =
            Vec3d((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1).normalized();
      }
  }

  /// Adds one frame of the display at R, t (display in the camera frame). False, adding
  /// nothing, when part of the display is behind the camera.
  bool add(const Mat3d& R, const Vec3d& t, const DisplaySpec& spec, float black_dt,
           const FalloffTable& falloff) {
    std::array<Vec2d, 4> q;
    const double hw = spec.width_m / 2, hh = spec.height_m / 2;
    const Vec3d corners[4] = {t - hw * R.col(0) - hh * R.col(1), t + hw * R.col(0) - hh * R.col(1),
                              t + hw * R.col(0) + hh * R.col(1), t - hw * R.col(0) + hh * R.col(1)};
    for (int c = 0; c < 4; ++c) {
      const Vec3d& p = corners[c];
      if (!(p.z() > kNear)) return false;
      // Coarse-pixel units, with coarse pixel (i, j)'s centre at (i + 0.5, j + 0.5).
      q[static_cast<std::size_t>(c)] = Vec2d((camera_.fx * p.x() / p.z() + camera_.cx + 0.5) / ds_,
                                             (camera_.fy * p.y() / p.z() + camera_.cy + 0.5) / ds_);
    }
    double area2 = 0;
    for (int c = 0; c < 4; ++c) {
      const Vec2d& a = q[static_cast<std::size_t>(c)];
      const Vec2d& b = q[static_cast<std::size_t>((c + 1) % 4)];
      area2 += a.x() * b.y() - a.y() * b.x();
    }
    const double orient = area2 >= 0 ? 1 : -1;
    double xmin = q[0].x(), xmax = xmin, ymin = q[0].y(), ymax = ymin;
    for (const Vec2d& p : q) {
      xmin = std::min(xmin, p.x());
      xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y());
      ymax = std::max(ymax, p.y());
    }
    // Clamped before the conversion: a display seen nearly edge-on, or nearly at the camera's
    // plane, projects far outside the image (beyond int's range).
    auto cell = [](double x, int n) {
      return static_cast<int>(std::floor(std::clamp(x, -1.0, static_cast<double>(n))));
    };
    const int i0 = std::max(0, cell(xmin, wc_));
    const int i1 = std::min(wc_ - 1, cell(xmax, wc_));
    const int j0 = std::max(0, cell(ymin, hc_));
    const int j1 = std::min(hc_ - 1, cell(ymax, hc_));
    const Vec3d r3 = R.col(2);
    for (int jj = j0; jj <= j1; ++jj) {
      // The row's span inside the convex quad: intersect the four edge half-planes.
      double lo = i0, hi = i1 + 1;
      const double yc = jj + 0.5;
      bool empty = false;
      for (int c = 0; c < 4 && !empty; ++c) {
        const Vec2d& a = q[static_cast<std::size_t>(c)];
        const Vec2d& b = q[static_cast<std::size_t>((c + 1) % 4)];
        // Inside: orient * cross(b - a, p - a) >= 0, linear in p.x: A x + B >= 0.
        const double A = -orient * (b.y() - a.y());
        const double B = orient * ((b.x() - a.x()) * (yc - a.y()) + (b.y() - a.y()) * a.x());
        if (std::abs(A) < 1e-15) {
          if (B < 0) empty = true;
        } else if (A > 0) {
          lo = std::max(lo, -B / A - 0.5);
        } else {
          hi = std::min(hi, -B / A - 0.5);
        }
      }
      if (empty) continue;
      if (!(lo <= hi)) continue;
      const int ia = std::max(i0, static_cast<int>(std::ceil(std::max(lo, i0 - 1.0))));
      const int ib = std::min(i1, static_cast<int>(std::floor(std::min(hi, i1 + 1.0))));
      for (int ii = ia; ii <= ib; ++ii) {
        const std::size_t ci = static_cast<std::size_t>(jj) * wc_ + ii;
        sum_[ci] += black_dt * falloff(r3.dot(ray_[ci]));
      }
    }
    return true;
  }

  /// The accumulated black level at the camera's resolution, bilinearly.
  std::vector<float> full_resolution() const {
    const int W = camera_.width, H = camera_.height;
    std::vector<float> out(static_cast<std::size_t>(W) * H);
    auto at = [&](int i, int j) { return sum_[static_cast<std::size_t>(j) * wc_ + i]; };
    for (int y = 0; y < H; ++y) {
      const double fy = std::clamp((y + 0.5) / ds_ - 0.5, 0.0, hc_ - 1.0);
      const int j0 = static_cast<int>(fy), j1 = std::min(j0 + 1, hc_ - 1);
      const double wy = fy - j0;
      for (int x = 0; x < W; ++x) {
        const double fx = std::clamp((x + 0.5) / ds_ - 0.5, 0.0, wc_ - 1.0);
        const int i0 = static_cast<int>(fx), i1 = std::min(i0 + 1, wc_ - 1);
        const double wx = fx - i0;
        out[static_cast<std::size_t>(y) * W + x] =
            static_cast<float>((1 - wy) * ((1 - wx) * at(i0, j0) + wx * at(i1, j0)) +
                               wy * ((1 - wx) * at(i0, j1) + wx * at(i1, j1)));
      }
    }
    return out;
  }

 private:
  const PinholeCamera& camera_;
  int ds_, wc_, hc_;
  std::vector<float> sum_;
  std::vector<Vec3d> ray_;
};

// A bit per cell of a regular grid over a box: which cells received light.
class BitGrid {
 public:
  // The origin is offset by a fraction of a cell so that a model's flat faces (often at its
  // box's sides) do not lie on cell boundaries.
  BitGrid(const AABB& box, double cell)
      : origin_(box.min - Vec3d::Constant(2.37 * cell)), inv_(1 / cell) {
    for (int a = 0; a < 3; ++a)
      n_[static_cast<std::size_t>(a)] =
          static_cast<std::int64_t>(std::ceil((box.max[a] - box.min[a]) * inv_)) + 6;
    bits_.assign(static_cast<std::size_t>((n_[0] * n_[1] * n_[2] + 63) / 64), 0);
  }
  std::int64_t index(const Vec3d& p) const {
    const Vec3d f = (p - origin_) * inv_;
    const std::int64_t x = static_cast<std::int64_t>(std::floor(f.x()));
    const std::int64_t y = static_cast<std::int64_t>(std::floor(f.y()));
    const std::int64_t z = static_cast<std::int64_t>(std::floor(f.z()));
    if (x < 0 || y < 0 || z < 0 || x >= n_[0] || y >= n_[1] || z >= n_[2]) return -1;
    return (z * n_[1] + y) * n_[0] + x;
  }
  void set(const Vec3d& p) {
    const std::int64_t i = index(p);
    if (i >= 0) bits_[static_cast<std::size_t>(i >> 6)] |= 1ull << (i & 63);
  }
  bool get(const Vec3d& p) const {
    const std::int64_t i = index(p);
    return i >= 0 && (bits_[static_cast<std::size_t>(i >> 6)] >> (i & 63) & 1);
  }

 private:
  Vec3d origin_;
  double inv_;
  std::array<std::int64_t, 3> n_{};
  std::vector<std::uint64_t> bits_;
};

double weighted_quantile(std::vector<std::pair<double, double>>& v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  double total = 0;
  for (const auto& [x, w] : v) total += w;
  double acc = 0;
  for (const auto& [x, w] : v) {
    acc += w;
    if (acc >= q * total) return x;
  }
  return v.back().first;
}

// The distance of sampled points of light to the surface, weighted by their light.
void error_figures(const Mesh& model, const std::vector<Vec3d>& points,
                   const std::vector<double>& weights, ExposureFigures& fig) {
  const TriangleTree tree(model);
  std::vector<std::pair<double, double>> d;
  d.reserve(points.size());
  double sum = 0, wsum = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double e = tree.closest(points[i]).distance * 1000;
    d.emplace_back(e, weights[i]);
    sum += e * weights[i];
    wsum += weights[i];
    fig.max_error_mm = std::max(fig.max_error_mm, e);
  }
  fig.mean_error_mm = wsum > 0 ? sum / wsum : 0;
  fig.p95_error_mm = weighted_quantile(d, 0.95);
}

// What simulate_exposure is given, checked; the indices of the lit stations.
std::vector<std::size_t> check_exposure_inputs(const Mesh& model,
                                               const std::vector<Station>& stations, double fps,
                                               const PinholeCamera& camera,
                                               const ExposureOptions& o) {
  if (!(fps > 0)) throw InputError("the frame rate must be positive");
  if (o.haze_downsample < 1 || o.haze_downsample > 64)
    throw InputError("the haze downsampling must be between 1 and 64");
  if (!(o.latency_s >= 0 && o.latency_s < 10)) throw InputError("the latency must be in [0, 10) s");
  if (!(o.speed_ripple >= 0 && o.speed_ripple < 1))
    throw InputError("the speed ripple must be a fraction in [0, 1)");
  if (!(o.ripple_hz > 0)) throw InputError("the ripple frequency must be positive");
  if (!(std::abs(o.calib_error_deg) < 90 && std::abs(o.calib_error_mm) < 1000))
    throw InputError("the calibration error must be under 90 degrees and 1000 mm");
  std::vector<std::size_t> lit;
  for (std::size_t i = 0; i < stations.size(); ++i)
    if (stations[i].lit) lit.push_back(i);
  if (lit.empty() || stations.size() < 2)
    throw InputError("the sweep has no lit stations to expose");
  if (!o.shown.empty()) {
    if (o.pose_log.empty())
      throw InputError("the frames shown need the display's recorded poses (a pose log) too");
    if (o.latency_s != 0 || o.prerendered || o.speed_ripple != 0)
      throw InputError(
          "latency, pre-rendering and speed ripple are for a planned sweep: the frames shown "
          "are what happened");
    for (std::size_t i = 0; i < o.shown.size(); ++i) {
      const ShownFrame& f = o.shown[i];
      if (!(f.duration_s > 0 && f.duration_s < 10) || !std::isfinite(f.t_s))
        throw InputError("shown frame " + std::to_string(i + 1) +
                         ": its time must be finite and its duration 0-10 s");
      if (i > 0 && !(f.t_s >= o.shown[i - 1].t_s))
        throw InputError("the shown frames must be in time order (frame " + std::to_string(i + 1) +
                         ")");
    }
  }
  const Pose T_camera_model = camera.T_model_camera.inverse();
  for (const Vec3d& p : model.positions) {
    if (!((T_camera_model * p).z() > 0.01))
      throw InputError(
          "part of the model is behind the camera or within 10 mm of it: move the camera back "
          "or turn it towards the model");
  }
  const std::vector<TimedPose>& log = o.pose_log;
  if (log.empty()) return lit;
  for (std::size_t i = 1; i < log.size(); ++i)
    if (!(log[i].t_s > log[i - 1].t_s))
      throw InputError("the pose log's times must increase (sample " + std::to_string(i + 1) + ")");
  // Shown frames: the display's pose at each one's middle, a little extrapolation allowed (the
  // last frames are lit after the newest pose that made them was measured).
  const bool shown = !o.shown.empty();
  const double first = shown ? o.shown.front().t_s + o.shown.front().duration_s / 2 + 0.25
                             : static_cast<double>(lit.front()) / fps - o.latency_s;
  const double last = shown ? o.shown.back().t_s + o.shown.back().duration_s / 2 - 0.25
                            : static_cast<double>(lit.back()) / fps;
  if (log.front().t_s > first || log.back().t_s < last)
    throw InputError("the pose log covers " + std::to_string(log.front().t_s) + " to " +
                     std::to_string(log.back().t_s) + " s, but the lit part needs " +
                     std::to_string(first) + " to " + std::to_string(last) +
                     (shown ? " s: the poses must cover the frames shown"
                            : " s from the sweep's start: record the whole sweep"));
  return lit;
}

// The display's poses in time: where it truly is (the log's, or the plan's timing with ripple),
// what a frame shows (the plan's station when pre-rendered, else the pose `latency` before it is
// lit) and where it is shown (the true pose with the calibration error).
class SweepClock {
 public:
  SweepClock(const std::vector<Station>& stations, double fps, const ExposureOptions& o)
      : stations_(stations), fps_(fps), o_(o), motion_(stations, fps, o) {
    E_.linear() =
        Eigen::AngleAxisd(o.calib_error_deg * std::numbers::pi / 180, Vec3d(1, 2, 3).normalized())
            .toRotationMatrix();
    E_.translation() = o.calib_error_mm / 1000 * Vec3d(2, -1, 1).normalized();
  }
  Pose actual(double t) const {
    const std::vector<TimedPose>& log = o_.pose_log;
    if (log.empty()) return motion_.pose_at_s(motion_.actual_s(t));
    const auto it = std::lower_bound(log.begin(), log.end(), t,
                                     [](const TimedPose& p, double v) { return p.t_s < v; });
    const std::size_t j =
        std::clamp<std::size_t>(static_cast<std::size_t>(it - log.begin()), 1, log.size() - 1);
    const TimedPose& a = log[j - 1];
    const TimedPose& b = log[j];
    return interpolate(a.T_model_display, b.T_model_display, (t - a.t_s) / (b.t_s - a.t_s));
  }
  Pose content(std::ptrdiff_t j) const {
    if (o_.prerendered)
      return stations_[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(
                           j, 0, static_cast<std::ptrdiff_t>(stations_.size()) - 1))]
          .T_model_display;
    return actual(static_cast<double>(j) / fps_ - o_.latency_s);
  }
  Pose shown(std::size_t j) const { return Pose(actual(static_cast<double>(j) / fps_) * E_); }
  /// The true display frame in the calibrated one.
  const Pose& calibration_error() const { return E_; }

 private:
  const std::vector<Station>& stations_;
  double fps_;
  const ExposureOptions& o_;
  Motion motion_;
  Pose E_ = Pose::Identity();
};

// The frames exposed: what each showed (C, with its neighbours), where the display truly was
// (S), and for how long.
struct Exposed {
  Pose C, S, Cp, Cn;
  bool has_prev = true, has_next = true;
  double dt = 0;
};

std::vector<Exposed> exposed_frames(const ExposureOptions& o, const std::vector<std::size_t>& lit,
                                    const SweepClock& clock, double fps) {
  std::vector<Exposed> frames;
  if (!o.shown.empty()) {
    for (const ShownFrame& f : o.shown)
      frames.push_back({f.T_model_content,
                        Pose(clock.actual(f.t_s + f.duration_s / 2) * clock.calibration_error()),
                        f.prev, f.next, f.has_prev, f.has_next, f.duration_s});
    return frames;
  }
  for (const std::size_t j : lit) {
    const auto sj = static_cast<std::ptrdiff_t>(j);
    frames.push_back({clock.content(sj), clock.shown(j), clock.content(sj - 1),
                      clock.content(sj + 1), true, true, 1 / fps});
  }
  return frames;
}

// --uniform: the spacing every frame's brightness is scaled to. As the live display computed it
// (from the plan's stations) for shown frames; else the largest local spacing over the contours
// of the sweep, on up to 256 of its frames.
double uniform_spacing(const Mesh& model, const DisplayModel& display,
                       const std::vector<Station>& stations, const std::vector<std::size_t>& lit,
                       const SweepClock& clock, const ExposureOptions& o, const FrameOptions& fo) {
  if (!o.shown.empty()) return uniform_reference(model, display, stations, fo);
  FrameOptions p = fo;
  p.mode = FrameMode::contour;
  p.uniform_spacing_m = 0;
  FrameRenderer probe(model, display, p);
  double spacing = 0;
  for (std::size_t k = 0; k < lit.size(); k += std::max<std::size_t>(1, lit.size() / 256)) {
    const auto j = static_cast<std::ptrdiff_t>(lit[k]);
    const Pose prev = clock.content(j - 1), at = clock.content(j), next = clock.content(j + 1);
    spacing = std::max(spacing, probe.max_contour_spacing(at, &prev, &next));
  }
  return spacing;
}

// Where the light was painted, for the fidelity figures: a bit per fine cell that received light
// (coverage), the energy per coarse cell (brightness uniformity), the light-weighted distance
// from where it was meant, and a uniform sample of the painted points of a size fixed in advance
// (reservoir sampling, Li's Algorithm L: each point costs a counter comparison), their light kept
// as weights (the error to the surface).
class PaintedLight {
 public:
  PaintedLight(const AABB& box, std::size_t reservoir)
      : size_(box.extent().maxCoeff()),
        lit_cell_(std::max(0.0004, size_ / 600)),
        lit_cells_(box, lit_cell_),
        coarse_(size_ / 32),
        coarse_origin_(box.min - Vec3d::Constant(1.37 * coarse_)),  // as BitGrid's
        cn_{static_cast<int>(box.extent().x() / coarse_) + 3,
            static_cast<int>(box.extent().y() / coarse_) + 3,
            static_cast<int>(box.extent().z() / coarse_) + 3},
        cell_energy_(static_cast<std::size_t>(cn_[0]) * cn_[1] * cn_[2], 0.0),
        cell_received_(cell_energy_.size(), 0.0),
        reservoir_(std::max<std::size_t>(1, reservoir)),
        U_(std::numeric_limits<double>::min(), 1.0) {
    Wr_ = std::exp(std::log(U_(rng_)) / static_cast<double>(reservoir_));
  }

  std::int64_t coarse_cell(const Vec3d& p) const {
    const Vec3d f = (p - coarse_origin_) / coarse_;
    const int x = static_cast<int>(std::floor(f.x())), y = static_cast<int>(std::floor(f.y())),
              z = static_cast<int>(std::floor(f.z()));
    if (x < 0 || y < 0 || z < 0 || x >= cn_[0] || y >= cn_[1] || z >= cn_[2]) return -1;
    return (static_cast<std::int64_t>(z) * cn_[1] + y) * cn_[0] + x;
  }

  /// A lit display pixel at p_true (model frame) meant for p_meant, of this intensity, which
  /// put this much energy into the scene, of which the camera received `received` (up to a
  /// constant and the distance: energy x falloff(θ) x cos θ, the display pixel's luminance
  /// towards the camera times its area as the camera sees it).
  void add(const Vec3d& p_true, const Vec3d& p_meant, double intensity, double energy,
           double received) {
    lit_cells_.set(p_true);
    const std::int64_t cell = coarse_cell(p_true);
    if (cell >= 0) {
      cell_energy_[static_cast<std::size_t>(cell)] += energy;
      cell_received_[static_cast<std::size_t>(cell)] += received;
    }
    displacement_sum_ += intensity * (p_true - p_meant).norm();
    weight_sum_ += intensity;
    if (counter_ < reservoir_) {
      error_points_.push_back(p_true);
      error_weights_.push_back(intensity);
      if (++counter_ == reservoir_) {
        next_pick_ = counter_;
        advance();
      }
    } else if (++counter_ == next_pick_) {
      const auto slot =
          static_cast<std::size_t>(U_(rng_) * static_cast<double>(reservoir_)) % reservoir_;
      error_points_[slot] = p_true;
      error_weights_[slot] = intensity;
      Wr_ *= std::exp(std::log(U_(rng_)) / static_cast<double>(reservoir_));
      advance();
    }
  }

  /// Whether light fell within about a fine cell of p: in one of the eight cells nearest it (p
  /// moved by half a cell along each axis both ways). A surface that crosses only a corner of
  /// p's own cell may have no painted pixel there though light lies 0.1 mm away; before, only
  /// the six faces were looked across, a quarter cell, and such a sample counted as a gap.
  bool lit_near(const Vec3d& p) const {
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3d step(corner & 1 ? 0.5 : -0.5, corner & 2 ? 0.5 : -0.5, corner & 4 ? 0.5 : -0.5);
      if (lit_cells_.get(p + lit_cell_ * step)) return true;
    }
    return false;
  }
  const std::vector<double>& cell_energy() const { return cell_energy_; }
  const std::vector<double>& cell_received() const { return cell_received_; }
  double mean_displacement_mm() const {
    return weight_sum_ > 0 ? 1000 * displacement_sum_ / weight_sum_ : 0;
  }
  const std::vector<Vec3d>& error_points() const { return error_points_; }
  const std::vector<double>& error_weights() const { return error_weights_; }

 private:
  void advance() {
    next_pick_ += static_cast<std::size_t>(std::floor(std::log(U_(rng_)) / std::log(1 - Wr_))) + 1;
  }
  double size_, lit_cell_;
  BitGrid lit_cells_;
  double coarse_;
  Vec3d coarse_origin_;
  std::array<int, 3> cn_;
  std::vector<double> cell_energy_, cell_received_;
  std::vector<Vec3d> error_points_;
  std::vector<double> error_weights_;
  double displacement_sum_ = 0, weight_sum_ = 0;
  std::size_t reservoir_;
  std::mt19937_64 rng_{7};
  std::uniform_real_distribution<double> U_;
  double Wr_ = 0;
  std::size_t counter_ = 0, next_pick_ = 0;
};

// The display's light in the camera: what stays the same over one exposure.
struct LightModel {
  const DisplaySpec& spec;
  double pw, ph, A_pix, white_nits;
  const FalloffTable& falloff;
};

// One display pixel's light splatted into the image: its image is a square of the area
// fx fy A |n·p| / z³ (the Jacobian of the plane's projection), with exact overlaps.
void splat(const PinholeCamera& camera, const LightModel& lm, const Vec3d& pc, const Vec3d& r3,
           const std::array<float, 3>& rgb, double dt, std::vector<float>& light) {
  const int W = camera.width, H = camera.height;
  if (!(pc.z() > kNear)) return;
  const double dist = pc.norm();
  const float f = lm.falloff(r3.dot(pc) / dist);
  if (f <= 0) return;
  const double iz = 1 / pc.z();
  const double u = camera.fx * pc.x() * iz + camera.cx + 0.5;  // pixel-edge coordinates
  const double v = camera.fy * pc.y() * iz + camera.cy + 0.5;
  const double area = camera.fx * camera.fy * lm.A_pix * std::abs(r3.dot(pc)) * iz * iz * iz;
  const double half = 0.5 * std::sqrt(area);
  const double ua = u - half, ub = u + half, va = v - half, vb = v + half;
  if (ub <= 0 || vb <= 0 || ua >= W || va >= H) return;
  // Clamped before the conversion (a pixel nearly at the camera's plane splats far and wide).
  const int xa = static_cast<int>(std::floor(std::max(ua, 0.0)));
  const int xb = static_cast<int>(std::floor(std::min(ub, W - 1.0)));
  const int ya = static_cast<int>(std::floor(std::max(va, 0.0)));
  const int yb = static_cast<int>(std::floor(std::min(vb, H - 1.0)));
  const double scale = lm.white_nits * f * dt;  // radiance x time per unit image area covered
  const float lr = static_cast<float>(rgb[0] * scale), lg = static_cast<float>(rgb[1] * scale),
              lb = static_cast<float>(rgb[2] * scale);
  for (int py = ya; py <= yb; ++py) {
    const double oy = std::min<double>(py + 1, vb) - std::max<double>(py, va);
    for (int px = xa; px <= xb; ++px) {
      const double ox = std::min<double>(px + 1, ub) - std::max<double>(px, ua);
      const float w = static_cast<float>(ox * oy);
      float* dst = &light[3 * (static_cast<std::size_t>(py) * W + px)];
      dst[0] += w * lr;
      dst[1] += w * lg;
      dst[2] += w * lb;
    }
  }
}

// Pixel (x, y)'s centre of a display at `pose`: base + x d0 + y d1.
struct PixelGrid {
  Vec3d base, d0, d1;
  PixelGrid(const Mat3d& R, const Vec3d& t, const LightModel& lm)
      : base(t + R.col(0) * (0.5 * lm.pw - lm.spec.width_m / 2) +
             R.col(1) * (0.5 * lm.ph - lm.spec.height_m / 2)),
        d0(R.col(0) * lm.pw),
        d1(R.col(1) * lm.ph) {}
  Vec3d at(double x, double y) const { return base + x * d0 + y * d1; }
};

// One frame's lit pixels: where they truly were (S) against where they were meant (C), and their
// light in the image. T_camera_display: the display at S in the camera frame.
void expose_frame(const Frame& frame, const Exposed& ef, const Pose& T_camera_display,
                  const PinholeCamera& camera, const LightModel& lm, PaintedLight& painted,
                  std::vector<float>& light) {
  const Mat3d R = T_camera_display.linear();
  const PixelGrid in_camera(R, T_camera_display.translation(), lm);
  const PixelGrid truly(ef.S.linear(), ef.S.translation(), lm);
  const PixelGrid meant(ef.C.linear(), ef.C.translation(), lm);
  const Vec3d r3 = R.col(2);
  const auto width_px = static_cast<std::uint32_t>(lm.spec.width_px);
  for (std::size_t m = 0; m < frame.pixels.size(); ++m) {
    const std::uint32_t idx = frame.pixels[m];
    const double x = idx % width_px;
    const double y = idx / width_px;
    const auto& rgb = frame.rgb[m];
    const double intensity = (rgb[0] + rgb[1] + rgb[2]) / 3.0;
    if (!(intensity > 0)) continue;
    const Vec3d pc = in_camera.at(x, y);
    const double energy = intensity * lm.white_nits * lm.A_pix * ef.dt;
    const double d = pc.norm();
    const double cos_theta = d > 0 ? r3.dot(pc) / d : 0;
    painted.add(truly.at(x, y), meant.at(x, y), intensity, energy,
                cos_theta > 0 ? energy * lm.falloff(cos_theta) * cos_theta : 0);
    splat(camera, lm, pc, r3, rgb, ef.dt, light);
  }
}

// Coverage of the visible surface, and light per unit area over the painted surface (its
// coefficient of variation over cells with at least 40 samples, whose area is known to ~15%).
void surface_figures(const Mesh& model, const ModelView& view, const PaintedLight& painted,
                     std::size_t n_samples, ExposureFigures& fig) {
  double total_area = 0;
  const std::vector<Vec3d> samples = surface_samples(model, n_samples, &total_area);
  std::size_t visible = 0, covered = 0;
  const std::vector<double>& cell_energy = painted.cell_energy();
  std::vector<std::uint32_t> cell_samples(cell_energy.size(), 0),
      cell_visible(cell_energy.size(), 0);
  for (const Vec3d& p : samples) {
    const std::int64_t c = painted.coarse_cell(p);
    if (c >= 0) ++cell_samples[static_cast<std::size_t>(c)];
    if (!view.visible(p)) continue;
    if (c >= 0) ++cell_visible[static_cast<std::size_t>(c)];
    ++visible;
    covered += painted.lit_near(p);
  }
  fig.coverage = visible > 0 ? static_cast<double>(covered) / static_cast<double>(visible) : 0;
  const double sample_area = samples.empty() ? 0 : total_area / static_cast<double>(samples.size());
  double a_sum = 0, r_sum = 0, r2_sum = 0;
  for (std::size_t c = 0; c < cell_energy.size(); ++c) {
    if (cell_samples[c] < 40 || !(cell_energy[c] > 0)) continue;
    const double a = cell_samples[c] * sample_area;
    const double r = cell_energy[c] / a;
    a_sum += a;
    r_sum += a * r;
    r2_sum += a * r * r;
  }
  if (a_sum > 0) {
    const double mean = r_sum / a_sum;
    fig.brightness_cv = std::sqrt(std::max(0.0, r2_sum / a_sum - mean * mean)) / mean;
  }
  // The same for the light the camera receives, over the cells the camera mostly sees.
  const std::vector<double>& cell_received = painted.cell_received();
  a_sum = r_sum = r2_sum = 0;
  for (std::size_t c = 0; c < cell_received.size(); ++c) {
    if (cell_samples[c] < 40 || 2 * cell_visible[c] < cell_samples[c]) continue;
    const double a = cell_samples[c] * sample_area;
    const double r = cell_received[c] / a;
    a_sum += a;
    r_sum += a * r;
    r2_sum += a * r * r;
  }
  if (a_sum > 0 && r_sum > 0) {
    const double mean = r_sum / a_sum;
    fig.received_cv = std::sqrt(std::max(0.0, r2_sum / a_sum - mean * mean)) / mean;
  }
}

// Silhouette, and haze against the model's light over it. A pixel is lit when it received at
// least a quarter of what one pass of the line deposits (the line's image width at the middle
// frame's distance, at most a pixel, times one frame's radiance: at full white, or with view
// compensation at the value the middle frame is drawn with, the least of its orientations').
void silhouette_figures(const Exposure& ex, const Pose& mid, double frame_s,
                        const PinholeCamera& camera, const LightModel& lm, const FrameOptions& fo,
                        ExposureFigures& fig) {
  const std::size_t npx = ex.silhouette.size();
  const Pose T_camera_model = camera.T_model_camera.inverse();
  const Vec3d pc = T_camera_model * mid.translation();
  const double line_px = fo.line_width_m * camera.fx / std::max(pc.z(), kNear);
  const double cos_mid = (T_camera_model.linear() * mid.linear().col(2)).dot(pc.normalized());
  double drawn = lm.falloff(cos_mid);  // the middle frame's value times its falloff
  if (fo.view.on() && cos_mid > 0) {
    // View-compensated: drawn at gain x spacing / (falloff cos θ), and in slab mode evened
    // over the orientation, at the least at the orientation that gets the most light (β = 90°
    // when the line is wider than the spacing, else 0).
    drawn = std::min(drawn, fo.view.gain * fo.view.spacing_m / cos_mid);
    const double r = fo.line_width_m / fo.view.spacing_m;
    if (fo.mode == FrameMode::slab && r > 0) drawn *= slab_orientation_factor(r, r >= 1 ? 0 : 1);
  }
  const double one_pass = lm.white_nits * frame_s * std::min(1.0, line_px) * drawn;
  const auto threshold = static_cast<float>(0.25 * one_pass);
  std::size_t inter = 0, uni = 0;
  double haze_sum = 0, light_sum = 0;
  for (std::size_t i = 0; i < npx; ++i) {
    const float lum = std::max({ex.light[3 * i], ex.light[3 * i + 1], ex.light[3 * i + 2]});
    const bool a = ex.silhouette[i] != 0, b = lum > threshold;
    inter += a && b;
    uni += a || b;
    if (a) {
      haze_sum += ex.haze[i];
      light_sum += (ex.light[3 * i] + ex.light[3 * i + 1] + ex.light[3 * i + 2]) / 3;
    }
  }
  fig.silhouette_iou = uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0;
  fig.haze = light_sum > 0 ? haze_sum / light_sum : 0;
}

// The photo's mean colour over the silhouette against the surface's mean colour.
void colour_figures(const Mesh& model, const Exposure& ex, ExposureFigures& fig) {
  std::array<double, 3> sum{0, 0, 0};
  for (std::size_t i = 0; i < ex.silhouette.size(); ++i)
    if (ex.silhouette[i])
      for (int c = 0; c < 3; ++c) sum[c] += ex.value(i, c);
  const double peak = std::max({sum[0], sum[1], sum[2]});
  if (!(peak > 0)) return;
  for (double& v : sum) v /= peak;
  fig.colour = true;
  fig.photo_rgb = sum;
  fig.surface_rgb = mean_surface_color(model);
  const Hsv photo = hsv_of_linear(fig.photo_rgb), surface = hsv_of_linear(fig.surface_rgb);
  fig.hue_error_deg = hue_distance_deg(photo.hue_deg, surface.hue_deg);
  fig.saturation_ratio = surface.saturation > 0 ? photo.saturation / surface.saturation : 1;
}

}  // namespace

double Exposure::white(double ev) const {
  std::vector<float> lit;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  for (std::size_t i = 0; i < n; ++i) {
    const float m = std::max({light[3 * i], light[3 * i + 1], light[3 * i + 2]});
    if (m > 0) lit.push_back(m + haze[i]);
  }
  if (lit.empty()) return 1;
  const std::size_t k = std::min(lit.size() - 1, static_cast<std::size_t>(0.995 * lit.size()));
  std::nth_element(lit.begin(), lit.begin() + static_cast<std::ptrdiff_t>(k), lit.end());
  const double w = lit[k];
  return w > 0 ? w / std::exp2(ev) : 1;
}

double Exposure::key(double ev) const {
  std::vector<float> lit;
  const std::size_t n = static_cast<std::size_t>(width) * height;
  for (std::size_t i = 0; i < n; ++i) {
    const float m = std::max({light[3 * i], light[3 * i + 1], light[3 * i + 2]});
    if (m > 0) lit.push_back(m);  // the model's light: the photographer exposes for it
  }
  if (lit.empty()) return 1;
  const auto mid =
      lit.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(lit.size() - 1));
  std::nth_element(lit.begin(), mid, lit.end());
  return *mid > 0 ? *mid / std::exp2(ev) : 1;
}

Image tone_map(const Exposure& e, double ev) {
  // A photographer's exposure for the model's light: its 95th percentile at the curve's
  // shoulder, and highlights rolled off (Reinhard's curve with its white at the 99.5th
  // percentile) rather than clipped, so both a single pass of the line and the places where
  // many frames stack along the line of sight keep their detail.
  const double key = e.key(ev);
  const double white = std::max(1.0, e.white(ev) / key);
  const double w2 = white * white;
  Image img;
  img.width = e.width;
  img.height = e.height;
  img.rgba.resize(static_cast<std::size_t>(e.width) * e.height * 4);
  for (std::size_t i = 0; i < static_cast<std::size_t>(e.width) * e.height; ++i) {
    for (int c = 0; c < 3; ++c) {
      const double x = e.value(i, c) / key;
      const double v = std::clamp(x * (1 + x / w2) / (1 + x), 0.0, 1.0);
      const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
      img.rgba[4 * i + static_cast<std::size_t>(c)] =
          static_cast<std::uint8_t>(std::lround(s * 255));
    }
    img.rgba[4 * i + 3] = 255;
  }
  return img;
}

std::vector<std::uint16_t> linear16(const Exposure& e, double ev) {
  const double scale = 65535.0 / 4 / e.white(ev);
  const std::size_t n = static_cast<std::size_t>(e.width) * e.height;
  std::vector<std::uint16_t> out(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      out[3 * i + static_cast<std::size_t>(c)] =
          static_cast<std::uint16_t>(std::lround(std::clamp(e.value(i, c) * scale, 0.0, 65535.0)));
  return out;
}

Exposure simulate_exposure(const Mesh& model, const DisplayModel& display,
                           const std::vector<Station>& stations, double fps,
                           const PinholeCamera& camera, const ExposureOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::size_t> lit = check_exposure_inputs(model, stations, fps, camera, o);
  AABB box;
  for (const Vec3d& p : model.positions) box.add(p);

  Exposure ex;
  ex.width = camera.width;
  ex.height = camera.height;
  const std::size_t npx = static_cast<std::size_t>(camera.width) * camera.height;
  ex.light.assign(3 * npx, 0.f);
  const ModelView view(model, camera);
  ex.reference = view.shaded();
  ex.silhouette.resize(npx);
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x)
      ex.silhouette[static_cast<std::size_t>(y) * camera.width + x] = view.covered(x, y);

  const SweepClock clock(stations, fps, o);
  FrameOptions fo = o.frame;
  double reference_spacing = 0;
  if (o.view_compensation) {
    fo.view = view_compensation(model, display, stations, camera.center(), o.max_view_angle_rad);
    ex.figures.view_compensated = true;
    ex.figures.view_clipped = fo.view.clipped;
    ex.figures.largest_view_angle_deg = fo.view.largest_angle_rad * 180 / std::numbers::pi;
    ex.figures.view_dimmest = fo.view.dimmest;
  } else if (o.uniform_brightness) {
    fo.uniform_spacing_m = reference_spacing =
        uniform_spacing(model, display, stations, lit, clock, o, fo);
  }
  FrameRenderer renderer(model, display, fo);
  if (o.occlusion) renderer.set_occlusion(&view);

  const DisplaySpec& spec = display.spec;
  const FalloffTable falloff(display);
  const double pw = spec.width_m / spec.width_px, ph = spec.height_m / spec.height_px;
  const LightModel lm{spec, pw, ph, pw * ph, display.peak_nits - display.black_nits(), falloff};
  const Pose T_camera_model = camera.T_model_camera.inverse();
  const std::vector<Exposed> frames = exposed_frames(o, lit, clock, fps);
  double exposure_s = 0;
  for (const Exposed& f : frames) exposure_s += f.dt;

  BlackLevel black_level(camera, o.haze_downsample);
  PaintedLight painted(box, o.error_samples);
  std::size_t lit_pixels = 0;
  Frame frame;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Exposed& ef = frames[k];
    renderer.render(ef.C, frame, ef.has_prev ? &ef.Cp : nullptr, ef.has_next ? &ef.Cn : nullptr);
    lit_pixels += frame.pixels.size();
    // Kinetic photography too: the moving camera sees the fixed display as the virtual camera
    // sees the moving one (live/kinetic.hpp), so its poses arrive here as the display's.
    const Pose T_camera_display = T_camera_model * ef.S;
    expose_frame(frame, ef, T_camera_display, camera, lm, painted, ex.light);
    // The black level of the whole display, every pixel of it, during the whole frame.
    if (!black_level.add(T_camera_display.linear(), T_camera_display.translation(), spec,
                         static_cast<float>(display.black_nits() * ef.dt), falloff))
      ++ex.figures.haze_frames_skipped;
    if (o.progress) o.progress(k + 1, frames.size());
  }
  ex.haze = black_level.full_resolution();

  ExposureFigures& fig = ex.figures;
  fig.frames = frames.size();
  fig.exposure_s = exposure_s;
  fig.mean_lit_pixels = static_cast<double>(lit_pixels) / static_cast<double>(frames.size());
  fig.reference_spacing_mm = reference_spacing * 1000;
  fig.mean_displacement_mm = painted.mean_displacement_mm();
  error_figures(model, painted.error_points(), painted.error_weights(), fig);
  surface_figures(model, view, painted, o.surface_samples, fig);
  silhouette_figures(ex, frames[frames.size() / 2].S,
                     exposure_s / static_cast<double>(frames.size()), camera, lm, fo, fig);
  if (fo.color == ColorMode::texture) colour_figures(model, ex, fig);
  fig.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ex;
}

}  // namespace lightpaint
