#include "lightpaint/core/display_spec.hpp"

#include <cmath>
#include <cstdlib>

#include "lightpaint/core/error.hpp"

namespace lightpaint {

DisplaySpec display_preset(std::string_view name) {
  // Outer sizes: Apple's specification of the 12.9-inch iPad Pro (3rd to 6th generation; the
  // 6th's Wi-Fi mass, 682 g); a typical 50-inch television's panel and back (its stand not
  // included; about 11 kg).
  if (name == "ipad-pro-12.9")
    return {"ipad-pro-12.9", 2732, 2048, 0.2629, 0.1971, 120, 0.2806, 0.2149, 0.0064, 0.682};
  if (name == "tv-50") return {"tv-50", 1920, 1080, 1.107, 0.623, 60, 1.117, 0.648, 0.08, 11.0};
  // Apple's specification of the 13- and 11-inch iPad Pro (M4, 2024): tandem OLED, 264 pixels
  // per inch (the active area from the pixel count), ProMotion up to 120 Hz; Wi-Fi masses 579 g
  // and 444 g.
  if (name == "ipad-pro-13")
    return {"ipad-pro-13", 2752, 2064, 0.264776, 0.198582, 120, 0.2816, 0.2155, 0.0051, 0.579};
  if (name == "ipad-pro-11")
    return {"ipad-pro-11", 2420, 1668, 0.232833, 0.160482, 120, 0.2497, 0.1775, 0.0053, 0.444};
  const std::string text(name);
  const std::size_t x = text.find('x');
  if (x != std::string::npos) {
    char* end = nullptr;
    const double w = std::strtod(text.c_str(), &end);
    const bool w_ok = end == text.c_str() + x;
    const double h = std::strtod(text.c_str() + x + 1, &end);
    const bool h_ok = end == text.c_str() + text.size() && x + 1 < text.size();
    if (w_ok && h_ok && std::isfinite(w) && std::isfinite(h) && w > 0 && h > 0 && w < 1e5 &&
        h < 1e5) {
      DisplaySpec d;
      d.name = text;
      d.width_m = w / 1000.0;
      d.height_m = h / 1000.0;
      d.width_px = static_cast<int>(std::lround(w * 10));
      d.height_px = static_cast<int>(std::lround(h * 10));
      return d;
    }
  }
  throw InputError("unknown display '" + text +
                   "': use ipad-pro-12.9, ipad-pro-13, ipad-pro-11, tv-50, or the active area in "
                   "millimetres as WxH "
                   "(e.g. 300x200)");
}

}  // namespace lightpaint
