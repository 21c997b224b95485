#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace lightpaint {

using Vec2f = Eigen::Vector2f;
using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;
using Mat4d = Eigen::Matrix4d;

/// Three vertex indices, counter-clockwise seen from outside for an outward-oriented mesh.
using Triangle = std::array<std::uint32_t, 3>;

}  // namespace lightpaint
