#include "lightpaint/core/parse.hpp"

#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& where, const std::string& form) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(',', start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (parts.size() != count)
    throw InputError(where + " must be " + std::to_string(count) + " numbers " + form + "; got '" +
                     text + "'");
  std::vector<double> v(count);
  for (std::size_t k = 0; k < count; ++k) {
    std::size_t used = 0;
    try {
      v[k] = std::stod(parts[k], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != parts[k].size() || !std::isfinite(v[k]))
      throw InputError(where + ": '" + parts[k] + "' is not a number");
  }
  return v;
}

Pose parse_pose_mm(const std::string& text, const std::string& flag) {
  const auto v = parse_numbers(text, 6, flag, "x,y,z (mm),rx,ry,rz (rotation vector, rad)");
  return pose_from_ur({v[0] / 1000, v[1] / 1000, v[2] / 1000, v[3], v[4], v[5]});
}

std::string pose_mm_text(const Pose& T) {
  const URPose u = ur_from_pose(T);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.1f,%.1f,%.1f,%.5f,%.5f,%.5f", u[0] * 1000, u[1] * 1000,
                u[2] * 1000, u[3], u[4], u[5]);
  return buf;
}

Vec3d parse_vec3(const std::string& text, const std::string& flag) {
  std::stringstream in(text);
  Vec3d v;
  char comma1 = 0, comma2 = 0;
  in >> v.x() >> comma1 >> v.y() >> comma2 >> v.z();
  std::string rest;
  if (!in || comma1 != ',' || comma2 != ',' || (in >> rest) || !v.allFinite()) {
    throw InputError(flag + " takes three finite numbers separated by commas, like 0,0,1; got '" +
                     text + "'");
  }
  return v;
}

// "x", "-y", ... or a direction "X,Y,Z" in model coordinates.
Vec3d parse_up(const std::string& text) {
  static const std::pair<const char*, Vec3d> kAxes[] = {
      {"x", Vec3d::UnitX()},   {"y", Vec3d::UnitY()},   {"z", Vec3d::UnitZ()},
      {"-x", -Vec3d::UnitX()}, {"-y", -Vec3d::UnitY()}, {"-z", -Vec3d::UnitZ()}};
  for (const auto& [name, axis] : kAxes) {
    if (text == name) return axis;
  }
  if (text.find(',') == std::string::npos) {
    throw InputError("--up must be x, y, z, -x, -y, -z or a direction X,Y,Z, got '" + text + "'");
  }
  const Vec3d v = parse_vec3(text, "--up");
  if (!(v.norm() > 1e-9)) throw InputError("--up must be a non-zero direction, got '" + text + "'");
  return v;
}

std::pair<int, int> parse_image_size(const std::string& text) {
  const auto x = text.find('x');
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t a = 0, b = 0;
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError("--image-size " + text + ": write it as WIDTHxHEIGHT, e.g. 1920x1080");
  }
  if (w < 16 || h < 16 || w > 16384 || h > 16384)
    throw InputError("--image-size " + text + ": each side must be 16 to 16384 pixels");
  return {w, h};
}

}  // namespace lightpaint
