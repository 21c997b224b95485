#include "lightpaint/live/plan_frames.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "lightpaint/core/error.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/live/live_loop.hpp"
#include "lightpaint/render/display_model.hpp"

namespace lightpaint {

PlanFrames::PlanFrames(const PlanFile& plan, const Mesh& model, const PlanFramesOptions& options)
    : plan_(plan), display_(display_model(plan.display.name)) {
  display_.spec = plan.display;
  const std::size_t n = plan.stations.size();
  if (n == 0) throw InputError("the plan has no stations");
  std::size_t first = 0, last = n - 1;
  if (options.stations) {
    std::tie(first, last) = *options.stations;
    if (first > last || last >= n)
      throw InputError("the stations must be FIRST:LAST with 0 <= FIRST <= LAST < " +
                       std::to_string(n) + " (the plan's stations)");
  }
  for (std::size_t i = first; i <= last; ++i)
    if (options.include_dark || options.stations || plan.stations[i].lit)
      stations_.push_back(&plan.stations[i]);
  if (stations_.empty()) throw InputError("the plan has no lit stations");
  // View-compensated for the plan's camera, or with uniform brightness.
  const FrameOptions fo = plan_frame_options(plan, model, display_, options.frame, options.uniform,
                                             options.view_compensation);
  view_ = fo.view;
  renderer_.emplace(model, display_, fo);
}

const Pose* PlanFrames::neighbour(const Station* s, int step) const {
  const std::ptrdiff_t i = s - plan_.stations.data() + step;
  if (i < 0 || i >= static_cast<std::ptrdiff_t>(plan_.stations.size())) return nullptr;
  return &plan_.stations[static_cast<std::size_t>(i)].T_model_display;
}

const Frame& PlanFrames::draw(std::size_t i) {
  const Station* s = stations_.at(i);
  const auto t0 = std::chrono::steady_clock::now();
  if (s->lit)
    renderer_->render(s->T_model_display, frame_, neighbour(s, -1), neighbour(s, 1));
  else
    frame_ = Frame{display_.spec.width_px, display_.spec.height_px, {}, {}, 0, 0};  // dark
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  total_ms_ += ms;
  lit_pixels_ += frame_.pixels.size();
  ++figures_.frames;
  const auto drawn = static_cast<double>(figures_.frames);
  figures_.mean_frame_ms = total_ms_ / drawn;
  figures_.max_frame_ms = std::max(figures_.max_frame_ms, ms);
  figures_.mean_lit_pixels = static_cast<double>(lit_pixels_) / drawn;
  return frame_;
}

void write_frame_pngs(PlanFrames& frames, const std::filesystem::path& dir,
                      const std::function<void(std::size_t)>& progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError("cannot create the folder '" + dir.string() + "' (" +
                     (ec ? ec.message() : std::string("a file is in the way")) +
                     "): give a folder that can be written");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", i + 1);
    write_image(dir / name, frames.draw(i).to_image());
    if (progress) progress(i + 1);
  }
}

nlohmann::json plan_frames_json(const PlanFrames& frames, const PlanFramesOptions& o) {
  const PlanFramesFigures& f = frames.figures();
  return {{"frames", f.frames},
          {"width_px", frames.display().width_px},
          {"height_px", frames.display().height_px},
          {"color", std::string(to_string(o.frame.color))},
          {"mode", std::string(to_string(o.frame.mode))},
          {"uniform_brightness", o.uniform},
          {"view_compensation", frames.view_compensated()},
          {"view_clipped",
           frames.view_compensated() ? nlohmann::json(frames.view().clipped) : nlohmann::json()},
          {"line_width_mm", o.frame.line_width_m * 1000},
          {"mean_lit_pixels", f.mean_lit_pixels},
          {"mean_frame_ms", f.mean_frame_ms},
          {"max_frame_ms", f.max_frame_ms}};
}

}  // namespace lightpaint
