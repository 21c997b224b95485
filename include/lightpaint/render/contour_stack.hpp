#pragma once
// A picture of a stack of contours, seen from a three-quarter view: what the light painting will
// look like in outline (the demo's contour_stack.png; the long-exposure simulation is
// exposure.hpp).
#include <functional>
#include <string>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/station.hpp"
#include "lightpaint/slicing/contour.hpp"

namespace lightpaint {

/// Draws every contour with additive anti-aliased lines, coloured by its place in the stack
/// (blue at the first, red at the last), orthographic, looking along `view_dir`.
Image render_contour_stack(const std::vector<Contour>& stack, int width, int height,
                           const Vec3d& view_dir);

/// The contours the display shows at `count` (at least 2) stations evenly chosen among the lit
/// ones of `stations`, the first and last lit included (`model` in the stations' frame), timed.
struct StationSlices {
  std::vector<Contour> contours;
  std::string method;                 ///< the slicer's
  double build_ms = 0, slice_ms = 0;  ///< building the slicer; slicing all of them
};
/// Throws InputError without a lit station or for a count under 2.
StationSlices slice_lit_stations(const Mesh& model, const std::vector<Station>& stations,
                                 std::size_t count,
                                 const std::function<void(std::size_t done)>& progress = {});

}  // namespace lightpaint
