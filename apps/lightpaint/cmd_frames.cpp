// lightpaint frames plan.json --out DIR|video.mp4: every display frame of a plan (issue 5).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/io/video.hpp"
#include "lightpaint/live/plan_frames.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/planning/planner.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;

struct FramesArgs {
  std::string plan, out;
  FrameFlags frame;
  bool all = false;
  bool json = false;
  std::string stations;
};

// --stations FIRST:LAST (the plan's station indices, from 0); the whole plan without it.
std::optional<std::pair<std::size_t, std::size_t>> station_range(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const std::size_t colon = text.find(':');
  const std::string lo = text.substr(0, colon),
                    hi = colon == std::string::npos ? lo : text.substr(colon + 1);
  const std::vector<double> v = parse_numbers(lo + "," + hi, 2, "--stations", "FIRST:LAST");
  if (!(v[0] >= 0 && v[1] >= v[0] && v[1] < 1e9 && v[0] == std::floor(v[0]) &&
        v[1] == std::floor(v[1])))
    throw InputError("--stations must be FIRST:LAST, whole numbers with 0 <= FIRST <= LAST");
  return std::pair{static_cast<std::size_t>(v[0]), static_cast<std::size_t>(v[1])};
}

int run_frames(const FramesArgs& a) {
  PlanFramesOptions o;
  o.frame = a.frame.options();
  o.uniform = a.frame.uniform;
  o.view_compensation = a.frame.compensation();
  o.include_dark = a.all;
  o.stations = station_range(a.stations);
  const fs::path out = a.out;
  const bool video = is_video_file(out);
  const PlanFile plan = read_plan(a.plan);
  const Mesh model = scaled_model(load_model(plan.model_file).mesh, plan.scale);
  PlanFrames frames(plan, model, o);
  Progress bar("frames", frames.size());
  const auto start = std::chrono::steady_clock::now();
  auto step = [&](std::size_t done) { bar.update(done); };
  if (video) {
    VideoOptions vo;
    vo.width = frames.display().width_px;
    vo.height = frames.display().height_px;
    vo.fps = plan.fps;
    const std::string note = write_video_in_helper(
        out, vo, frames.size(), [&](std::size_t i) { return frames.draw(i).to_image(); }, step);
    if (!note.empty()) std::fprintf(stderr, "lightpaint: note: %s\n", note.c_str());
  } else {
    write_frame_pngs(frames, out, step);
  }
  const double seconds = ms_since(start) / 1000;
  const PlanFramesFigures& f = frames.figures();
  nlohmann::json j = plan_frames_json(frames, o);
  j.update({{"plan", a.plan}, {"out", a.out}, {"fps", plan.fps}, {"seconds", seconds}});
  if (a.json) return print_json(j);
  std::printf(
      "wrote %zu frames (%d x %d) to %s in %.1f s; slice + draw %.2f ms per frame on "
      "average, %.2f ms at most\n",
      f.frames, frames.display().width_px, frames.display().height_px, a.out.c_str(), seconds,
      f.mean_frame_ms, f.max_frame_ms);
  return 0;
}

}  // namespace

void add_frames(CLI::App& app, Action& run) {
  auto a = std::make_shared<FramesArgs>();
  CLI::App* cmd = app.add_subcommand("frames", "Every display frame of a plan, as PNGs or a video");
  cmd->add_option("PLAN", a->plan, "plan.json")->required();
  cmd->add_option(
         "--out", a->out,
         "a folder for PNG frames, or a video: .mp4, .mov, .mkv (H.264) or .avi (Motion JPEG)")
      ->required();
  add_frame_flags(cmd, a->frame, "contour, or slab (fills the surface swept in each frame)");
  cmd->add_flag("--all", a->all, "include the dark run-up and run-out frames");
  cmd->add_option("--stations", a->stations,
                  "FIRST:LAST: only the plan's stations FIRST to LAST (from 0, lit or not)");
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, &run] { run = [a] { return run_frames(*a); }; });
}

}  // namespace lightpaint::cli
