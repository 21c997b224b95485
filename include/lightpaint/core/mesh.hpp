#pragma once
#include <string>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/types.hpp"

namespace lightpaint {

/// The one triangle mesh type of lightpaint: positions, triangles, optional per-corner texture
/// coordinates and the texture image they refer to.
struct Mesh {
  std::vector<Vec3d> positions;
  std::vector<Triangle> triangles;
  /// Empty, or exactly 3 * triangles.size() entries: the UV of each triangle corner. Per corner
  /// (not per vertex) so texture seams survive welding of positions.
  std::vector<Vec2f> corner_uvs;
  Image texture;

  bool has_uv() const { return !corner_uvs.empty(); }
  bool has_texture() const { return !texture.empty(); }
};

/// Throws InputError if the mesh breaks the invariants every algorithm relies on: at least one
/// triangle, indices in range, finite coordinates, corner UVs absent or one per corner. `what`
/// names the mesh in the message (a file name, say).
void check_mesh(const Mesh& mesh, const std::string& what);

}  // namespace lightpaint
