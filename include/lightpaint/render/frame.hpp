#pragma once
// The frame a display shows at one pose: the model's contour in the display's own plane, drawn
// anti-aliased with a line width in millimetres (issue 5, "Display frames").
#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/station.hpp"
#include "lightpaint/render/display_model.hpp"
#include "lightpaint/render/triangle_tree.hpp"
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

enum class FrameMode {
  contour,  ///< the instantaneous contour (the paper)
  /// The contour and, filled, the part of the surface inside the slab of space the display
  /// sweeps during the frame (from halfway to the previous frame's pose to halfway to the next),
  /// projected onto the display: where the surface is nearly parallel to the display the
  /// contour jumps between frames, and the slab fills the gap.
  slab,
};
std::string_view to_string(FrameMode mode);
/// "contour" or "slab"; throws InputError otherwise.
FrameMode parse_frame_mode(std::string_view name);

class ModelView;

/// View compensation (issue 17, docs/preview.md): each lit pixel's value is scaled so that the
/// light a camera at `camera_m` receives per unit of model surface is the same everywhere. That
/// light goes as the display's viewing-angle falloff(θ) times cos θ (θ between the display's
/// light side and the direction to the camera: its luminance times its area as the camera sees
/// it), over the local sweep spacing (how densely the frames stack there): the value is
/// gain · spacing / (falloff(θ) cos θ), clamped to 1; in slab mode also evened over the surface's
/// orientation to the display. Not over the distance: a surface's brightness in the photo does
/// not depend on it.
/// `gain` is set over a whole sweep (view_compensation()) so that the point that needs the most
/// light and is seen within `max_angle_rad` gets the display's full value; points seen more
/// obliquely clip at full value (reported as `clipped`).
struct ViewCompensation {
  Vec3d camera_m = Vec3d::Zero();  ///< the camera's centre in the model frame
  double gain = 0;                 ///< 1 / m; 0: off
  double spacing_m = 0;  ///< the spacing used where a frame has no neighbours (the sweep's median)
  double max_angle_rad = 0;  ///< the viewing angle the gain was set for
  /// Over the probed contours (length-weighted): what clips, the largest viewing angle, and the
  /// dimmest value a lit point gets (the range the compensation spans).
  double clipped = 0, largest_angle_rad = 0, dimmest = 0;
  bool on() const { return gain > 0; }
};

struct FrameOptions {
  double line_width_m = 0.0003;  ///< about 3 pixels of an iPad Pro 12.9"
  ColorMode color = ColorMode::solid;
  std::array<float, 3> solid_rgb{1.f, 1.f, 1.f};
  /// Solid colour: draw runs of segments within 0.05 px of one chord as that chord (a fine mesh's
  /// contour has sub-pixel segments that would each visit the same pixels again).
  bool merge_runs = true;
  FrameMode mode = FrameMode::contour;
  /// Uniform brightness (beyond the paper): when > 0, each pixel is dimmed by its local sweep
  /// spacing (how far that point of the display moves along the normal between frames; on a
  /// curve the inner side moves less and would collect more light) over this reference,
  /// clamped to 1. Use the largest spacing of the sweep (FrameRenderer::local_spacing).
  double uniform_spacing_m = 0;
  /// View compensation (supersedes uniform_spacing_m: the spacing is one of its terms).
  ViewCompensation view;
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

/// A display frame as vector data: what the live display sends to a browser (issue 15,
/// docs/live.md). The contour's visible polylines in display pixels (pixel-edge coordinates, as
/// render() draws them) with the light at each point, and the slab's filled polygons. Stroked with
/// round joins and caps `line_width_px` wide, and filled, it lights the pixels render() lights.
struct VectorFrame {
  struct Line {
    std::uint32_t begin = 0, end = 0;  ///< into points
    bool closed = false;
  };
  int width = 0, height = 0;
  float line_width_px = 0;
  std::vector<Vec2f> points;
  std::vector<std::array<float, 3>> rgb;  ///< parallel to points: linear light, dimmed as drawn
  std::vector<Line> lines;
  /// Slab polygons: polygon k is polygon_points[polygon_begin[k] .. polygon_begin[k + 1]).
  std::vector<Vec2f> polygon_points;
  std::vector<std::uint32_t> polygon_begin;  ///< polygons + 1 entries (or empty)
  std::vector<std::array<float, 3>> polygon_rgb;
  std::size_t contour_points = 0;
  double contour_length_m = 0;

  std::size_t polygons() const { return polygon_begin.empty() ? 0 : polygon_begin.size() - 1; }
  void clear();
};

/// Slices the model by the display plane at each pose and draws the contour. Built once per
/// model; render() allocates nothing once its buffers have grown. Not thread-safe.
class FrameRenderer {
 public:
  /// `model` is in the model frame (the plan's scaled model), metres.
  FrameRenderer(const Mesh& model, const DisplayModel& display, const FrameOptions& options = {});
  FrameRenderer(const FrameRenderer&) = delete;  // its structures refer to its own copy of the mesh
  FrameRenderer& operator=(const FrameRenderer&) = delete;

  /// The frame for the display at T_model_display. Slab mode and uniform brightness need the
  /// neighbouring frames' poses (either may be null at the ends of a sweep: the step to the
  /// other one is mirrored; with neither, the frame is the contour at full brightness).
  void render(const Pose& T_model_display, Frame& out, const Pose* previous = nullptr,
              const Pose* next = nullptr);
  Frame render(const Pose& T_model_display, const Pose* previous = nullptr,
               const Pose* next = nullptr);

  /// The same frame as vector data (allocates nothing once `out`'s buffers have grown).
  void render_vector(const Pose& T_model_display, VectorFrame& out, const Pose* previous = nullptr,
                     const Pose* next = nullptr);

  /// Occlusion (the paper's future work): draw only what `view`'s camera sees of the model as a
  /// solid. Null turns it off. The view must outlive its use here.
  void set_occlusion(const ModelView* view) { occlusion_ = view; }

  /// How far the point (x, y) (metres, display frame) of the display at T moves along its normal
  /// between frames: half the distance from the previous frame's plane to the next one's,
  /// along T's normal.
  static double local_spacing(const Pose& T, const Pose* previous, const Pose* next,
                              const Vec2d& point_display_m);
  /// The largest local spacing over the contour at T (slices, draws nothing): the reference
  /// for uniform brightness is the largest of these over a sweep.
  double max_contour_spacing(const Pose& T, const Pose* previous, const Pose* next);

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
  std::vector<std::uint8_t> visible_;  // per contour point, with occlusion
  const ModelView* occlusion_ = nullptr;
  std::unique_ptr<TriangleTree> tree_;  // slab mode

  void draw_slab(const Pose& T, const Pose& lower, const Pose& upper);
  // The contour's segment from point i to point j (pixel coordinates in px_), anti-aliased.
  void draw_segment(std::uint32_t i, std::uint32_t j, double half_width_px);
  // The last vertex of the run of segments from k that stays on one chord (within a twentieth of
  // a pixel), in solid colour; k + 1 otherwise.
  std::uint32_t run_end(const Contour::Range& r, std::uint32_t k, std::uint32_t segments) const;
  // Every visible polygon of the slab between `lower` and `upper`, in display pixels, with its
  // colour: fn(const std::array<Vec2d, 8>& px, int count, const std::array<float, 3>& colour).
  template <class Fn>
  void for_each_slab_polygon(const Pose& T, const Pose& lower, const Pose& upper, Fn&& fn);
  // Slices at T and maps the contour to display pixels (px_) with each point's visibility.
  void slice_to_pixels(const Pose& T);
  std::array<float, 3> point_colour(std::size_t i, float t) const;
  // With view compensation in slab mode: the frame's line width over its spacing, its normal,
  // and the factor that evens a triangle's light over its orientation (frame.cpp).
  double orient_ratio_ = 0;
  Vec3d orient_z_ = Vec3d::UnitZ();
  void set_orientation(const Pose& T, bool around, const Pose& prev, const Pose& nxt);
  float orientation_factor(std::uint32_t triangle) const;
  // The pixel's place in touched_, registering it (with `colour`) on its first touch.
  std::uint32_t slot_of(std::size_t idx, const std::array<float, 3>& colour);
  void splat(std::size_t idx, float cov, const std::array<float, 3>& colour);
};

/// Slab mode's evening over orientation (ViewCompensation, frame.cpp): a surface point whose
/// normal makes cos β with the display's gets max(cos β, r sin β) of light per unit of surface
/// (r: line width over spacing); its light is multiplied by the least of that over β,
/// r / sqrt(1 + r²), over its own.
double slab_orientation_factor(double r, double cos_beta);

/// The view compensation of a sweep for a camera at `camera_m` (model frame): the gain that
/// brings the dimmest-needed point seen within `max_angle_rad` to full value, from the contours
/// of up to 256 lit stations, and what clips. Throws InputError for a sweep without lit stations
/// or a camera on the model.
ViewCompensation view_compensation(const Mesh& model, const DisplayModel& display,
                                   const std::vector<Station>& stations, const Vec3d& camera_m,
                                   double max_angle_rad);

/// The reference spacing for uniform brightness over a sweep (FrameOptions::uniform_spacing_m):
/// the largest local spacing over the lit stations' contours, probed at up to 256 of them.
double uniform_reference(const Mesh& model, const DisplayModel& display,
                         const std::vector<Station>& stations, const FrameOptions& options);

}  // namespace lightpaint
