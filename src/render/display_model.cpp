#include "lightpaint/render/display_model.hpp"

#include <cmath>
#include <limits>

namespace lightpaint {

double DisplayModel::falloff(double cos_theta) const {
  if (cos_theta <= 0) return 0;
  return std::pow(std::min(1.0, cos_theta), falloff_exponent);
}

DisplayModel display_model(std::string_view name) {
  DisplayModel m;
  m.spec = display_preset(name);
  if (name == "ipad-pro-12.9") {
    m.peak_nits = 600;
    m.contrast = 1000;
    m.falloff_exponent = 1.2;  // IPS: wide viewing angles
  } else if (name == "ipad-pro-13" || name == "ipad-pro-11") {
    // OLED: a pixel that is off emits nothing (Apple gives 2,000,000:1), so the black glows not
    // at all; 1000 nits full-screen (SDR); an emissive panel's wide viewing angles.
    m.peak_nits = 1000;
    m.contrast = std::numeric_limits<double>::infinity();
    m.falloff_exponent = 1.0;
  } else if (name == "tv-50") {
    m.peak_nits = 350;
    m.contrast = 3000;
    m.falloff_exponent = 2.5;  // VA: deeper black, narrower viewing angles
  }
  return m;
}

}  // namespace lightpaint
