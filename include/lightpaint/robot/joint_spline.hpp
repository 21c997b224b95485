#pragma once
// The sweep's joint trajectory as quintic segments (docs/robot.md, "The program"): what the
// controller evaluates every period instead of reading one servoj line per period. Knots are
// samples of the sweep with their joint velocities and accelerations; each segment is the
// quintic Hermite polynomial between two knots, as long as the tool (display or camera) it puts
// at every sample stays within the tolerance of the planned pose. Knots are forced one sample
// before the lit part starts and ends, so the program's register writes fall between segments
// and change with the period that puts the arm on the first sample of the new state.
#include <cstddef>
#include <vector>

#include "lightpaint/robot/sweep.hpp"

namespace lightpaint {

struct SplineKnot {
  double t = 0;  ///< s from the sweep's start
  Joints q{}, qd{}, qdd{};
  std::size_t sample = 0;  ///< the sweep sample it sits on
};

struct JointSplineOptions {
  double tolerance_m = 2.5e-5;  ///< the tool's distance from the planned pose at any sample
  double tolerance_deg = 0.01;  ///< and its turn from it
  double max_segment_s = 10;    ///< longest segment (numbers stay well conditioned)
};

struct JointSpline {
  std::vector<SplineKnot> knots;               ///< from rest at t = 0 to rest at the end
  double max_error_mm = 0, max_error_deg = 0;  ///< the tool against the plan at every sample
  double max_joint_speed_fraction = 0;         ///< of the rated speed, the spline's worst joint
  double max_joint_accel_rad_s2 = 0;           ///< the spline's worst joint
  std::size_t segments() const { return knots.empty() ? 0 : knots.size() - 1; }
  /// The joints at time t (clamped to the spline's span).
  Joints at(double t) const;
  /// Their velocities at time t.
  Joints velocity(double t) const;
};

/// Fits the sweep's samples (from rest to rest, at sample_dt). Throws InputError when the sweep
/// has fewer than two samples.
JointSpline fit_joint_spline(const Sweep& sweep, const JointSplineOptions& options = {});

}  // namespace lightpaint
