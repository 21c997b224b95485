// lightpaint frames plan.json --out DIR|video.mp4: every display frame of a plan (issue 5).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "cli.hpp"
#include "lightpaint/core/error.hpp"
#include "lightpaint/io/atomic_file.hpp"
#include "lightpaint/io/image_io.hpp"
#include "lightpaint/io/model.hpp"
#include "lightpaint/planning/plan_file.hpp"
#include "lightpaint/render/frame.hpp"

namespace lightpaint::cli {
namespace {

namespace fs = std::filesystem;

struct FramesArgs {
  std::string plan, out, color = "solid", mode = "contour";
  bool uniform = false;
  double line_width_mm = 0.3;
  bool all = false;
  bool json = false;
  std::string stations;
};

bool is_video(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".mp4" || e == ".avi" || e == ".mkv";
}

// --stations FIRST:LAST (the plan's station indices, from 0); the whole plan without it.
std::pair<std::size_t, std::size_t> station_range(const std::string& text, std::size_t count) {
  if (text.empty()) return {0, count - 1};
  const std::size_t colon = text.find(':');
  const std::string lo = text.substr(0, colon),
                    hi = colon == std::string::npos ? lo : text.substr(colon + 1);
  const std::vector<double> v = parse_numbers(lo + "," + hi, 2, "--stations", "FIRST:LAST");
  if (!(v[0] >= 0 && v[1] >= v[0] && v[1] < static_cast<double>(count) &&
        v[0] == std::floor(v[0]) && v[1] == std::floor(v[1])))
    throw InputError("--stations must be FIRST:LAST with 0 <= FIRST <= LAST < " +
                     std::to_string(count) + " (the plan's stations)");
  return {static_cast<std::size_t>(v[0]), static_cast<std::size_t>(v[1])};
}

// The frames as a video (written atomically): `frame(i)` draws the i-th of `count`.
template <typename DrawFrame>
void write_video(const fs::path& out, double fps, const DisplaySpec& spec, std::size_t count,
                 DrawFrame&& frame, Progress& bar) {
  write_atomically(out, [&](const fs::path& tmp) {
    const int fourcc = out.extension() == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                                 : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    cv::VideoWriter writer(tmp.string(), fourcc, fps, cv::Size(spec.width_px, spec.height_px));
    if (!writer.isOpened())
      throw Error("OpenCV cannot write the video " + out.string() +
                  " on this machine; write PNG frames into a folder instead (--out DIR)");
    for (std::size_t i = 0; i < count; ++i) {
      const Image img = frame(i).to_image();
      cv::Mat rgba(img.height, img.width, CV_8UC4, const_cast<std::uint8_t*>(img.rgba.data()));
      cv::Mat bgr;
      cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
      writer.write(bgr);
      bar.update(i + 1);
    }
  });
}

int run_frames(const FramesArgs& a) {
  const PlanFile plan = read_plan(a.plan);
  FrameOptions fo;
  fo.color = parse_color_mode(a.color);
  if (!(a.line_width_mm > 0 && a.line_width_mm <= 50))
    throw InputError("--line-width-mm must be between 0 and 50");
  fo.line_width_m = a.line_width_mm / 1000;
  fo.mode = parse_frame_mode(a.mode);
  LoadedModel loaded = load_model(plan.model_file);
  Mesh& model = loaded.mesh;
  for (Vec3d& p : model.positions) p *= plan.scale;  // the plan's model frame
  DisplayModel display = display_model(plan.display.name);
  display.spec = plan.display;
  const auto [first, last] = station_range(a.stations, plan.stations.size());
  std::vector<const Station*> stations;
  for (std::size_t i = first; i <= last; ++i)
    if (a.all || !a.stations.empty() || plan.stations[i].lit) stations.push_back(&plan.stations[i]);
  if (stations.empty()) throw InputError(a.plan + " has no lit stations");
  // The neighbours of station i in the plan (slab mode, uniform brightness).
  auto neighbour = [&](const Station* s, int step) -> const Pose* {
    const std::ptrdiff_t i = s - plan.stations.data() + step;
    if (i < 0 || i >= static_cast<std::ptrdiff_t>(plan.stations.size())) return nullptr;
    return &plan.stations[static_cast<std::size_t>(i)].T_model_display;
  };
  // Uniform brightness: dimmed against the largest local spacing over the lit contours.
  if (a.uniform) fo.uniform_spacing_m = uniform_reference(model, display, plan.stations, fo);
  FrameRenderer renderer(model, display, fo);

  const fs::path out = a.out;
  const bool video = is_video(out);
  if (!video) {
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec || !fs::is_directory(out))
      throw InputError("--out " + a.out + ": cannot create the folder (" +
                       (ec ? ec.message() : std::string("a file is in the way")) +
                       "): give a folder that can be written");
  }
  Progress bar("frames", stations.size());
  Frame frame;
  double render_ms = 0, worst_ms = 0;
  std::size_t lit_pixels = 0;
  const auto start = std::chrono::steady_clock::now();
  auto render_one = [&](std::size_t i) -> const Frame& {
    const auto t0 = std::chrono::steady_clock::now();
    if (stations[i]->lit)
      renderer.render(stations[i]->T_model_display, frame, neighbour(stations[i], -1),
                      neighbour(stations[i], 1));
    else
      frame = Frame{display.spec.width_px, display.spec.height_px, {}, {}, 0, 0};  // dark run-up
    const double ms = ms_since(t0);
    render_ms += ms;
    worst_ms = std::max(worst_ms, ms);
    lit_pixels += frame.pixels.size();
    return frame;
  };
  if (video) {
    write_video(out, plan.fps, display.spec, stations.size(), render_one, bar);
  } else {
    for (std::size_t i = 0; i < stations.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05zu.png", i + 1);
      write_image(out / name, render_one(i).to_image());
      bar.update(i + 1);
    }
  }
  const double seconds = ms_since(start) / 1000;
  const double mean_ms = render_ms / static_cast<double>(stations.size());
  if (a.json) {
    print_json({{"plan", a.plan},
                {"out", a.out},
                {"frames", stations.size()},
                {"width_px", display.spec.width_px},
                {"height_px", display.spec.height_px},
                {"fps", plan.fps},
                {"color", a.color},
                {"mode", a.mode},
                {"uniform_brightness", a.uniform},
                {"line_width_mm", a.line_width_mm},
                {"mean_lit_pixels", static_cast<double>(lit_pixels) / stations.size()},
                {"mean_frame_ms", mean_ms},
                {"max_frame_ms", worst_ms},
                {"seconds", seconds}});
    return 0;
  }
  std::printf(
      "wrote %zu frames (%d x %d) to %s in %.1f s; slice + draw %.2f ms per frame on "
      "average, %.2f ms at most\n",
      stations.size(), display.spec.width_px, display.spec.height_px, a.out.c_str(), seconds,
      mean_ms, worst_ms);
  return 0;
}

}  // namespace

void add_frames(CLI::App& app, Action& run) {
  auto a = std::make_shared<FramesArgs>();
  CLI::App* cmd = app.add_subcommand("frames", "Every display frame of a plan, as PNGs or a video");
  cmd->add_option("PLAN", a->plan, "plan.json")->required();
  cmd->add_option("--out", a->out, "a folder for PNG frames, or a .mp4/.avi/.mkv video")
      ->required();
  cmd->add_option("--color", a->color, "solid, texture or normal")->capture_default_str();
  cmd->add_option("--mode", a->mode, "contour, or slab (fills the surface swept in each frame)")
      ->capture_default_str();
  cmd->add_flag("--uniform", a->uniform, "uniform brightness: dim by the local sweep spacing");
  cmd->add_option("--line-width-mm", a->line_width_mm, "contour line width on the display, mm")
      ->capture_default_str();
  cmd->add_flag("--all", a->all, "include the dark run-up and run-out frames");
  cmd->add_option("--stations", a->stations,
                  "FIRST:LAST: only the plan's stations FIRST to LAST (from 0, lit or not)");
  cmd->add_flag("--json", a->json, "print the figures as JSON");
  cmd->callback([a, &run] { run = [a] { return run_frames(*a); }; });
}

}  // namespace lightpaint::cli
