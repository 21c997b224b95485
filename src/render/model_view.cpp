#include "lightpaint/render/model_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lightpaint {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kNear = 0.001;  // m

std::uint8_t srgb8(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  const double s = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(s * 255));
}
}  // namespace

ModelView::ModelView(const Mesh& mesh, const PinholeCamera& camera) : camera_(camera) {
  const int W = camera.width, H = camera.height;
  depth_.assign(static_cast<std::size_t>(W) * H, kInf);
  shade_.assign(depth_.size(), -1.f);
  // Vertex normals, area-weighted, in the camera frame.
  const Pose T_camera_model = camera.T_model_camera.inverse();
  std::vector<Vec3d> pc(mesh.positions.size()), normal(mesh.positions.size(), Vec3d::Zero());
  for (std::size_t i = 0; i < pc.size(); ++i) pc[i] = T_camera_model * mesh.positions[i];
  for (const Triangle& t : mesh.triangles) {
    const Vec3d n = (pc[t[1]] - pc[t[0]]).cross(pc[t[2]] - pc[t[0]]);
    for (int k = 0; k < 3; ++k) normal[t[static_cast<std::size_t>(k)]] += n;
  }
  for (Vec3d& n : normal)
    if (n.norm() > 0) n.normalize();

  for (const Triangle& t : mesh.triangles) {
    const Vec3d& a = pc[t[0]];
    const Vec3d& b = pc[t[1]];
    const Vec3d& c = pc[t[2]];
    if (a.z() < kNear || b.z() < kNear || c.z() < kNear) continue;
    // Pixel-edge image coordinates (pixel (i, j) covers [i, i + 1)).
    auto img = [&](const Vec3d& p) {
      return Vec2d(camera.fx * p.x() / p.z() + camera.cx + 0.5,
                   camera.fy * p.y() / p.z() + camera.cy + 0.5);
    };
    const Vec2d A = img(a), B = img(b), C = img(c);
    const double area = (B - A).x() * (C - A).y() - (B - A).y() * (C - A).x();
    if (!(std::abs(area) > 1e-12)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({A.x(), B.x(), C.x()}))));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({A.x(), B.x(), C.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({A.y(), B.y(), C.y()}))));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({A.y(), B.y(), C.y()}))));
    if (x0 > x1 || y0 > y1) continue;
    const double iza = 1 / a.z(), izb = 1 / b.z(), izc = 1 / c.z();
    const Vec3d& na = normal[t[0]];
    const Vec3d& nb = normal[t[1]];
    const Vec3d& nc = normal[t[2]];
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2d p(x + 0.5, y + 0.5);
        // Barycentric coordinates in the image; the top-left rule is not needed for a depth
        // buffer (a pixel on a shared edge is written twice with the same depth).
        const double w0 = ((B - p).x() * (C - p).y() - (B - p).y() * (C - p).x()) / area;
        const double w1 = ((C - p).x() * (A - p).y() - (C - p).y() * (A - p).x()) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const double iz = w0 * iza + w1 * izb + w2 * izc;  // 1/z is linear in the image
        const float z = static_cast<float>(1 / iz);
        const std::size_t idx = static_cast<std::size_t>(y) * W + x;
        if (z >= depth_[idx]) continue;
        depth_[idx] = z;
        // Perspective-correct interpolation of the normal, against the ray through the pixel.
        const Vec3d n = (w0 * iza * na + w1 * izb * nb + w2 * izc * nc) / iz;
        const Vec3d ray((x + 0.5 - 0.5 - camera.cx) / camera.fx,
                        (y + 0.5 - 0.5 - camera.cy) / camera.fy, 1);
        const double nn = n.norm();
        shade_[idx] = nn > 0 ? static_cast<float>(std::abs(n.dot(ray)) / (nn * ray.norm())) : 1.f;
      }
    }
  }
  covered_ = static_cast<std::size_t>(
      std::count_if(depth_.begin(), depth_.end(), [](float z) { return z < kInf; }));
}

bool ModelView::covered(int x, int y) const {
  return depth(x, y) < kInf;
}

bool ModelView::visible(const Vec3d& p_model) const {
  const Vec3d q = camera_.project(p_model);
  if (!(q.z() > kNear)) return false;
  // The 2 x 2 pixel centres around the image point.
  const double u = q.x(), v = q.y();
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  if (x0 < -1 || y0 < -1 || x0 >= camera_.width || y0 >= camera_.height) return false;
  float deepest = 0;
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) {
      const int x = std::clamp(x0 + dx, 0, camera_.width - 1);
      const int y = std::clamp(y0 + dy, 0, camera_.height - 1);
      deepest = std::max(deepest, depth(x, y));
    }
  const double footprint = q.z() / camera_.fx;  // one pixel at that depth, m
  return q.z() <= deepest + std::max(0.0005, 2 * footprint);
}

Image ModelView::shaded() const {
  Image img;
  img.width = camera_.width;
  img.height = camera_.height;
  img.rgba.assign(static_cast<std::size_t>(img.width) * img.height * 4, 0);
  for (std::size_t i = 0; i < shade_.size(); ++i) {
    std::uint8_t* p = &img.rgba[4 * i];
    p[3] = 255;
    if (shade_[i] < 0) continue;
    const std::uint8_t g = srgb8(0.08 + 0.72 * shade_[i]);  // ambient + Lambert, never white
    p[0] = p[1] = p[2] = g;
  }
  return img;
}

}  // namespace lightpaint
