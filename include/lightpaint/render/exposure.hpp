#pragma once
// The photo before the shoot (issue 5): a long exposure of the display's light, frame by frame,
// accumulated in linear floating point in a camera's image, with the figures that say how
// faithful the light painting will be.
#include <cstdint>
#include <functional>
#include <vector>

#include "lightpaint/core/image.hpp"
#include "lightpaint/core/mesh.hpp"
#include "lightpaint/core/station.hpp"
#include "lightpaint/render/camera.hpp"
#include "lightpaint/render/display_model.hpp"
#include "lightpaint/render/frame.hpp"

namespace lightpaint {

/// A recorded display pose: time from the sweep's start (station 0), and the pose.
struct TimedPose {
  double t_s = 0;
  Pose T_model_display = Pose::Identity();
};

/// A frame the display showed (a shoot's frame log: live_loop.hpp's shown_frames): lit from t_s
/// (the pose log's clock) for duration_s, drawn for the display pose T_model_content, with the
/// neighbouring frames' poses it was drawn with (slab mode, uniform brightness) where it had them.
struct ShownFrame {
  double t_s = 0, duration_s = 0;
  Pose T_model_content = Pose::Identity();
  bool has_prev = false, has_next = false;
  Pose prev = Pose::Identity(), next = Pose::Identity();
};

struct ExposureOptions {
  FrameOptions frame;               ///< line width, colour, contour or slab mode
  bool occlusion = false;           ///< draw only what the camera sees of the model as a solid
  bool uniform_brightness = false;  ///< dim each pixel by its local sweep spacing (FrameOptions)
  /// Scale each pixel for the camera (ViewCompensation: the viewing angle, the distance and the
  /// spacing together; supersedes uniform_brightness), its gain set for points seen within
  /// max_view_angle_rad.
  bool view_compensation = false;
  double max_view_angle_rad = 1.0471975511965976;  // 60 degrees
  /// The display's poses as recorded (increasing times, covering the lit part), instead of the
  /// plan's timing; speed ripple does not apply then (the log is what happened).
  std::vector<TimedPose> pose_log;
  /// What the display actually showed, in time order (a shoot checked after the fact): the photo
  /// is exposed to these frames instead of the plan's lit stations, each lit for its own duration
  /// where pose_log (required, on the same clock) says the display was at that moment. Latency,
  /// pre-rendering and speed ripple do not apply (the log is what happened).
  std::vector<ShownFrame> shown;

  // Imperfections, on demand.
  /// The frame shown at time t was computed for the pose at t - latency (real-time slicing).
  double latency_s = 0;
  /// Frames computed beforehand for the plan's constant-speed schedule (the paper's
  /// motivation for real-time slicing): they drift from the robot's actual motion.
  bool prerendered = false;
  /// The robot's speed varies by this fraction (sinusoidally, at ripple_hz) about the plan's.
  double speed_ripple = 0;
  double ripple_hz = 1.5;
  /// The display's true mount differs from the calibrated one by this rotation (about a fixed
  /// axis, (1, 2, 3) normalised, in the display frame) and translation (along (2, -1, 1)).
  double calib_error_deg = 0;
  double calib_error_mm = 0;

  int haze_downsample = 4;  ///< the black level is accumulated at 1/this of the image's resolution
  std::size_t error_samples = 200000;     ///< painted points measured against the surface
  std::size_t surface_samples = 1600000;  ///< surface points for coverage and brightness
  /// Called after each frame with (frames done, frames).
  std::function<void(std::size_t, std::size_t)> progress;
};

struct ExposureFigures {
  std::size_t frames = 0;  ///< display frames exposed (the lit stations, or the shown frames)
  double exposure_s = 0;   ///< frames / fps (shown frames: the sum of their durations)
  /// Distance from each painted point of light, at its true position, to the model's surface,
  /// weighted by its light.
  double mean_error_mm = 0, p95_error_mm = 0, max_error_mm = 0;
  /// How far each painted point is from where its frame meant it to be (latency, ripple,
  /// calibration error), weighted by light.
  double mean_displacement_mm = 0;
  /// Fraction of the model's surface visible from the camera that received light.
  double coverage = 0;
  /// The display's black level over the model's image, relative to the model's light there.
  double haze = 0;
  /// Coefficient of variation of the light per unit area over the painted surface (in cells
  /// of 1/32 of the model's size).
  double brightness_cv = 0;
  /// The same for the light the camera receives (the emitted light times the display's falloff
  /// towards the camera and the cosine of that angle: the display's luminance times its area as
  /// the camera sees it), over the cells the camera mostly sees. The distance is left out: a
  /// surface's brightness in the photo does not depend on it (docs/preview.md).
  double received_cv = 0;
  /// With view compensation: the share of the contours that clipped at full value (seen beyond
  /// the angle the gain was set for), the largest viewing angle, and the value the best-seen
  /// point got (the range the compensation spans).
  bool view_compensated = false;
  double view_clipped = 0, largest_view_angle_deg = 0, view_dimmest = 0;
  /// The simulated photo's lit region against the reference render's silhouette.
  double silhouette_iou = 0;
  /// Painted in the model's colours (ColorMode::texture): the photo's mean colour over the
  /// model's silhouette (linear RGB, the light and the haze) against the area-weighted mean
  /// colour of the model's surface (mean_surface_color), compared as HSV of their sRGB
  /// encodings: the hue apart (degrees) and the photo's saturation over the surface's.
  bool colour = false;
  std::array<double, 3> photo_rgb{}, surface_rgb{};
  double hue_error_deg = 0, saturation_ratio = 0;
  double mean_lit_pixels = 0;  ///< per frame
  /// The largest local sweep spacing (uniform brightness's reference), mm.
  double reference_spacing_mm = 0;
  std::size_t haze_frames_skipped = 0;  ///< frames whose display crossed the camera's plane
  double seconds = 0;
};

/// The simulated exposure: linear light in the camera's image (cd/m² x s, i.e. radiance times
/// time: a pixel's value is what the sensor integrates, up to the camera's gain).
struct Exposure {
  int width = 0, height = 0;
  std::vector<float> light;              ///< RGB per pixel: the model's light
  std::vector<float> haze;               ///< per pixel: the display's black level (grey)
  Image reference;                       ///< the shaded reference render, same camera and size
  std::vector<std::uint8_t> silhouette;  ///< the reference's model pixels (1) and background (0)
  ExposureFigures figures;

  /// Linear RGB (light + haze) at pixel i, channel c.
  float value(std::size_t i, int c) const { return light[3 * i + c] + haze[i]; }
  /// The scale that maps the exposure to the photo's white: the 99.5th percentile of the lit
  /// pixels' brightest channel, times 2^ev (a camera's exposure compensation).
  double white(double ev = 0) const;
  /// The 95th percentile of the lit pixels' model light (haze left out: the photographer
  /// exposes for the model), divided by 2^ev: where the photo's curve bends.
  double key(double ev = 0) const;
};

/// Exposes the camera to every lit station of the sweep. `stations` are at one per display
/// frame (time = index / fps); `model` is in the model frame. Throws InputError for a sweep
/// without lit stations, a camera inside the model's bounding sphere, or bad options.
Exposure simulate_exposure(const Mesh& model, const DisplayModel& display,
                           const std::vector<Station>& stations, double fps,
                           const PinholeCamera& camera, const ExposureOptions& options = {});

/// The photo: key(ev) at the shoulder, highlights rolled off towards white(ev) (Reinhard), sRGB.
Image tone_map(const Exposure& exposure, double ev = 0);
/// The photo in linear light for grading: RGB, 16 bits a channel, scaled by white(ev) with
/// headroom (white at 1/4 of the range: two stops above it still unclipped).
std::vector<std::uint16_t> linear16(const Exposure& exposure, double ev = 0);

}  // namespace lightpaint
