#pragma once
// lightpaint's own readers for the simple mesh formats: strict, double precision where the file
// has it, bounded in time and memory by the file's size, with errors that name the place.
// Assimp 5.2 hangs on some malformed PLY headers (found by our fuzzer), parses in single
// precision and accepts out-of-range indices; these formats are small enough to own.
#include <string>
#include <string_view>

#include "lightpaint/core/mesh.hpp"

namespace lightpaint {

/// OFF, COFF, NOFF, STOFF...: polygons fanned into triangles.
Mesh parse_off(std::string_view text, const std::string& what, std::size_t max_triangles);
/// PLY 1.0, ascii / binary_little_endian / binary_big_endian: the vertex element's x, y, z (any
/// numeric type), faces from a vertex_indices (or vertex_index) list, and per-vertex texture
/// coordinates (s/t, u/v or texture_u/texture_v) when present.
Mesh parse_ply(std::string_view data, const std::string& what, std::size_t max_triangles);
/// STL, ASCII or binary (told apart by size, as binary files may begin with "solid" too).
Mesh parse_stl(std::string_view data, const std::string& what, std::size_t max_triangles);

}  // namespace lightpaint
