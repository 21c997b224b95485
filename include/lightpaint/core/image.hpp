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

/// An sRGB-encoded value in [0, 1] (a texel, a PNG's byte / 255) as linear light.
float srgb_to_linear(float s);
/// Linear light in [0, 1] (clamped) as an sRGB-encoded value in [0, 1].
float linear_to_srgb(float linear);
/// Linear light in [0, 1] (clamped) as an sRGB byte.
std::uint8_t srgb_byte(float linear);

/// Hue (degrees, [0, 360)), saturation and value of a colour given as linear RGB, taken on its
/// sRGB encoding (as a viewer sees it); brighter than 1 is scaled down first, so only the
/// colour's direction and its value up to 1 count.
struct Hsv {
  double hue_deg = 0, saturation = 0, value = 0;
};
Hsv hsv_of_linear(const std::array<double, 3>& rgb);
/// How far apart two hues are on the colour wheel, degrees in [0, 180].
double hue_distance_deg(double a, double b);

}  // namespace lightpaint
