#include "lightpaint/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

Vec3d PinholeCamera::project(const Vec3d& p_model) const {
  const Vec3d p = T_model_camera.inverse() * p_model;
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy, p.z()};
}

PinholeCamera full_frame_camera(int width, int height, double focal_mm) {
  if (width < 16 || height < 16 || width > 16384 || height > 16384)
    throw InputError("the image size must be between 16 and 16384 pixels a side, not " +
                     std::to_string(width) + "x" + std::to_string(height));
  if (!(focal_mm > 1 && focal_mm < 2000))
    throw InputError("the focal length must be between 1 and 2000 mm");
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = width * focal_mm / 36.0;
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  return c;
}

View parse_view(std::string_view name) {
  if (name == "front") return View::front;
  if (name == "three-quarter") return View::three_quarter;
  if (name == "side") return View::side;
  if (name == "top") return View::top;
  throw InputError("unknown view \"" + std::string(name) +
                   "\": use front, three-quarter, side or top (or --camera-pose)");
}

std::string_view to_string(View view) {
  switch (view) {
    case View::front:
      return "front";
    case View::three_quarter:
      return "three-quarter";
    case View::side:
      return "side";
    case View::top:
      return "top";
  }
  return "?";
}

std::vector<View> parse_views(std::string_view names) {
  std::vector<View> views;
  while (!names.empty()) {
    const std::size_t comma = names.find(',');
    views.push_back(parse_view(names.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    names.remove_prefix(comma + 1);
    if (names.empty()) throw InputError("a view name is missing after the last comma");
  }
  return views;
}

Viewpoint named_viewpoint(View view) {
  constexpr double deg = std::numbers::pi / 180;
  switch (view) {
    case View::front:
      return {};
    case View::three_quarter:
      return {35 * deg, 15 * deg, 1};
    case View::side:
      return {60 * deg, 0, 1};
    case View::top:
      return {0, 60 * deg, 1};
  }
  return {};
}

void place_camera(PinholeCamera& camera, View view, const std::vector<Vec3d>& model_points,
                  const std::vector<Station>& stations, const Vec3d& up_model) {
  place_camera(camera, named_viewpoint(view), model_points, stations, up_model);
}

double place_camera(PinholeCamera& camera, const Viewpoint& viewpoint,
                    const std::vector<Vec3d>& model_points, const std::vector<Station>& stations,
                    const Vec3d& up_model) {
  if (model_points.empty()) throw InputError("the model has no points to frame");
  // The sweep's mean direction of travel (display z) and screen vertical (display y, down).
  Vec3d z = Vec3d::Zero(), y = Vec3d::Zero();
  for (const Station& s : stations) {
    if (!s.lit) continue;
    z += s.T_model_display.linear().col(2);
    y += s.T_model_display.linear().col(1);
  }
  if (!(z.norm() > 0)) throw InputError("the plan has no lit stations to look along");
  z.normalize();
  // The camera stands upright in the world (its down along -up) unless it looks nearly along
  // the vertical; then the screen's vertical serves.
  Vec3d world_down = -up_model.normalized();
  if (!(up_model.norm() > 0) || std::abs(world_down.dot(z)) > 0.95) world_down = y.normalized();
  y = world_down - world_down.dot(z) * z;
  if (!(y.norm() > 1e-6)) y = z.unitOrthogonal();
  y.normalize();
  Vec3d x = y.cross(z);

  // The box's centre and the farthest point from it.
  AABB box;
  for (const Vec3d& p : model_points) box.add(p);
  const Vec3d centre = box.center();
  double radius = 0;
  for (const Vec3d& p : model_points) radius = std::max(radius, (p - centre).norm());

  const double yaw = viewpoint.yaw_rad, pitch = viewpoint.pitch_rad;
  // Up on the screen is -y. Looking down means the viewing direction gains a +y (downward)
  // component, the camera rising towards -y.
  const Eigen::AngleAxisd turn(yaw, -y);
  Vec3d forward = turn * z;
  const Vec3d right = turn * x;
  forward = Eigen::AngleAxisd(-pitch, right) * forward;  // about x, +angle would look up
  const Vec3d down = forward.cross(right);

  // The nearest distance at which every point is inside 90% of the image's half-widths.
  const double tan_x = 0.9 * camera.width / (2 * camera.fx);
  const double tan_y = 0.9 * camera.height / (2 * camera.fy);
  double distance = 0;
  for (const Vec3d& p : model_points) {
    const Vec3d d = p - centre;
    const double along = d.dot(forward);
    distance = std::max({distance, std::abs(d.dot(right)) / tan_x - along,
                         std::abs(d.dot(down)) / tan_y - along, radius * 1.05});
  }
  distance *= std::max(viewpoint.distance_factor, 1e-3);
  Pose T = Pose::Identity();
  T.linear().col(0) = right.normalized();
  T.linear().col(1) = down.normalized();
  T.linear().col(2) = forward.normalized();
  T.translation() = centre - distance * forward;
  camera.T_model_camera = T;
  return distance;
}

}  // namespace lightpaint
