#pragma once
// lightpaint's own readers for the simple mesh formats: strict, double precision where the file
// has it, bounded in time and memory by the file's size, with errors that name the place.
// Assimp 5.2 hangs on some malformed PLY headers (found by our fuzzer), parses in single
// precision and accepts out-of-range indices; these formats are small enough to own.
#include <string>
#include <string_view>

#include "lightpaint/core/mesh.hpp"

namespace lightpaint {

/// OFF, COFF, NOFF, STOFF...: polygons fanned into triangles; a COFF file's vertex colours (r g b
/// [a], bytes or reals, sRGB-encoded) kept, linear.
Mesh parse_off(std::string_view text, const std::string& what, std::size_t max_triangles);
/// PLY 1.0, ascii / binary_little_endian / binary_big_endian: the vertex element's x, y, z (any
/// numeric type), faces from a vertex_indices (or vertex_index) list, and per-vertex texture
/// coordinates (s/t, u/v or texture_u/texture_v) and colours (red/green/blue[/alpha] of the
/// vertex element, else of the face element; uchar over 255 or reals in [0, 1], sRGB-encoded,
/// stored linear) when present. `texture_file`, when given, receives the name of a MeshLab-style
/// "comment TextureFile NAME" header line (empty without one).
Mesh parse_ply(std::string_view data, const std::string& what, std::size_t max_triangles,
               std::string* texture_file = nullptr);
/// STL, ASCII or binary (told apart by size, as binary files may begin with "solid" too).
Mesh parse_stl(std::string_view data, const std::string& what, std::size_t max_triangles);

}  // namespace lightpaint
