#pragma once
#include "lightpaint/core/pose.hpp"

namespace lightpaint {

/// One display pose of a sweep: the plan's stations are one per display frame, at the frame
/// spacing (display speed / frame rate).
struct Station {
  double s = 0;          ///< arc length along the path from its start (run-up included), m
  Pose T_model_display;  ///< the display frame in the model frame (architecture.md)
  bool lit = false;      ///< in the lit part (between the run-up and the run-out)
};

}  // namespace lightpaint
