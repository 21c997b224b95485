#include "cli.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint::cli {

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

void print_json(const nlohmann::json& j) {
  std::cout << json_text(j, 2) << "\n";
}

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json to_json(const Vec3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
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

void refuse_empty_and_non_finite(const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0 || opt->get_type_size() == 0) continue;  // not given, or a flag
    const std::string type = opt->get_type_name();
    const bool number = type == "FLOAT" || type == "INT" || type == "UINT";
    for (const std::string& r : opt->results()) {
      if (number && r.find_first_not_of(" \t") != std::string::npos) {
        // NaN and the infinities parse as numbers: no flag means them (0 is "none" or "without
        // end" where a flag has that).
        char* end = nullptr;
        const double v = std::strtod(r.c_str(), &end);
        if (end != r.c_str() && !std::isfinite(v))
          throw InputError(opt->get_name(false, true) + " " + r + ": give a finite number");
        continue;
      }
      if (r.find_first_not_of(" \t") != std::string::npos) continue;
      const std::string name = opt->get_name(false, true);
      throw InputError(name +
                       " was given an empty value: " + (number ? "give a number" : "give one") +
                       (opt->get_positional() ? "" : " or leave the flag out"));
    }
  }
  for (const CLI::App* sub : app.get_subcommands()) refuse_empty_and_non_finite(*sub);
}

std::string data_dir() {
  // Installed: <prefix>/bin/lightpaint finds <prefix>/share/lightpaint/data. Otherwise the
  // program runs from its build tree and the source tree's data/ is the one.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / LIGHTPAINT_INSTALLED_DATA;
    if (std::filesystem::is_directory(installed, ec)) return installed.string();
  }
  return LIGHTPAINT_DATA_DIR;
}

std::string default_model_path() {
  return data_dir() + "/ChineseDragon-10kv.off";
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  if (tty_) std::fprintf(stderr, "\r\033[K");
}

void Progress::update(std::size_t done) {
  if (!tty_ || total_ == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const int width = 30;
  const int filled = static_cast<int>(width * done / total_);
  std::fprintf(stderr, "\r%s [%s%s] %zu/%zu", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total_);
  std::fflush(stderr);
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace lightpaint::cli
