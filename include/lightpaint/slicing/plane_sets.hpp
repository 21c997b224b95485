#pragma once
// The sets of planes lightpaint measures slicing with (slice-bench, bench/, tests).
#include <cstdint>
#include <numbers>
#include <vector>

#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/plane.hpp"

namespace lightpaint {

/// `count` random planes that all cut the mesh, as in ../shared/reference/slicing.md: unit normal
/// from a normalised 3D Gaussian, offset uniform between the extreme vertices along it.
/// The same seed gives the same planes.
std::vector<Plane> random_planes(const Mesh& mesh, int count, std::uint64_t seed);

/// The consecutive planes of a display sweep: the mesh scaled so its longest side is `size_mm`,
/// planes `step_mm` apart along that side crossing the whole mesh, while the normal turns by
/// `turn_rad` in all (a curved path).
std::vector<Plane> sweep_planes(const Mesh& mesh, double size_mm = 200.0, double step_mm = 0.2,
                                double turn_rad = std::numbers::pi / 4);

}  // namespace lightpaint
