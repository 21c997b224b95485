#include "lightpaint/render/frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "lightpaint/core/error.hpp"
#include "lightpaint/render/model_view.hpp"
#include "lightpaint/slicing/texture.hpp"

namespace lightpaint {

std::string_view to_string(ColorMode mode) {
  switch (mode) {
    case ColorMode::solid:
      return "solid";
    case ColorMode::texture:
      return "texture";
    case ColorMode::normal:
      return "normal";
  }
  return "?";
}

ColorMode parse_color_mode(std::string_view name) {
  if (name == "solid") return ColorMode::solid;
  if (name == "texture") return ColorMode::texture;
  if (name == "normal") return ColorMode::normal;
  throw InputError("unknown colour mode \"" + std::string(name) +
                   "\": use solid, texture or normal");
}

std::string_view to_string(FrameMode mode) {
  return mode == FrameMode::slab ? "slab" : "contour";
}

FrameMode parse_frame_mode(std::string_view name) {
  if (name == "contour") return FrameMode::contour;
  if (name == "slab") return FrameMode::slab;
  throw InputError("unknown frame mode \"" + std::string(name) + "\": use contour or slab");
}

Image Frame::to_image() const {
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.assign(static_cast<std::size_t>(width) * height * 4, 0);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    std::uint8_t* p = &img.rgba[static_cast<std::size_t>(pixels[k]) * 4];
    for (int c = 0; c < 3; ++c) p[c] = srgb_byte(rgb[k][static_cast<std::size_t>(c)]);
  }
  return img;
}

FrameRenderer::FrameRenderer(const Mesh& model, const DisplayModel& display,
                             const FrameOptions& options)
    : mesh_(model), display_(display), options_(options), slicer_(model) {
  if (!(options.line_width_m > 0) || options.line_width_m > 0.05)
    throw InputError("the line width must be between 0 and 50 mm");
  if (options.color == ColorMode::texture && !model.has_colors())
    throw InputError(
        "colour mode texture needs a model with colours (a texture with texture coordinates, "
        "vertex colours or material colours); `lightpaint info MODEL` shows what it has");
  if (options.uniform_spacing_m < 0) throw InputError("the uniform spacing must be >= 0");
  const auto n = static_cast<std::size_t>(display.spec.width_px) * display.spec.height_px;
  slot_.assign(n, 0);
  if (options.mode == FrameMode::slab) tree_ = std::make_unique<TriangleTree>(mesh_);
  if (options.color == ColorMode::normal ||
      (options.view.on() && options.mode == FrameMode::slab)) {
    triangle_normals_.reserve(model.triangles.size());
    for (const Triangle& t : model.triangles) {
      const Vec3d& a = model.positions[t[0]];
      const Vec3d n3 = (model.positions[t[1]] - a).cross(model.positions[t[2]] - a);
      triangle_normals_.push_back(n3.norm() > 0 ? Vec3d(n3.normalized()) : Vec3d::UnitZ());
    }
  }
}

Frame FrameRenderer::render(const Pose& T_model_display, const Pose* previous, const Pose* next) {
  Frame f;
  render(T_model_display, f, previous, next);
  return f;
}

namespace {
// The neighbours of a frame, a missing one mirrored from the other: T * (T^-1 * other)^-1.
bool neighbours(const Pose& T, const Pose* previous, const Pose* next, Pose& prev, Pose& nxt) {
  if (!previous && !next) return false;
  prev = previous ? *previous : Pose(T * next->inverse() * T);
  nxt = next ? *next : Pose(T * previous->inverse() * T);
  return true;
}

// The display's plane at T, in the model frame.
Plane display_plane(const Pose& T) {
  const Vec3d normal = T.linear().col(2);
  Plane plane;
  plane.normal = normal;
  plane.offset = normal.dot(T.translation());
  return plane;
}

// Height along the unit normal n from p to the plane through `plane_pose` normal to its z.
double height_to(const Pose& plane_pose, const Vec3d& p, const Vec3d& n) {
  const Vec3d m = plane_pose.linear().col(2);
  return m.dot(plane_pose.translation() - p) / m.dot(n);
}

double spacing_at(const Pose& T, const Pose& prev, const Pose& nxt, const Vec2d& q) {
  const Vec3d p = T * Vec3d(q.x(), q.y(), 0);
  const Vec3d n = T.linear().col(2);
  return 0.5 * (height_to(nxt, p, n) - height_to(prev, p, n));
}

// What the light of a display point at p (model frame) on the display at T is worth in the
// camera at c's photo, per unit of painted surface: falloff(θ) cos θ / spacing
// (ViewCompensation).
double view_worth(const DisplayModel& display, const Pose& T, const Vec3d& p, const Vec3d& c,
                  double spacing, double* angle = nullptr) {
  const Vec3d v = p - c;  // light leaves the screen towards -z: from the camera, along +z
  const double d = v.norm();
  const double cos_theta = d > 0 ? T.linear().col(2).dot(v) / d : 0;
  if (angle) *angle = std::acos(std::clamp(cos_theta, -1.0, 1.0));
  const double f = display.falloff(cos_theta);
  return spacing > 0 && cos_theta > 0 ? f * cos_theta / spacing : 0;
}

// How a frame's pixels are dimmed: by the local spacing over the uniform reference, or by the
// view compensation. The spacing is affine over the display (a rigid step moves the display's
// plane to a plane): its value at the centre and its slopes per pixel.
class Dimmer {
 public:
  Dimmer(const FrameOptions& o, const DisplayModel& display, const Pose& T, bool around,
         const Pose& prev, const Pose& nxt)
      : o_(o), display_(display), T_(T), around_(around) {
    const DisplaySpec& spec = display.spec;
    sx_ = spec.width_px / spec.width_m;
    sy_ = spec.height_px / spec.height_m;
    active_ = o.view.on() || (around && o.uniform_spacing_m > 0);
    if (around) {
      s0_ = spacing_at(T, prev, nxt, Vec2d(0, 0));
      sxp_ = spacing_at(T, prev, nxt, Vec2d(1 / sx_, 0)) - s0_;
      syp_ = spacing_at(T, prev, nxt, Vec2d(0, 1 / sy_)) - s0_;
    }
  }
  bool active() const { return active_; }
  /// The factor at (x, y) pixels from the display's centre.
  float at(double x, double y) const {
    const double spacing = around_ ? s0_ + sxp_ * x + syp_ * y : o_.view.spacing_m;
    if (!o_.view.on())
      return static_cast<float>(std::clamp(spacing / o_.uniform_spacing_m, 0.0, 1.0));
    const Vec3d p = T_ * Vec3d(x / sx_, y / sy_, 0);
    const double worth = view_worth(display_, T_, p, o_.view.camera_m, spacing);
    return worth > 0 ? static_cast<float>(std::min(1.0, o_.view.gain / worth)) : 1.f;
  }

 private:
  const FrameOptions& o_;
  const DisplayModel& display_;
  const Pose& T_;
  bool around_, active_ = false;
  double sx_ = 1, sy_ = 1, s0_ = 0, sxp_ = 0, syp_ = 0;
};
}  // namespace

double FrameRenderer::local_spacing(const Pose& T, const Pose* previous, const Pose* next,
                                    const Vec2d& q) {
  Pose prev, nxt;
  if (!neighbours(T, previous, next, prev, nxt)) return 0;
  return spacing_at(T, prev, nxt, q);
}

double FrameRenderer::max_contour_spacing(const Pose& T, const Pose* previous, const Pose* next) {
  slicer_.slice(display_plane(T), contour_);
  // The spacing is affine over the display: its value at the centre and its slopes per metre.
  Pose prev, nxt;
  if (!neighbours(T, previous, next, prev, nxt)) return 0;
  const double s0 = local_spacing(T, &prev, &nxt, Vec2d(0, 0));
  const double sx = local_spacing(T, &prev, &nxt, Vec2d(1, 0)) - s0;
  const double sy = local_spacing(T, &prev, &nxt, Vec2d(0, 1)) - s0;
  const Pose T_display_model = T.inverse();
  double best = 0;
  for (const Vec3d& p : contour_.points) {
    const Vec3d q = T_display_model * p;
    best = std::max(best, s0 + sx * q.x() + sy * q.y());
  }
  return best;
}

std::uint32_t FrameRenderer::slot_of(std::size_t idx, const std::array<float, 3>& colour) {
  std::uint32_t& slot = slot_[idx];
  if (slot == 0) {
    touched_.push_back(static_cast<std::uint32_t>(idx));
    coverage_.push_back(0.f);
    colour_.push_back(colour);
    slot = static_cast<std::uint32_t>(touched_.size());
  }
  return slot - 1;
}

void FrameRenderer::splat(std::size_t idx, float cov, const std::array<float, 3>& colour) {
  const std::uint32_t k = slot_of(idx, colour);
  if (cov > coverage_[k]) {
    coverage_[k] = cov;
    colour_[k] = colour;
  }
}

template <class Fn>
void FrameRenderer::for_each_slab_polygon(const Pose& T, const Pose& lower, const Pose& upper,
                                          Fn&& fn) {
  const DisplaySpec& spec = display_.spec;
  const int W = spec.width_px, H = spec.height_px;
  const double sx = W / spec.width_m, sy = H / spec.height_m;
  const Vec3d n = T.linear().col(2);
  const double d = n.dot(T.translation());
  const Vec3d n_lo = lower.linear().col(2), n_hi = upper.linear().col(2);
  const double e_lo = n_lo.dot(lower.translation()), e_hi = n_hi.dot(upper.translation());
  // The slab's extent along n over the display's rectangle (the planes may be tilted).
  double h_min = 0, h_max = 0;
  for (int cx = -1; cx <= 1; cx += 2)
    for (int cy = -1; cy <= 1; cy += 2) {
      const Vec3d corner = T * Vec3d(cx * spec.width_m / 2, cy * spec.height_m / 2, 0);
      h_min = std::min(h_min, height_to(lower, corner, n));
      h_max = std::max(h_max, height_to(upper, corner, n));
    }
  const Pose T_display_model = T.inverse();
  const double margin = 1e-9;
  std::array<Vec3d, 8> poly, clipped;
  tree_->for_each_in_slab(n, d + h_min - margin, d + h_max + margin, [&](std::uint32_t t) {
    const Triangle& tri = mesh_.triangles[t];
    int count = 3;
    for (int k = 0; k < 3; ++k)
      poly[static_cast<std::size_t>(k)] = mesh_.positions[tri[static_cast<std::size_t>(k)]];
    // Sutherland-Hodgman against n_lo·x >= e_lo, then e_hi - n_hi·x > 0: half-open, so a
    // triangle lying exactly on the plane between two frames belongs to one of them.
    auto clip = [&](auto&& dist, bool strict) {
      int out_count = 0;
      for (int k = 0; k < count; ++k) {
        const Vec3d& a = poly[static_cast<std::size_t>(k)];
        const Vec3d& b = poly[static_cast<std::size_t>((k + 1) % count)];
        const double da = dist(a), db = dist(b);
        const bool ina = strict ? da > 0 : da >= 0, inb = strict ? db > 0 : db >= 0;
        if (ina) clipped[static_cast<std::size_t>(out_count++)] = a;
        if (ina != inb)
          clipped[static_cast<std::size_t>(out_count++)] = a + (da / (da - db)) * (b - a);
      }
      count = out_count;
      poly = clipped;
    };
    clip([&](const Vec3d& x) { return n_lo.dot(x) - e_lo; }, false);
    if (count < 3) return;
    clip([&](const Vec3d& x) { return e_hi - n_hi.dot(x); }, true);
    if (count < 3) return;
    Vec3d centroid = Vec3d::Zero();
    for (int k = 0; k < count; ++k) centroid += poly[static_cast<std::size_t>(k)];
    centroid /= count;
    if (occlusion_ && !occlusion_->visible(centroid)) return;

    std::array<Vec2d, 8> px;
    double area2 = 0;
    for (int k = 0; k < count; ++k) {
      const Vec3d q = T_display_model * poly[static_cast<std::size_t>(k)];
      px[static_cast<std::size_t>(k)] = Vec2d(q.x() * sx + W / 2.0, q.y() * sy + H / 2.0);
    }
    for (int k = 0; k < count; ++k) {
      const Vec2d& a = px[static_cast<std::size_t>(k)];
      const Vec2d& b = px[static_cast<std::size_t>((k + 1) % count)];
      area2 += a.x() * b.y() - a.y() * b.x();
    }
    if (std::abs(area2) < 1e-9) return;  // seen edge-on: the contour line draws it

    std::array<float, 3> colour = options_.solid_rgb;
    const float evening = orientation_factor(t);
    if (options_.color == ColorMode::normal) {
      const Vec3d& nn = triangle_normals_[t];
      colour = {static_cast<float>(0.5 * (nn.x() + 1)), static_cast<float>(0.5 * (nn.y() + 1)),
                static_cast<float>(0.5 * (nn.z() + 1))};
    } else if (options_.color == ColorMode::texture) {
      // The surface's colour at the clipped polygon's centroid (the polygon is a sliver of the
      // triangle).
      const Vec3d& a = mesh_.positions[tri[0]];
      const Vec3d e1 = mesh_.positions[tri[1]] - a, e2 = mesh_.positions[tri[2]] - a;
      const Vec3d cn = e1.cross(e2);
      const double w1 = (centroid - a).cross(e2).dot(cn) / cn.squaredNorm();
      const double w2 = e1.cross(centroid - a).dot(cn) / cn.squaredNorm();
      const Rgba c = surface_color(
          mesh_, t,
          {static_cast<float>(1 - w1 - w2), static_cast<float>(w1), static_cast<float>(w2)});
      colour = {c[0], c[1], c[2]};
    }
    for (float& c : colour) c *= evening;
    fn(px, count, colour);
  });
}

void FrameRenderer::draw_slab(const Pose& T, const Pose& lower, const Pose& upper) {
  const int W = display_.spec.width_px, H = display_.spec.height_px;
  for_each_slab_polygon(
      T, lower, upper,
      [&](const std::array<Vec2d, 8>& px, int count, const std::array<float, 3>& colour) {
        double area2 = 0;
        for (int k = 0; k < count; ++k) {
          const Vec2d& a = px[static_cast<std::size_t>(k)];
          const Vec2d& b = px[static_cast<std::size_t>((k + 1) % count)];
          area2 += a.x() * b.y() - a.y() * b.x();
        }
        const double orient = area2 > 0 ? 1 : -1;
        double xmin = px[0].x(), xmax = xmin, ymin = px[0].y(), ymax = ymin;
        for (int k = 1; k < count; ++k) {
          xmin = std::min(xmin, px[static_cast<std::size_t>(k)].x());
          xmax = std::max(xmax, px[static_cast<std::size_t>(k)].x());
          ymin = std::min(ymin, px[static_cast<std::size_t>(k)].y());
          ymax = std::max(ymax, px[static_cast<std::size_t>(k)].y());
        }
        const int x0 = std::max(0, static_cast<int>(std::floor(xmin)));
        const int x1 = std::min(W - 1, static_cast<int>(std::floor(xmax)));
        const int y0 = std::max(0, static_cast<int>(std::floor(ymin)));
        const int y1 = std::min(H - 1, static_cast<int>(std::floor(ymax)));
        // Edge k as inside-positive distance: (ex, ey, c) with dist = ex x + ey y + c.
        std::array<std::array<double, 3>, 8> edge;
        int edges = 0;
        for (int k = 0; k < count; ++k) {
          const Vec2d& a = px[static_cast<std::size_t>(k)];
          const Vec2d& b = px[static_cast<std::size_t>((k + 1) % count)];
          const Vec2d e = b - a;
          const double len = e.norm();
          if (!(len > 1e-12)) continue;
          const double ex = -orient * e.y() / len, ey = orient * e.x() / len;
          edge[static_cast<std::size_t>(edges++)] = {ex, ey, -(ex * a.x() + ey * a.y())};
        }
        auto min_dist = [&](double x, double y) {
          double m = std::numeric_limits<double>::infinity();
          for (int k = 0; k < edges; ++k) {
            const auto& e = edge[static_cast<std::size_t>(k)];
            m = std::min(m, e[0] * x + e[1] * y + e[2]);
          }
          return m;
        };
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const double m = min_dist(x + 0.5, y + 0.5);
            float cov;
            if (m >= 0.7072) {
              cov = 1;  // the whole pixel is inside
            } else if (m <= -0.7072) {
              continue;  // the whole pixel is outside one edge
            } else {
              // Near an edge: the fraction of 4 x 4 samples inside (exact enough for slivers,
              // which a distance ramp would paint at half intensity).
              int inside = 0;
              for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i)
                  inside += min_dist(x + (i + 0.5) / 4, y + (j + 0.5) / 4) >= 0;
              if (inside == 0) continue;
              cov = inside / 16.f;
            }
            splat(static_cast<std::size_t>(y) * W + x, cov, colour);
          }
      });
}

void FrameRenderer::slice_to_pixels(const Pose& T_model_display) {
  const DisplaySpec& spec = display_.spec;
  const int W = spec.width_px, H = spec.height_px;
  slicer_.slice(display_plane(T_model_display), contour_);
  // Model frame -> display pixels (pixel-edge coordinates: pixel (i, j) covers [i, i+1)).
  const Pose T_display_model = T_model_display.inverse();
  const double sx = W / spec.width_m, sy = H / spec.height_m;
  px_.resize(contour_.points.size());
  for (std::size_t i = 0; i < contour_.points.size(); ++i) {
    const Vec3d q = T_display_model * contour_.points[i];
    px_[i] = Vec2d(q.x() * sx + W / 2.0, q.y() * sy + H / 2.0);
  }
  // Occlusion: a segment is drawn when both its ends are seen by the camera.
  visible_.assign(contour_.points.size(), 1);
  if (occlusion_)
    for (std::size_t i = 0; i < contour_.points.size(); ++i)
      visible_[i] = occlusion_->visible(contour_.points[i]) ? 1 : 0;
}

std::array<float, 3> FrameRenderer::point_colour(std::size_t i, float t) const {
  const SegmentSource& src = contour_.sources[i];
  const float evening = orientation_factor(src.triangle);
  std::array<float, 3> c = options_.solid_rgb;
  if (options_.color == ColorMode::normal) {
    const Vec3d& n = triangle_normals_[src.triangle];
    c = {static_cast<float>(0.5 * (n.x() + 1)), static_cast<float>(0.5 * (n.y() + 1)),
         static_cast<float>(0.5 * (n.z() + 1))};
  } else if (options_.color == ColorMode::texture) {
    const Rgba rgba = segment_color(mesh_, src, t);  // linear, as the display's light
    c = {rgba[0], rgba[1], rgba[2]};
  }
  return {c[0] * evening, c[1] * evening, c[2] * evening};
}

// Slab mode lights a surface point in the frame whose slab holds it (its pixel covers cos β of
// surface per unit area, β between the surface's and the display's normals) and in every frame
// whose line passes within half a width of it (w tan β / s of them): per unit of surface it gets
// max(cos β, (w / s) sin β) of light. The view compensation evens that out too: each triangle's
// light times the least of that over β, r / sqrt(1 + r²) with r = w / s, over its own.
void FrameRenderer::set_orientation(const Pose& T, bool around, const Pose& prev, const Pose& nxt) {
  orient_ratio_ = 0;
  if (!options_.view.on() || options_.mode != FrameMode::slab || !around) return;
  const double spacing = spacing_at(T, prev, nxt, Vec2d(0, 0));
  if (!(spacing > 0)) return;
  orient_ratio_ = options_.line_width_m / spacing;
  orient_z_ = T.linear().col(2);
}

double slab_orientation_factor(double r, double cos_beta) {
  const double c = std::min(1.0, std::abs(cos_beta));
  const double e = std::max(c, r * std::sqrt(std::max(0.0, 1 - c * c)));
  return std::min(1.0, r / std::sqrt(1 + r * r) / e);
}

float FrameRenderer::orientation_factor(std::uint32_t triangle) const {
  if (!(orient_ratio_ > 0)) return 1.f;
  return static_cast<float>(
      slab_orientation_factor(orient_ratio_, triangle_normals_[triangle].dot(orient_z_)));
}

void VectorFrame::clear() {
  points.clear();
  rgb.clear();
  lines.clear();
  polygon_points.clear();
  polygon_begin.clear();
  polygon_rgb.clear();
  contour_points = 0;
  contour_length_m = 0;
}

void FrameRenderer::render_vector(const Pose& T_model_display, VectorFrame& out,
                                  const Pose* previous, const Pose* next) {
  const DisplaySpec& spec = display_.spec;
  const int W = spec.width_px, H = spec.height_px;
  const double sx = W / spec.width_m;
  slice_to_pixels(T_model_display);
  out.clear();
  out.width = W;
  out.height = H;
  out.line_width_px = static_cast<float>(options_.line_width_m * sx);
  out.contour_points = contour_.points.size();

  Pose prev, nxt;
  const bool around = neighbours(T_model_display, previous, next, prev, nxt);
  set_orientation(T_model_display, around, prev, nxt);
  // Dimmed as render() dims (pixel-edge coordinates here).
  const Dimmer dimmer(options_, display_, T_model_display, around, prev, nxt);
  auto dim = [&](const Vec2d& p, std::array<float, 3> c) {
    if (!dimmer.active()) return c;
    const float f = dimmer.at(p.x() - W / 2.0, p.y() - H / 2.0);
    return std::array<float, 3>{c[0] * f, c[1] * f, c[2] * f};
  };
  const bool merge = options_.merge_runs && options_.color == ColorMode::solid;
  constexpr double kMergeTolerancePx = 0.05;
  auto emit = [&](std::uint32_t i) {
    out.points.emplace_back(static_cast<float>(px_[i].x()), static_cast<float>(px_[i].y()));
    out.rgb.push_back(dim(px_[i], point_colour(i, 0.f)));
  };
  for (const Contour::Range& r : contour_.polylines) {
    const std::uint32_t count = r.end - r.begin;
    if (count < 2) continue;
    const std::uint32_t segments = r.closed ? count : count - 1;
    auto vertex = [&](std::uint32_t m) { return r.begin + (m < count ? m : 0); };
    for (std::uint32_t k = 0; k < segments; ++k)
      out.contour_length_m += (contour_.points[vertex(k + 1)] - contour_.points[vertex(k)]).norm();
    bool all_visible = true;
    for (std::uint32_t k = 0; k < count && all_visible; ++k) all_visible = visible_[r.begin + k];
    // Visible runs: maximal chains of segments whose both ends are seen.
    for (std::uint32_t k = 0; k < segments;) {
      if (!visible_[vertex(k)] || !visible_[vertex(k + 1)]) {
        ++k;
        continue;
      }
      VectorFrame::Line line;
      line.begin = static_cast<std::uint32_t>(out.points.size());
      emit(vertex(k));
      std::uint32_t last = k;  // the last vertex emitted
      std::uint32_t e = k + 1;
      while (true) {
        // In solid colour, vertices within a twentieth of a pixel of the chord from the last
        // emitted one are left out (as render() merges them).
        const bool end_here = e >= segments || !visible_[vertex(e + 1)];
        if (!end_here && merge) {
          const Vec2d& a = px_[vertex(last)];
          const Vec2d chord = px_[vertex(e + 1)] - a;
          const double len = chord.norm();
          bool ok = len > 0 && e - last < 64;
          for (std::uint32_t m = last + 1; ok && m <= e; ++m) {
            const Vec2d d = px_[vertex(m)] - a;
            ok = std::abs(chord.x() * d.y() - chord.y() * d.x()) <= kMergeTolerancePx * len &&
                 d.dot(chord) >= 0 && d.dot(chord) <= len * len;
          }
          if (ok) {
            ++e;
            continue;
          }
        }
        if (!(r.closed && all_visible && e == segments)) emit(vertex(e));
        last = e;
        if (end_here) break;
        ++e;
      }
      line.end = static_cast<std::uint32_t>(out.points.size());
      line.closed = r.closed && all_visible && k == 0 && e >= segments;
      out.lines.push_back(line);
      k = e;
    }
  }
  if (around && options_.mode == FrameMode::slab) {
    out.polygon_begin.push_back(0);
    for_each_slab_polygon(
        T_model_display, interpolate(prev, T_model_display, 0.5),
        interpolate(T_model_display, nxt, 0.5),
        [&](const std::array<Vec2d, 8>& px, int count, const std::array<float, 3>& colour) {
          Vec2d centroid = Vec2d::Zero();
          for (int k = 0; k < count; ++k) {
            const Vec2d& p = px[static_cast<std::size_t>(k)];
            out.polygon_points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
            centroid += p;
          }
          out.polygon_begin.push_back(static_cast<std::uint32_t>(out.polygon_points.size()));
          out.polygon_rgb.push_back(dim(centroid / count, colour));
        });
  }
}

ViewCompensation view_compensation(const Mesh& model, const DisplayModel& display,
                                   const std::vector<Station>& stations, const Vec3d& camera_m,
                                   double max_angle_rad) {
  if (!(max_angle_rad > 0 && max_angle_rad < std::numbers::pi / 2))
    throw InputError(
        "the view compensation's largest viewing angle must be between 0 and 90 "
        "degrees");
  Slicer slicer(model);
  Contour contour;
  std::vector<std::size_t> lit;
  for (std::size_t i = 0; i < stations.size(); ++i)
    if (stations[i].lit) lit.push_back(i);
  if (lit.empty()) throw InputError("the sweep has no lit stations to compensate");
  // Each contour point, weighted by the contour's length it stands for: its worth to the camera
  // (falloff / (spacing d²)) and its viewing angle.
  struct Probe {
    double worth, angle, weight, spacing;
  };
  std::vector<Probe> probes;
  for (std::size_t k = 0; k < lit.size(); k += std::max<std::size_t>(1, lit.size() / 256)) {
    const std::size_t i = lit[k];
    const Pose& T = stations[i].T_model_display;
    const Pose* before = i > 0 ? &stations[i - 1].T_model_display : nullptr;
    const Pose* after = i + 1 < stations.size() ? &stations[i + 1].T_model_display : nullptr;
    Pose prev, nxt;
    if (!neighbours(T, before, after, prev, nxt)) continue;
    slicer.slice(display_plane(T), contour);
    const Pose T_display_model = T.inverse();
    for (const Contour::Range& r : contour.polylines) {
      for (std::uint32_t m = r.begin; m < r.end; ++m) {
        const std::uint32_t n = m + 1 < r.end ? m + 1 : (r.closed ? r.begin : m);
        const double w = (contour.points[n] - contour.points[m]).norm();
        const Vec3d q = T_display_model * contour.points[m];
        const double spacing = spacing_at(T, prev, nxt, Vec2d(q.x(), q.y()));
        Probe pr{0, 0, w > 0 ? w : 1e-9, spacing};
        pr.worth = view_worth(display, T, contour.points[m], camera_m, spacing, &pr.angle);
        probes.push_back(pr);
      }
    }
  }
  if (probes.empty()) throw InputError("the sweep's lit stations show no contour to compensate");
  ViewCompensation vc;
  vc.camera_m = camera_m;
  vc.max_angle_rad = max_angle_rad;
  // The gain: the smallest worth within the angle (else among all the camera sees at all).
  double gain = std::numeric_limits<double>::infinity(), seen = gain, best = 0, total = 0;
  for (const Probe& p : probes) {
    total += p.weight;
    if (p.worth > 0) seen = std::min(seen, p.worth);
    if (p.worth > 0 && p.angle <= max_angle_rad) gain = std::min(gain, p.worth);
    best = std::max(best, p.worth);
  }
  if (!std::isfinite(gain)) gain = seen;
  if (!std::isfinite(gain))
    throw InputError(
        "the camera sees no light of the sweep: it stands "
        "on the display's back side");
  vc.gain = gain;
  double clipped = 0;
  std::vector<double> spacings;
  for (const Probe& p : probes) {
    if (p.worth < gain * (1 - 1e-9)) clipped += p.weight;
    if (p.angle > vc.largest_angle_rad && p.worth > 0) vc.largest_angle_rad = p.angle;
    spacings.push_back(p.spacing);
  }
  vc.clipped = clipped / total;
  vc.dimmest = gain / best;
  std::nth_element(spacings.begin(),
                   spacings.begin() + static_cast<std::ptrdiff_t>(spacings.size() / 2),
                   spacings.end());
  vc.spacing_m = spacings[spacings.size() / 2];
  return vc;
}

double uniform_reference(const Mesh& model, const DisplayModel& display,
                         const std::vector<Station>& stations, const FrameOptions& options) {
  FrameOptions probe_options = options;
  probe_options.mode = FrameMode::contour;
  probe_options.uniform_spacing_m = 0;
  FrameRenderer probe(model, display, probe_options);
  std::vector<std::size_t> lit;
  for (std::size_t i = 0; i < stations.size(); ++i)
    if (stations[i].lit) lit.push_back(i);
  auto pose = [&](std::ptrdiff_t i) -> const Pose* {
    if (i < 0 || i >= static_cast<std::ptrdiff_t>(stations.size())) return nullptr;
    return &stations[static_cast<std::size_t>(i)].T_model_display;
  };
  double reference = 0;
  for (std::size_t k = 0; k < lit.size(); k += std::max<std::size_t>(1, lit.size() / 256)) {
    const auto i = static_cast<std::ptrdiff_t>(lit[k]);
    reference = std::max(reference, probe.max_contour_spacing(stations[lit[k]].T_model_display,
                                                              pose(i - 1), pose(i + 1)));
  }
  return reference;
}

std::uint32_t FrameRenderer::run_end(const Contour::Range& r, std::uint32_t k,
                                     std::uint32_t segments) const {
  // A fine mesh's contour has segments shorter than a pixel, and each would visit the same
  // pixels again.
  constexpr double kMergeTolerancePx = 0.05;
  constexpr std::uint32_t kMaxRun = 64;
  const std::uint32_t count = r.end - r.begin;
  auto vertex = [&](std::uint32_t m) { return r.begin + (m < count ? m : 0); };
  std::uint32_t e = k + 1;
  if (!(options_.merge_runs && options_.color == ColorMode::solid)) return e;
  const Vec2d& a = px_[vertex(k)];
  while (e < segments && e - k < kMaxRun && visible_[vertex(e + 1)]) {
    const Vec2d chord = px_[vertex(e + 1)] - a;
    const double len = chord.norm();
    bool ok = len > 0;
    for (std::uint32_t m = k + 1; ok && m <= e; ++m) {
      const Vec2d d = px_[vertex(m)] - a;
      ok = std::abs(chord.x() * d.y() - chord.y() * d.x()) <= kMergeTolerancePx * len &&
           d.dot(chord) >= 0 && d.dot(chord) <= len * len;
    }
    if (!ok) break;
    ++e;
  }
  return e;
}

void FrameRenderer::draw_segment(std::uint32_t i, std::uint32_t j, double half_width_px) {
  const int W = display_.spec.width_px, H = display_.spec.height_px;
  const Vec2d a = px_[i], b = px_[j];
  std::array<float, 3> colour = point_colour(i, 0.f);
  // Every pixel whose centre is within half the width (+ half a pixel of anti-aliasing) of the
  // segment: coverage falls linearly over the last pixel.
  const double reach = half_width_px + 0.5;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
  const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
  const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
  const Vec2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double reach2 = reach * reach;
  for (int y = y0; y <= y1; ++y) {
    // The row's pixels that can be within reach: the segment clipped to the band
    // |y' - yc| < reach, widened by reach (tighter than the box for slanted segments).
    const double yc = y + 0.5;
    double xa = a.x(), xb = b.x();
    if (std::abs(ab.y()) > 1e-12) {
      const double t0 = std::clamp((yc - reach - a.y()) / ab.y(), 0.0, 1.0);
      const double t1 = std::clamp((yc + reach - a.y()) / ab.y(), 0.0, 1.0);
      xa = a.x() + std::min(t0, t1) * ab.x();
      xb = a.x() + std::max(t0, t1) * ab.x();
    }
    const int rx0 = std::max(x0, static_cast<int>(std::floor(std::min(xa, xb) - reach)));
    const int rx1 = std::min(x1, static_cast<int>(std::ceil(std::max(xa, xb) + reach)));
    for (int x = rx0; x <= rx1; ++x) {
      const Vec2d c(x + 0.5, yc);
      const double t = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double d2 = (c - (a + t * ab)).squaredNorm();
      if (d2 >= reach2) continue;
      const float cov = static_cast<float>(std::min(1.0, reach - std::sqrt(d2)));
      const std::size_t idx = static_cast<std::size_t>(y) * W + x;
      const std::uint32_t s = slot_of(idx, colour);
      if (cov > coverage_[s]) {
        coverage_[s] = cov;
        if (options_.color == ColorMode::texture) colour = point_colour(i, static_cast<float>(t));
        colour_[s] = colour;
      }
    }
  }
}

void FrameRenderer::render(const Pose& T_model_display, Frame& out, const Pose* previous,
                           const Pose* next) {
  const DisplaySpec& spec = display_.spec;
  const int W = spec.width_px, H = spec.height_px;
  const double sx = W / spec.width_m;
  const double half_width_px = 0.5 * options_.line_width_m * sx;
  slice_to_pixels(T_model_display);
  touched_.clear();
  coverage_.clear();
  colour_.clear();
  out.contour_points = contour_.points.size();
  out.contour_length_m = 0;
  Pose prev, nxt;
  const bool around = neighbours(T_model_display, previous, next, prev, nxt);
  set_orientation(T_model_display, around, prev, nxt);
  for (const Contour::Range& r : contour_.polylines) {
    const std::uint32_t count = r.end - r.begin;
    const std::uint32_t segments = r.closed ? count : (count > 0 ? count - 1 : 0);
    auto vertex = [&](std::uint32_t m) { return r.begin + (m < count ? m : 0); };
    for (std::uint32_t k = 0; k < segments; ++k)
      out.contour_length_m += (contour_.points[vertex(k + 1)] - contour_.points[vertex(k)]).norm();
    for (std::uint32_t k = 0; k < segments;) {
      const std::uint32_t i = vertex(k);
      if (!visible_[i] || !visible_[vertex(k + 1)]) {
        ++k;
        continue;
      }
      const std::uint32_t e = run_end(r, k, segments);
      draw_segment(i, vertex(e), half_width_px);
      k = e;
    }
  }
  if (around && options_.mode == FrameMode::slab)
    draw_slab(T_model_display, interpolate(prev, T_model_display, 0.5),
              interpolate(T_model_display, nxt, 0.5));
  // Uniform brightness or view compensation.
  const Dimmer dimmer(options_, display_, T_model_display, around, prev, nxt);
  out.width = W;
  out.height = H;
  out.pixels.resize(touched_.size());
  out.rgb.resize(touched_.size());
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    const std::uint32_t idx = touched_[k];
    out.pixels[k] = idx;
    float cov = coverage_[k];
    if (dimmer.active())
      cov *= dimmer.at(idx % static_cast<std::uint32_t>(W) + 0.5 - W / 2.0,
                       idx / static_cast<std::uint32_t>(W) + 0.5 - H / 2.0);
    out.rgb[k] = {colour_[k][0] * cov, colour_[k][1] * cov, colour_[k][2] * cov};
    slot_[idx] = 0;
  }
}

}  // namespace lightpaint
