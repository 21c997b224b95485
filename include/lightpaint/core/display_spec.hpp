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
  /// The device's outer size (its body around the active area, centred on it) and thickness,
  /// for the robot's collision check; 0: the active area with a 10 mm bezel, 10 mm thick.
  double outer_w_m = 0, outer_h_m = 0;
  double thickness_m = 0.01;
  /// The device's mass, for the robot's payload; 0: unknown (a custom size).
  double mass_kg = 0;

  double outer_width_m() const { return outer_w_m > 0 ? outer_w_m : width_m + 0.02; }
  double outer_height_m() const { return outer_h_m > 0 ? outer_h_m : height_m + 0.02; }

  double pixel_pitch_m() const { return width_px > 0 ? width_m / width_px : 0.0; }
};

/// "ipad-pro-12.9" (2732 x 2048 px, 262.9 x 197.1 mm active, 280.6 x 214.9 x 6.4 mm outside),
/// "ipad-pro-13" (2024, OLED: 2752 x 2064 px, 264.8 x 198.6 mm active, 281.6 x 215.5 x 5.1 mm
/// outside), "ipad-pro-11" (2024, OLED: 2420 x 1668 px, 232.8 x 160.5 mm active, 249.7 x 177.5 x
/// 5.3 mm outside), "tv-50" (1920 x 1080 px, 1107 x 623 mm active, 1117 x 648 x 80 mm outside,
/// without its stand),
/// or a custom active area "WxH" in millimetres ("300x200", pixels at 0.1 mm). Throws InputError
/// naming the accepted forms otherwise.
DisplaySpec display_preset(std::string_view name);

}  // namespace lightpaint
