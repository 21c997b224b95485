#include "lightpaint/core/mesh.hpp"

#include <cmath>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

void check_mesh(const Mesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) {
    throw InputError(what +
                     ": the model has no triangles (points or lines only?); export it as a "
                     "triangle or polygon mesh");
  }
  const std::size_t n = mesh.positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!mesh.positions[i].allFinite()) {
      throw InputError(what + ": vertex " + std::to_string(i) +
                       " has a non-finite coordinate (NaN or infinity); repair the model in its "
                       "editor or re-export it");
    }
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t v : mesh.triangles[t]) {
      if (v >= n) {
        throw InputError(what + ": triangle " + std::to_string(t) + " refers to vertex " +
                         std::to_string(v) + " but there are only " + std::to_string(n) +
                         " vertices; the file is corrupt or truncated");
      }
    }
  }
  if (!mesh.corner_uvs.empty() && mesh.corner_uvs.size() != 3 * mesh.triangles.size()) {
    throw InputError(what + ": texture coordinates must be given for every triangle corner");
  }
  for (const Vec2f& uv : mesh.corner_uvs) {
    if (!uv.allFinite()) throw InputError(what + ": a texture coordinate is NaN or infinite");
  }
}

}  // namespace lightpaint
