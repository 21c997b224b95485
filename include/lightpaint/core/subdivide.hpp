#pragma once
#include "lightpaint/core/mesh.hpp"

namespace lightpaint {

/// One step of Loop subdivision (Loop 1987, with Warren's weights and the usual boundary rules):
/// every triangle becomes four, positions are smoothed, corner UVs are split linearly and the
/// texture is kept. Vertices are welded by position first. Throws InputError for a mesh with
/// non-manifold edges. Benchmarks use it to make large meshes from the sample models.
Mesh loop_subdivide(const Mesh& mesh);

}  // namespace lightpaint
