#include "lightpaint/robot/obstacles.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

namespace {
Vec3d triple(const nlohmann::json& j, const std::string& where, const std::string& key) {
  if (!j.contains(key)) throw InputError(where + " has no \"" + key + "\": give it as [x, y, z]");
  const nlohmann::json& v = j.at(key);
  if (!v.is_array() || v.size() != 3)
    throw InputError(where + ": \"" + key + "\" must be three numbers [x, y, z]");
  Vec3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<std::size_t>(i)].is_number() ||
        !std::isfinite(v[static_cast<std::size_t>(i)].get<double>()))
      throw InputError(where + ": \"" + key + "\" must be three finite numbers");
    out[i] = v[static_cast<std::size_t>(i)].get<double>();
  }
  return out;
}
}  // namespace

std::vector<NamedBox> read_obstacles(const std::filesystem::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError("cannot read the obstacles file " + path.string() + ": check the path");
  std::stringstream ss;
  ss << f.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + " is not valid JSON (" + e.what() +
                     "): see docs/robot.md for the obstacles file");
  }
  if (!j.is_object() || !j.contains("boxes") || !j.at("boxes").is_array())
    throw InputError(path.string() +
                     " has no \"boxes\" list: write {\"boxes\": [{\"name\": ..., \"center_mm\": "
                     "[x, y, z], \"size_mm\": [sx, sy, sz]}]} (docs/robot.md)");
  std::vector<NamedBox> out;
  std::size_t index = 0;
  for (const nlohmann::json& b : j.at("boxes")) {
    const std::string where = path.string() + ", box " + std::to_string(index++);
    if (!b.is_object()) throw InputError(where + " is not an object");
    NamedBox nb;
    nb.name = b.contains("name") && b.at("name").is_string() ? b.at("name").get<std::string>()
                                                             : "obstacle " + std::to_string(index);
    const Vec3d c = triple(b, where, "center_mm") / 1000;
    const Vec3d size = triple(b, where, "size_mm") / 1000;
    if (!(size.minCoeff() > 0))
      throw InputError(where + ": \"size_mm\" must be three positive lengths");
    Vec3d rv = Vec3d::Zero();
    if (b.contains("rotation_vector_rad")) rv = triple(b, where, "rotation_vector_rad");
    nb.box.half_extent = size / 2;
    nb.box.T_frame_box.translation() = c;
    nb.box.T_frame_box.linear() = rotation_from_vector(rv);
    out.push_back(std::move(nb));
  }
  return out;
}

}  // namespace lightpaint
