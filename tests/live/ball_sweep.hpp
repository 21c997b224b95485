#pragma once
// A sweep whose answer is known, shared by the live layer's tests: a 40 mm ball at the base
// frame's (0.6, 0, 0.3), swept straight through along x at 20 mm/s and 60 fps by the display
// (its normal along x): stations every 1/3 mm from -30 to +30 mm (181), lit from -25 to +25 mm
// (indices 15-165). At distance x from the centre the contour is a circle of radius
// sqrt(20^2 - x^2) mm.
#include <cmath>
#include <numbers>

#include "lightpaint/planning/plan_file.hpp"

namespace lightpaint::test {

inline PlanFile ball_sweep_plan() {
  PlanFile plan;
  plan.display = display_preset("ipad-pro-12.9");
  plan.fps = 60;
  plan.speed_m_s = 0.02;
  plan.T_base_model.translation() = Vec3d(0.6, 0, 0.3);
  for (int i = 0; i <= 180; ++i) {
    Station st;
    st.s = i * 0.06 / 180;
    st.T_model_display.linear() =
        Eigen::AngleAxisd(std::numbers::pi / 2, Vec3d::UnitY()).toRotationMatrix();
    st.T_model_display.translation() = Vec3d(-0.03 + st.s, 0, 0);
    st.lit = std::abs(st.T_model_display.translation().x()) <= 0.025 + 1e-12;
    plan.stations.push_back(st);
  }
  return plan;
}

}  // namespace lightpaint::test
