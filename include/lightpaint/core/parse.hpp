#pragma once
// Numbers from text, for the command line and the CSV files lightpaint reads.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// Exactly `count` comma-separated finite numbers; throws InputError naming `where` (a flag, or a
/// file and line), the count and `form` (what they are, e.g. "k1,k2,p1,p2,k3") otherwise.
std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& where, const std::string& form);

/// Parses "x,y,z"; throws InputError naming the flag otherwise.
Vec3d parse_vec3(const std::string& text, const std::string& flag);
/// --up: "x", "y", "z", "-x", "-y", "-z" or a direction "X,Y,Z"; throws InputError otherwise.
Vec3d parse_up(const std::string& text);

/// A pose as the pendant shows it, "x,y,z,rx,ry,rz" (millimetres, rotation vector in radians);
/// throws InputError naming the flag otherwise.
Pose parse_pose_mm(const std::string& text, const std::string& flag);
/// The pose as parse_pose_mm reads it: "x,y,z,rx,ry,rz" in mm and radians.
std::string pose_mm_text(const Pose& T);

/// --image-size WIDTHxHEIGHT, 16 to 16384 pixels a side.
std::pair<int, int> parse_image_size(const std::string& text);

}  // namespace lightpaint
