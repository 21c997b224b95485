#pragma once
// The native window display (docs/live.md): a monitor or TV wired to this computer, through SDL2.
// A borderless full-screen window on a chosen screen, frames drawn as filled geometry (each
// segment a quad the line's width wide, each point a disc: round joins and caps) and presented
// at the screen's refresh (vsync where the driver has it; paced by a clock where it does not,
// as under Xvfb), the newest frame at each refresh. Each present is reported, and refreshes that
// came and went without one are counted.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lightpaint/live/live_loop.hpp"

namespace lightpaint {

struct WindowDisplayOptions {
  int screen = 0;          ///< which display (SDL's index)
  bool fullscreen = true;  ///< borderless, the whole screen; false: a window of the frame's size
  double refresh_hz = 0;   ///< 0: the screen's own mode (60 when it says none)
};

struct WindowFigures {
  std::uint64_t presents = 0;
  std::uint64_t missed_refreshes = 0;  ///< refresh periods that passed with no present
  double refresh_hz = 0;
  bool vsync = false;  ///< the driver's vsync (else a clock paces the presents)
  int width = 0, height = 0;
  std::string driver;  ///< SDL's video and render drivers
};

class WindowDisplay final : public FrameSink {
 public:
  /// Opens the window (on its own thread). Throws Error when there is no display to open it on
  /// (no $DISPLAY, an unknown screen).
  explicit WindowDisplay(WindowDisplayOptions options = {});
  ~WindowDisplay() override;
  WindowDisplay(const WindowDisplay&) = delete;
  WindowDisplay& operator=(const WindowDisplay&) = delete;

  void publish(std::uint64_t sequence, const std::vector<std::uint8_t>& message) override;
  void take_reports(std::vector<SinkReport>& out) override;
  bool connected() const override { return true; }
  std::string describe() const override;
  WindowFigures figures() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lightpaint
