#pragma once
// The model seen from the camera as a solid: a depth buffer (for occlusion and for the visible
// surface the fidelity figures measure) and a shaded picture (the reference render the simulated
// photo is compared with, as in the paper's Figures 8, 9 and 11).
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/render/camera.hpp"

namespace lightpaint {

class ModelView {
 public:
  /// Rasterizes every triangle in front of the camera (z-buffer, perspective-correct depth,
  /// smooth normals). Triangles crossing the camera's near plane (1 mm) are left out.
  ModelView(const Mesh& mesh, const PinholeCamera& camera);

  const PinholeCamera& camera() const { return camera_; }
  /// Camera-frame depth of the nearest surface at pixel (x, y), m; +infinity where none.
  float depth(int x, int y) const {
    return depth_[static_cast<std::size_t>(y) * camera_.width + x];
  }
  bool covered(int x, int y) const;
  std::size_t covered_pixels() const { return covered_; }

  /// Whether a point on (or near) the model's surface is seen by the camera if the model is
  /// solid: in front of the camera, inside the image, and no farther than the nearest surface
  /// around its image (the deepest of the 2 x 2 pixels it falls between, + max(0.5 mm, two
  /// pixels' footprint), so a point of the visible surface passes at any slope).
  bool visible(const Vec3d& p_model) const;

  /// The shaded reference: grey Lambert with the light at the camera, black background, 8-bit
  /// sRGB.
  Image shaded() const;

 private:
  PinholeCamera camera_;
  std::vector<float> depth_;
  std::vector<float> shade_;  // |cos| between the normal and the viewing ray, -1 where empty
  std::size_t covered_ = 0;
};

}  // namespace lightpaint
