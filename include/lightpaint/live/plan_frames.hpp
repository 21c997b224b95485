#pragma once
// Every display frame of a plan, drawn one at a time: what `lightpaint frames` writes as PNGs or
// a video (io/video.hpp) and what a player shows at the plan's frame rate.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/frame.hpp"

namespace lightpaint {

struct PlanFramesOptions {
  FrameOptions frame;    ///< colour, mode, line width (its uniform_spacing_m is set here)
  bool uniform = false;  ///< dim by the local sweep spacing (uniform brightness)
  /// View compensation for the plan's camera (plan_frame_options(); unset: when it has one).
  std::optional<bool> view_compensation;
  bool include_dark = false;  ///< the dark run-up and run-out stations too
  /// Only the plan's stations FIRST..LAST (from 0, both included, lit or not); all without it.
  std::optional<std::pair<std::size_t, std::size_t>> stations;
};

/// Timing of what was drawn so far.
struct PlanFramesFigures {
  std::size_t frames = 0;  ///< drawn
  double mean_lit_pixels = 0, mean_frame_ms = 0, max_frame_ms = 0;
};

class PlanFrames {
 public:
  /// `model` is the plan's model in metres (the file's coordinates times plan.scale); both must
  /// outlive this. Throws InputError for a station range outside the plan or no frame to draw.
  PlanFrames(const PlanFile& plan, const Mesh& model, const PlanFramesOptions& options);

  std::size_t size() const { return stations_.size(); }
  const DisplaySpec& display() const { return display_.spec; }
  /// Draws the i-th frame (0 <= i < size()); the reference stays valid until the next call.
  const Frame& draw(std::size_t i);
  const PlanFramesFigures& figures() const { return figures_; }
  /// The view compensation the frames are drawn with (off: view().on() is false).
  const ViewCompensation& view() const { return view_; }
  bool view_compensated() const { return view_.on(); }

 private:
  const Pose* neighbour(const Station* s, int step) const;

  const PlanFile& plan_;
  DisplayModel display_;
  std::vector<const Station*> stations_;
  std::optional<FrameRenderer> renderer_;
  ViewCompensation view_;
  Frame frame_;
  double total_ms_ = 0;
  std::size_t lit_pixels_ = 0;
  PlanFramesFigures figures_;
};

/// The frames' figures after drawing them, as `lightpaint frames --json` prints them: frames,
/// width_px, height_px, the options (color, mode, uniform_brightness, view_compensation and what
/// it clipped, line_width_mm),
/// mean_lit_pixels, mean_frame_ms, max_frame_ms.
nlohmann::json plan_frames_json(const PlanFrames& frames, const PlanFramesOptions& options);

/// Writes every frame as `dir/frame_00001.png`, ... (the folder is created), each atomically;
/// `progress(done)` after each. Throws InputError if the folder cannot be created.
void write_frame_pngs(PlanFrames& frames, const std::filesystem::path& dir,
                      const std::function<void(std::size_t done)>& progress = {});

}  // namespace lightpaint
