#include "lightpaint/robot/pose_log.hpp"

#include <array>
#include <cmath>
#include <fstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint {
namespace {

constexpr const char* kHeader = "t_s,x_mm,y_mm,z_mm,rx,ry,rz";

std::string trim(std::string t) {
  while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
  return t;
}

// Seven comma-separated finite numbers, or an InputError that says where.
std::array<double, 7> row(const std::string& line, const std::string& where) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(',', start);
    parts.push_back(line.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (parts.size() != 7)
    throw InputError(where + " must be 7 numbers " + kHeader + "; got '" + line + "'");
  std::array<double, 7> v{};
  for (std::size_t k = 0; k < 7; ++k) {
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

}  // namespace

std::vector<LoggedPose> read_pose_log(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the pose log " + name + ": no such file or no access");
  std::string line;
  if (!std::getline(in, line) || trim(line) != kHeader)
    throw InputError(name + ": the first line must be the header " + kHeader);
  std::vector<LoggedPose> log;
  for (int number = 2; std::getline(in, line); ++number) {
    line = trim(line);
    if (line.empty()) continue;
    const std::string where = name + " line " + std::to_string(number);
    const std::array<double, 7> v = row(line, where);
    if (!log.empty() && !(v[0] > log.back().t_s))
      throw InputError(where + ": the time " + std::to_string(v[0]) +
                       " s does not increase; the log must be in time order");
    log.push_back({v[0], pose_from_ur({v[1] / 1000, v[2] / 1000, v[3] / 1000, v[4], v[5], v[6]})});
  }
  if (log.size() < 2) throw InputError(name + ": the pose log needs at least two samples");
  return log;
}

}  // namespace lightpaint
