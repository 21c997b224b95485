#pragma once
// What a display does with light (issue 5, "Display frames"): its pixels, how bright its white
// is, how bright its black still is, and how its light falls off away from the normal.
#include <string_view>

#include "lightpaint/core/display_spec.hpp"

namespace lightpaint {

struct DisplayModel {
  DisplaySpec spec;
  double peak_nits = 500;  ///< white, cd/m²
  /// White over black. An LCD's black is not dark: its light, over a whole exposure, is the haze
  /// that users see around a light painting. An OLED's is: infinity, no black light at all.
  double contrast = 1000;
  /// Luminance towards a viewer at angle θ from the normal: peak · cos(θ)^falloff_exponent.
  double falloff_exponent = 1.5;

  double black_nits() const { return peak_nits / contrast; }
  /// The fraction of the on-axis luminance seen at cos θ (0 behind the display).
  double falloff(double cos_theta) const;
};

/// "ipad-pro-12.9" (LCD: 600 nits, 1000:1, IPS viewing angles), "ipad-pro-13" and "ipad-pro-11"
/// (OLED: 1000 nits, true black, cos θ falloff), "tv-50" (350 nits, 3000:1, a VA panel's steeper
/// falloff), or any display_preset() name with generic LCD values (500 nits,
/// 1000:1). Throws InputError for unknown names, as display_preset().
DisplayModel display_model(std::string_view name);

}  // namespace lightpaint
