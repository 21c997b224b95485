#pragma once
// lightpaint's own reader for OFF (and COFF / NOFF / CNOFF / STOFF): Assimp parses coordinates in
// single precision, which welds distinct vertices of the sample models (two of the cow's), and
// it accepts faces with out-of-range indices. This one reads doubles and is strict.
#include <string>
#include <string_view>

#include "lightpaint/core/mesh.hpp"

namespace lightpaint::off {

/// Parses OFF text; polygons are fanned into triangles. Throws InputError naming `what` and the
/// line for malformed, truncated or absurd content.
Mesh parse(std::string_view text, const std::string& what, std::size_t max_triangles);

}  // namespace lightpaint::off
