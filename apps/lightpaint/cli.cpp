#include "cli.hpp"

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "lightpaint/core/error.hpp"

namespace lightpaint::cli {

int print_json(const nlohmann::json& j) {
  std::cout << json_text(j, 2) << "\n";
  return 0;
}

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

CLI::Validator in_range(double lo, double hi, bool above_lo) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != 0) return "";  // not a number: CLI11 says so
        if ((above_lo ? v > lo : v >= lo) && v <= hi) return "";
        std::ostringstream s;
        s << "must be " << (above_lo ? "above " : "") << lo << (above_lo ? " and up to " : " to ")
          << hi << ", not " << text;
        return s.str();
      },
      "");
}

CLI::Validator port_number() {
  return in_range(0, 65535);
}

void refuse_empty_and_non_finite(const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() == 0 || opt->get_type_size() == 0) continue;  // not given, or a flag
    const std::string type = opt->get_type_name();
    const bool number = type == "FLOAT" || type == "INT" || type == "UINT";
    for (const std::string& r : opt->results()) {
      if (number && r.find_first_not_of(" \t") != std::string::npos) {
        // NaN and the infinities parse as numbers: no flag means them (0 is "none" or "without
        // end" where a flag has that).
        char* end = nullptr;
        const double v = std::strtod(r.c_str(), &end);
        if (end != r.c_str() && !std::isfinite(v))
          throw InputError(opt->get_name(false, true) + " " + r + ": give a finite number");
        continue;
      }
      if (r.find_first_not_of(" \t") != std::string::npos) continue;
      const std::string name = opt->get_name(false, true);
      throw InputError(name +
                       " was given an empty value: " + (number ? "give a number" : "give one") +
                       (opt->get_positional() ? "" : " or leave the flag out"));
    }
  }
  for (const CLI::App* sub : app.get_subcommands()) refuse_empty_and_non_finite(*sub);
}

FrameOptions FrameFlags::options() const {
  FrameOptions o;
  o.color = parse_color_mode(color);
  o.mode = parse_frame_mode(mode);
  o.line_width_m = line_width_mm / 1000;
  return o;
}

std::optional<bool> FrameFlags::compensation() const {
  return compensate == "auto" ? std::nullopt : std::optional<bool>(compensate == "on");
}

SweepOptions SweepFlags::options() const {
  SweepOptions s = o;
  s.floor_m = floor_mm / 1000;
  s.clearance_m = clearance_mm / 1000;
  s.max_tcp_speed_m_s = max_tcp_speed_mm_s / 1000;
  return s;
}

void add_sweep_flags(CLI::App* cmd, SweepFlags& f, const std::string& exposure_help) {
  cmd->add_option("--exposure", f.o.exposure_s, exposure_help)
      ->default_str("")
      ->check(in_range(0, 3600));
  cmd->add_option("--floor", f.floor_mm,
                  "the table the arm stands on, as a height in the base frame, mm")
      ->check(in_range(-5000, 5000));
  cmd->add_option("--clearance", f.clearance_mm,
                  "no link, display or camera comes closer than this to the floor, the camera, "
                  "an obstacle or another link, mm")
      ->check(in_range(0, 1000));
  cmd->add_option("--max-tcp-speed", f.max_tcp_speed_mm_s, "tool speed limit, mm/s")
      ->check(in_range(0, 5000, true));
  cmd->add_option("--max-joint-accel", f.o.max_joint_accel_rad_s2,
                  "joint acceleration limit, rad/s²")
      ->check(in_range(0, 40, true));
  cmd->add_option("--joint-speed-fraction", f.o.max_joint_speed_fraction,
                  "joints stay under this fraction of their rated speed")
      ->check(in_range(0, 1, true));
}

void add_frame_flags(CLI::App* cmd, FrameFlags& f, const std::string& mode_help) {
  cmd->add_option("--color", f.color, "solid, texture or normal");
  cmd->add_option("--mode", f.mode, mode_help);
  cmd->add_option("--line-width-mm", f.line_width_mm, "contour line width on the display, mm")
      ->check(in_range(0, 50, true));
  cmd->add_flag("--uniform", f.uniform, "uniform brightness: dim by the local sweep spacing");
  cmd->add_option("--compensate", f.compensate,
                  "view compensation for the plan's camera: auto (when it has one), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}));
}

std::string data_dir() {
  // Installed: <prefix>/bin/lightpaint finds <prefix>/share/lightpaint/data. Otherwise the
  // program runs from its build tree and the source tree's data/ is the one.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / LIGHTPAINT_INSTALLED_DATA;
    if (std::filesystem::is_directory(installed, ec)) return installed.string();
  }
  return LIGHTPAINT_DATA_DIR;
}

std::string default_model_path() {
  return data_dir() + "/ChineseDragon-10kv.off";
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  if (tty_) std::fprintf(stderr, "\r\033[K");
}

void Progress::update(std::size_t done) {
  if (!tty_ || total_ == 0) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const int width = 30;
  const int filled = static_cast<int>(width * done / total_);
  std::fprintf(stderr, "\r%s [%s%s] %zu/%zu", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total_);
  std::fflush(stderr);
}

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) {
  g_interrupted = true;
}
}  // namespace

const std::atomic<bool>& catch_interrupt() {
  g_interrupted = false;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  return g_interrupted;
}

void StageProgress::update(const std::string& stage, std::size_t done, std::size_t total) {
  if (!bar_ || stage != stage_) bar_.emplace(stage_ = stage, total);
  bar_->update(done);
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace lightpaint::cli
