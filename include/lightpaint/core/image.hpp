#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace lightpaint {

/// An 8-bit RGBA image, rows top to bottom. Used for model textures.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes

  bool empty() const { return width == 0 || height == 0; }

  /// Bilinear sample at texture coordinates (u, v) in [0, 1] with OpenGL/glTF's convention as
  /// Assimp delivers it: v = 0 is the bottom row. Coordinates outside [0, 1] wrap (repeat), as a
  /// texture sampler does by default. Returns RGBA in [0, 1].
  std::array<float, 4> sample(float u, float v) const;
};

/// `left` and `right` side by side (the taller one's height; the shorter padded with black), as
/// the paper's comparison figures: reference left, photo right.
Image side_by_side(const Image& left, const Image& right);

}  // namespace lightpaint
