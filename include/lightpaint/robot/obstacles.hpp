#pragma once
// obstacles.json: what else stands in the robot's cell, as boxes in its base frame, for the
// collision check of a sweep (lightpaint program --obstacles; format in docs/robot.md).
#include <filesystem>
#include <vector>

#include "lightpaint/robot/collision.hpp"

namespace lightpaint {

/// Reads the boxes of an obstacles file (millimetres and a rotation vector in radians, as UR
/// poses). Throws InputError naming the file, the box and the field for anything malformed.
std::vector<NamedBox> read_obstacles(const std::filesystem::path& path);

}  // namespace lightpaint
