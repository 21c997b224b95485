#include "lightpaint/render/contour_stack.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "lightpaint/core/error.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {
namespace {

struct Canvas {
  int w, h;
  std::vector<float> rgb;
  void add(int x, int y, float a, const float c[3]) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    float* p = &rgb[(static_cast<std::size_t>(y) * w + x) * 3];
    for (int k = 0; k < 3; ++k) p[k] += a * c[k];
  }
  // Xiaolin Wu's anti-aliased line, additive (light adds up in a long exposure).
  void line(double x0, double y0, double x1, double y1, const float c[3]) {
    const bool steep = std::abs(y1 - y0) > std::abs(x1 - x0);
    if (steep) std::swap(x0, y0), std::swap(x1, y1);
    if (x0 > x1) std::swap(x0, x1), std::swap(y0, y1);
    const double dx = x1 - x0;
    const double gradient = dx < 1e-12 ? 0.0 : (y1 - y0) / dx;
    for (int x = static_cast<int>(std::round(x0)); x <= static_cast<int>(std::round(x1)); ++x) {
      const double y = y0 + gradient * (x - x0);
      const int yi = static_cast<int>(std::floor(y));
      const float f = static_cast<float>(y - yi);
      if (steep) {
        add(yi, x, 1.f - f, c);
        add(yi + 1, x, f, c);
      } else {
        add(x, yi, 1.f - f, c);
        add(x, yi + 1, f, c);
      }
    }
  }
};

}  // namespace

Image render_contour_stack(const std::vector<Contour>& stack, int width, int height,
                           const Vec3d& view_dir) {
  const Vec3d d = view_dir.normalized();
  const Vec3d up_hint = std::abs(d.z()) < 0.95 ? Vec3d::UnitZ() : Vec3d::UnitY();
  const Vec3d right = d.cross(up_hint).normalized();
  const Vec3d up = right.cross(d);
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  for (const Contour& c : stack) {
    for (const Vec3d& p : c.points) {
      min_x = std::min(min_x, p.dot(right));
      max_x = std::max(max_x, p.dot(right));
      min_y = std::min(min_y, p.dot(up));
      max_y = std::max(max_y, p.dot(up));
    }
  }
  Canvas canvas{width, height, std::vector<float>(static_cast<std::size_t>(width) * height * 3)};
  if (min_x < max_x || min_y < max_y) {
    const double scale = 0.9 * std::min(width / std::max(max_x - min_x, 1e-12),
                                        height / std::max(max_y - min_y, 1e-12));
    const double cx = 0.5 * (min_x + max_x), cy = 0.5 * (min_y + max_y);
    auto px = [&](const Vec3d& p) { return 0.5 * width + scale * (p.dot(right) - cx); };
    auto py = [&](const Vec3d& p) { return 0.5 * height - scale * (p.dot(up) - cy); };
    for (std::size_t s = 0; s < stack.size(); ++s) {
      const float f = stack.size() > 1 ? static_cast<float>(s) / (stack.size() - 1) : 0.f;
      const float color[3] = {0.25f + 0.75f * f, 0.45f, 1.0f - 0.75f * f};
      const Contour& c = stack[s];
      for (const Contour::Range& r : c.polylines) {
        const std::uint32_t last = r.closed ? r.end : r.end - 1;
        for (std::uint32_t i = r.begin; i < last; ++i) {
          const Vec3d& a = c.points[i];
          const Vec3d& b = c.points[i + 1 < r.end ? i + 1 : r.begin];
          canvas.line(px(a), py(a), px(b), py(b), color);
        }
      }
    }
  }
  // Tone map: light saturates like film, 1 - exp(-k x).
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t i = 0; i < static_cast<std::size_t>(width) * height; ++i) {
    for (int k = 0; k < 3; ++k) {
      const float v = 1.f - std::exp(-1.5f * canvas.rgb[3 * i + k]);
      img.rgba[4 * i + k] = static_cast<std::uint8_t>(std::lround(255.f * v));
    }
    img.rgba[4 * i + 3] = 255;
  }
  return img;
}

StationSlices slice_lit_stations(const Mesh& model, const std::vector<Station>& stations,
                                 std::size_t count,
                                 const std::function<void(std::size_t done)>& progress) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  };
  std::vector<const Station*> lit;
  for (const Station& s : stations)
    if (s.lit) lit.push_back(&s);
  if (lit.empty()) throw InputError("the plan has no lit station");
  if (count < 2) throw InputError("slice at least 2 stations");
  StationSlices r;
  auto t0 = Clock::now();
  Slicer slicer(model);
  r.build_ms = ms(t0);
  r.method = std::string(to_string(slicer.method()));
  r.contours.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Pose& T = lit[(lit.size() - 1) * i / (count - 1)]->T_model_display;
    const Vec3d n = T.linear().col(2);
    t0 = Clock::now();
    slicer.slice(Plane{n, n.dot(T.translation())}, r.contours[i]);
    r.slice_ms += ms(t0);
    if (progress) progress(i + 1);
  }
  return r;
}

}  // namespace lightpaint
