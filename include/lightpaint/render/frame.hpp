#pragma once
// The frame a display shows at one pose: the model's contour in the display's own plane, drawn
// anti-aliased with a line width in millimetres (issue 5, "Display frames").
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/render/display_model.hpp"
#include "lightpaint/slicing/slicer.hpp"

namespace lightpaint {

enum class ColorMode {
  solid,    ///< one colour
  texture,  ///< the model's texture along the contour (the paper's Eq. 4)
  normal,   ///< the surface normal in the model frame, as RGB = (n + 1) / 2
};

std::string_view to_string(ColorMode mode);
/// "solid", "texture" or "normal"; throws InputError otherwise.
ColorMode parse_color_mode(std::string_view name);

struct FrameOptions {
  double line_width_m = 0.0003;  ///< about 3 pixels of an iPad Pro 12.9"
  ColorMode color = ColorMode::solid;
  std::array<float, 3> solid_rgb{1.f, 1.f, 1.f};
  /// Solid colour: draw runs of segments within 0.05 px of one chord as that chord (a fine mesh's
  /// contour has sub-pixel segments that would each visit the same pixels again).
  bool merge_runs = true;
};

/// A display frame, sparse: only its lit pixels. Intensities are linear in [0, 1] of the
/// display's white, per channel; every other pixel shows black.
struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;      ///< y * width + x, each once
  std::vector<std::array<float, 3>> rgb;  ///< parallel to pixels
  std::size_t contour_points = 0;
  double contour_length_m = 0;

  /// The full picture (8-bit sRGB-encoded, black elsewhere).
  Image to_image() const;
};

/// Slices the model by the display plane at each pose and draws the contour. Built once per
/// model; render() allocates nothing once its buffers have grown. Not thread-safe.
class FrameRenderer {
 public:
  /// `model` is in the model frame (the plan's scaled model), metres.
  FrameRenderer(const Mesh& model, const DisplayModel& display, const FrameOptions& options = {});

  void render(const Pose& T_model_display, Frame& out);
  Frame render(const Pose& T_model_display);

  const DisplayModel& display() const { return display_; }
  const Contour& last_contour() const { return contour_; }  ///< in the model frame

 private:
  Mesh mesh_;  // kept for texture and normals
  DisplayModel display_;
  FrameOptions options_;
  Slicer slicer_;
  Contour contour_;
  std::vector<Vec2d> px_;               // the contour's points in display pixels
  std::vector<std::uint32_t> slot_;     // width * height: 1 + the pixel's place in touched_, or 0
  std::vector<std::uint32_t> touched_;  // the lit pixels of this frame
  std::vector<float> coverage_;         // parallel to touched_
  std::vector<std::array<float, 3>> colour_;  // of the segment that covers each pixel most
  std::vector<Vec3d> triangle_normals_;
};

}  // namespace lightpaint
