#pragma once
// A picture of a stack of contours, seen from a three-quarter view: what the light painting will
// look like in outline (the demo's contour_stack.png; the long-exposure simulation is
// exposure.hpp).
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {

/// Draws every contour with additive anti-aliased lines, coloured by its place in the stack
/// (blue at the first, red at the last), orthographic, looking along `view_dir`.
Image render_contour_stack(const std::vector<Contour>& stack, int width, int height,
                           const Vec3d& view_dir);

}  // namespace lightpaint
