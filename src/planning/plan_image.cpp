#include "lightpaint/planning/plan_image.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace lightpaint {

Image render_plan(const Plan& plan, const Mesh& mesh, int width, int height) {
  // View along the thinnest OBB axis: the major and middle axes span the picture.
  const Vec3d right = plan.obb.axes.col(0), up = plan.obb.axes.col(1), depth = plan.obb.axes.col(2);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto extend = [&](const Vec3d& p) {
    x0 = std::min(x0, p.dot(right)), x1 = std::max(x1, p.dot(right));
    y0 = std::min(y0, p.dot(up)), y1 = std::max(y1, p.dot(up));
  };
  for (const Vec3d& p : mesh.positions) extend(p);
  for (const Station& st : plan.stations) extend(st.T_model_display.translation());
  const double scale =
      0.9 * std::min(width / std::max(x1 - x0, 1e-12), height / std::max(y1 - y0, 1e-12));
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  constexpr int kShift = 4;  // sub-pixel precision of OpenCV's drawing
  auto px = [&](const Vec3d& p) {
    return cv::Point(
        static_cast<int>(std::lround((0.5 * width + scale * (p.dot(right) - cx)) * (1 << kShift))),
        static_cast<int>(std::lround((0.5 * height - scale * (p.dot(up) - cy)) * (1 << kShift))));
  };
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(24, 24, 24));
  // The model, shaded by its normals, far triangles first.
  std::vector<std::uint32_t> order(mesh.triangles.size());
  std::iota(order.begin(), order.end(), 0u);
  std::vector<double> key(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Triangle& t = mesh.triangles[i];
    key[i] = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]).dot(depth);
  }
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return key[a] > key[b]; });
  const Vec3d light = (-depth + 0.5 * up + 0.3 * right).normalized();
  for (std::uint32_t i : order) {
    const Triangle& t = mesh.triangles[i];
    const Vec3d& a = mesh.positions[t[0]];
    const Vec3d& b = mesh.positions[t[1]];
    const Vec3d& c = mesh.positions[t[2]];
    const Vec3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0)) continue;
    const double shade = 0.25 + 0.5 * std::abs(n.dot(light) / len);
    const cv::Point pts[3] = {px(a), px(b), px(c)};
    const int g = static_cast<int>(255 * shade);
    cv::fillConvexPoly(img, pts, 3, cv::Scalar(g, g, g), cv::LINE_AA, kShift);
  }
  auto polyline = [&](const std::vector<Vec3d>& pts, const cv::Scalar& color, int thickness) {
    for (std::size_t i = 1; i < pts.size(); ++i) {
      cv::line(img, px(pts[i - 1]), px(pts[i]), color, thickness, cv::LINE_AA, kShift);
    }
  };
  // Skeleton (blue), pruned branches (green), added branches (cyan), backbone (red).
  const Skeleton& sk = plan.skeleton;
  for (auto [a, b] : sk.edges) {
    cv::line(img, px(sk.points[a]), px(sk.points[b]), cv::Scalar(220, 120, 40), 1, cv::LINE_AA,
             kShift);
  }
  auto branch_points = [&](std::uint32_t bi) {
    std::vector<Vec3d> pts;
    for (std::uint32_t i : plan.branches.branches[bi].points) pts.push_back(sk.points[i]);
    return pts;
  };
  for (std::uint32_t bi : plan.backbone.pruned)
    polyline(branch_points(bi), cv::Scalar(60, 200, 60), 3);
  for (std::uint32_t bi : plan.backbone.added)
    polyline(branch_points(bi), cv::Scalar(220, 220, 40), 3);
  polyline(plan.backbone.points, cv::Scalar(40, 40, 230), 3);
  // The path through the display centres (yellow), and a few display rectangles (white).
  std::vector<Vec3d> path;
  for (const Station& st : plan.stations) path.push_back(st.T_model_display.translation());
  polyline(path, cv::Scalar(40, 220, 250), 2);
  std::vector<std::size_t> lit;
  for (std::size_t k = 0; k < plan.stations.size(); ++k) {
    if (plan.stations[k].lit) lit.push_back(k);
  }
  // The part of the display that lights up (the rectangle every cross-section fits in).
  const double hw = 0.5 * plan.content_extent_m.x(), hh = 0.5 * plan.content_extent_m.y();
  for (int i = 0; i < 7 && !lit.empty(); ++i) {
    const Station& st = plan.stations[lit[(lit.size() - 1) * i / 6]];
    const Pose& T = st.T_model_display;
    const Vec3d c[4] = {T * Vec3d(-hw, -hh, 0), T * Vec3d(hw, -hh, 0), T * Vec3d(hw, hh, 0),
                        T * Vec3d(-hw, hh, 0)};
    for (int k = 0; k < 4; ++k) {
      cv::line(img, px(c[k]), px(c[(k + 1) % 4]), cv::Scalar(250, 250, 250), 1, cv::LINE_AA,
               kShift);
    }
  }
  const std::string legend[] = {"skeleton", "pruned", "added", "backbone", "path", "lit display"};
  const cv::Scalar colors[] = {cv::Scalar(220, 120, 40), cv::Scalar(60, 200, 60),
                               cv::Scalar(220, 220, 40), cv::Scalar(40, 40, 230),
                               cv::Scalar(40, 220, 250), cv::Scalar(250, 250, 250)};
  for (int i = 0; i < 6; ++i) {
    cv::putText(img, legend[i], cv::Point(12, 24 + 22 * i), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                colors[i], 1, cv::LINE_AA);
  }
  Image out;
  out.width = width;
  out.height = height;
  out.rgba.resize(static_cast<std::size_t>(width) * height * 4);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const cv::Vec3b& bgr = img.at<cv::Vec3b>(y, x);
      std::uint8_t* p = &out.rgba[(static_cast<std::size_t>(y) * width + x) * 4];
      p[0] = bgr[2], p[1] = bgr[1], p[2] = bgr[0], p[3] = 255;
    }
  }
  return out;
}

}  // namespace lightpaint
