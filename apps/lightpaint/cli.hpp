#pragma once
// Shared pieces of the lightpaint subcommands.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lightpaint/core/parse.hpp"
#include "lightpaint/core/pose.hpp"
#include "lightpaint/core/types.hpp"
#include "lightpaint/render/frame.hpp"
#include "lightpaint/robot/sweep.hpp"

namespace lightpaint::cli {

/// Each subcommand registers itself and sets `run` to its action when selected.
using Action = std::function<int()>;
void add_info(CLI::App& app, Action& run);
void add_slice(CLI::App& app, Action& run);
void add_slice_bench(CLI::App& app, Action& run);
void add_demo(CLI::App& app, Action& run);
void add_plan(CLI::App& app, Action& run);
void add_calibrate(CLI::App& app, Action& run);
void add_frames(CLI::App& app, Action& run);
void add_live(CLI::App& app, Action& run);
void add_preview(CLI::App& app, Action& run);
void add_program(CLI::App& app, Action& run);
void add_robot(CLI::App& app, Action& run);
void add_sim_robot(CLI::App& app, Action& run);
void add_kinetic(CLI::App& app, Action& run);

/// Prints a JSON document on stdout; returns 0, the command's status.
int print_json(const nlohmann::json& j);
/// A JSON document's text; text from outside (file names, model metadata) that is not UTF-8 is
/// replaced (U+FFFD), not thrown on.
std::string json_text(const nlohmann::json& j, int indent = -1);

/// The bundled default model.
/// CLI11 reads an empty value ("--duration ''") of a number flag as 0, which for some flags means
/// "without end", and several text flags mean "not given" when empty ("--robot ''" would plan
/// without the arm): a value given empty is refused (InputError), for every flag and argument, and
/// so is NaN or an infinity for a number flag (NaN compares false, so a check "x > 0" lets it by).
void refuse_empty_and_non_finite(const CLI::App& app);

/// A number flag's check: from `lo` to `hi` (inclusive; above `lo` with `above_lo`), refused
/// otherwise as "--flag: must be ...". Not shown in --help (the help text says the unit).
CLI::Validator in_range(double lo, double hi, bool above_lo = false);
/// A port number, 0 to 65535.
CLI::Validator port_number();

/// The display frames' flags (frames, live, shoot, preview): --color, --mode, --line-width-mm,
/// --uniform.
struct FrameFlags {
  std::string color = "solid", mode = "contour";
  double line_width_mm = 0.3;
  bool uniform = false;
  std::string compensate = "auto";  ///< view compensation: auto (the plan's camera), on, off
  FrameOptions options() const;     ///< throws InputError for an unknown colour or mode
  std::optional<bool> compensation() const;  ///< unset for auto
};
void add_frame_flags(CLI::App* cmd, FrameFlags& flags,
                     const std::string& mode_help = "contour or slab");

/// The arm's limits of a sweep (program, kinetic): --exposure, --floor, --clearance,
/// --max-tcp-speed, --max-joint-accel, --joint-speed-fraction; lengths in mm at the edge.
struct SweepFlags {
  SweepOptions o;  ///< the flags whose units agree (exposure_s, accelerations, fractions)
  double floor_mm = 0, clearance_mm = 20, max_tcp_speed_mm_s = 1000;
  SweepOptions options() const;
};
void add_sweep_flags(CLI::App* cmd, SweepFlags& flags, const std::string& exposure_help);

/// The bundled models' folder: the installed one beside the program, else the source tree's.
std::string data_dir();
std::string default_model_path();

/// A progress bar on stderr, drawn only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void update(std::size_t done);

 private:
  std::string label_;
  std::size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
};

/// One progress bar per stage of a long job: a new bar whenever the stage's name changes.
class StageProgress {
 public:
  void update(const std::string& stage, std::size_t done, std::size_t total);

 private:
  std::string stage_;
  std::optional<Progress> bar_;
};

/// Ctrl-C and SIGTERM set the flag returned (cleared first): for the commands that run until
/// they are stopped.
const std::atomic<bool>& catch_interrupt();

double ms_since(std::chrono::steady_clock::time_point start);

}  // namespace lightpaint::cli
