#include "lightpaint/render/frame.hpp"

#include <algorithm>
#include <cmath>

#include "lightpaint/core/error.hpp"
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

namespace {
float srgb_to_linear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

std::uint8_t srgb8(float linear) {
  const float c = std::clamp(linear, 0.f, 1.f);
  const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(s * 255));
}
}  // namespace

Image Frame::to_image() const {
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.assign(static_cast<std::size_t>(width) * height * 4, 0);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    std::uint8_t* p = &img.rgba[static_cast<std::size_t>(pixels[k]) * 4];
    for (int c = 0; c < 3; ++c) p[c] = srgb8(rgb[k][static_cast<std::size_t>(c)]);
  }
  return img;
}

FrameRenderer::FrameRenderer(const Mesh& model, const DisplayModel& display,
                             const FrameOptions& options)
    : mesh_(model), display_(display), options_(options), slicer_(model) {
  if (!(options.line_width_m > 0) || options.line_width_m > 0.05)
    throw InputError("the line width must be between 0 and 50 mm");
  if (options.color == ColorMode::texture && !(model.has_uv() && model.has_texture()))
    throw InputError("colour mode texture needs a model with texture coordinates and a texture");
  const auto n = static_cast<std::size_t>(display.spec.width_px) * display.spec.height_px;
  slot_.assign(n, 0);
  if (options.color == ColorMode::normal) {
    triangle_normals_.reserve(model.triangles.size());
    for (const Triangle& t : model.triangles) {
      const Vec3d& a = model.positions[t[0]];
      const Vec3d n3 = (model.positions[t[1]] - a).cross(model.positions[t[2]] - a);
      triangle_normals_.push_back(n3.norm() > 0 ? Vec3d(n3.normalized()) : Vec3d::UnitZ());
    }
  }
}

Frame FrameRenderer::render(const Pose& T_model_display) {
  Frame f;
  render(T_model_display, f);
  return f;
}

void FrameRenderer::render(const Pose& T_model_display, Frame& out) {
  const DisplaySpec& spec = display_.spec;
  const int W = spec.width_px, H = spec.height_px;
  const Vec3d normal = T_model_display.linear().col(2);
  Plane plane;
  plane.normal = normal;
  plane.offset = normal.dot(T_model_display.translation());
  slicer_.slice(plane, contour_);

  // Model frame -> display pixels (pixel-edge coordinates: pixel (i, j) covers [i, i+1)).
  const Pose T_display_model = T_model_display.inverse();
  const double sx = W / spec.width_m, sy = H / spec.height_m;
  const double half_width_px = 0.5 * options_.line_width_m * sx;
  auto to_px = [&](const Vec3d& p) {
    const Vec3d q = T_display_model * p;
    return Vec2d(q.x() * sx + W / 2.0, q.y() * sy + H / 2.0);
  };
  touched_.clear();
  coverage_.clear();
  colour_.clear();
  out.contour_points = contour_.points.size();
  out.contour_length_m = 0;

  px_.resize(contour_.points.size());
  for (std::size_t i = 0; i < contour_.points.size(); ++i) px_[i] = to_px(contour_.points[i]);
  // In solid colour, runs of segments that stay within a twentieth of a pixel of one chord are
  // drawn as that chord: a fine mesh's contour has segments shorter than a pixel, and each would
  // visit the same pixels again.
  const bool merge = options_.merge_runs && options_.color == ColorMode::solid;
  constexpr double kMergeTolerancePx = 0.05;
  constexpr std::uint32_t kMaxRun = 64;

  for (const Contour::Range& r : contour_.polylines) {
    const std::uint32_t count = r.end - r.begin;
    const std::uint32_t segments = r.closed ? count : (count > 0 ? count - 1 : 0);
    auto vertex = [&](std::uint32_t m) { return r.begin + (m < count ? m : 0); };
    for (std::uint32_t k = 0; k < segments; ++k)
      out.contour_length_m += (contour_.points[vertex(k + 1)] - contour_.points[vertex(k)]).norm();
    for (std::uint32_t k = 0; k < segments;) {
      const std::uint32_t i = vertex(k);
      std::uint32_t e = k + 1;  // the run's last vertex
      if (merge) {
        while (e < segments && e - k < kMaxRun) {
          const Vec2d& a = px_[i];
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
      }
      const std::uint32_t j = vertex(e);
      k = e;
      const Vec2d a = px_[i], b = px_[j];
      const SegmentSource& src = contour_.sources[i];
      std::array<float, 3> colour = options_.solid_rgb;
      if (options_.color == ColorMode::normal) {
        const Vec3d& n = triangle_normals_[src.triangle];
        colour = {static_cast<float>(0.5 * (n.x() + 1)), static_cast<float>(0.5 * (n.y() + 1)),
                  static_cast<float>(0.5 * (n.z() + 1))};
      }
      // Every pixel whose centre is within half the width (+ half a pixel of anti-aliasing) of
      // the segment: coverage falls linearly over the last pixel.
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
          std::uint32_t& slot = slot_[idx];
          if (slot == 0) {
            touched_.push_back(static_cast<std::uint32_t>(idx));
            coverage_.push_back(0.f);
            colour_.push_back(colour);
            slot = static_cast<std::uint32_t>(touched_.size());
          }
          if (cov > coverage_[slot - 1]) {
            coverage_[slot - 1] = cov;
            if (options_.color == ColorMode::texture) {
              // Texture images hold sRGB values; the display's light is linear.
              const auto rgba = segment_color(mesh_, src, static_cast<float>(t));
              colour = {srgb_to_linear(rgba[0]), srgb_to_linear(rgba[1]), srgb_to_linear(rgba[2])};
            }
            colour_[slot - 1] = colour;
          }
        }
      }
    }
  }
  out.width = W;
  out.height = H;
  out.pixels.resize(touched_.size());
  out.rgb.resize(touched_.size());
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    const std::uint32_t idx = touched_[k];
    out.pixels[k] = idx;
    const float cov = coverage_[k];
    out.rgb[k] = {colour_[k][0] * cov, colour_[k][1] * cov, colour_[k][2] * cov};
    slot_[idx] = 0;
  }
}

}  // namespace lightpaint
