#pragma once
// What lightpaint knows about a display: its pixels and the size of its active area.
#include <string>
#include <string_view>

namespace lightpaint {

struct DisplaySpec {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  double width_m = 0;   ///< active area, along pixel rows (the display frame's x)
  double height_m = 0;  ///< along pixel columns (y)
  double refresh_hz = 60;

  double pixel_pitch_m() const { return width_px > 0 ? width_m / width_px : 0.0; }
};

/// "ipad-pro-12.9" (2732 x 2048 px, 262.9 x 197.1 mm), "tv-50" (1920 x 1080 px, 1107 x 623 mm),
/// or a custom active area "WxH" in millimetres ("300x200", pixels at 0.1 mm). Throws InputError
/// naming the accepted forms otherwise.
DisplaySpec display_preset(std::string_view name);

}  // namespace lightpaint
