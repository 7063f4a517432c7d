#pragma once
// Navigator config for the perfect synthetic foot IMU (ins/synthetic_foot.hpp) in the slam tests:
// known gravity, and a mean-angular-rate detector that flags exactly the zero-rate stance samples.
#include "vins/ins/zupt_navigator.hpp"

namespace vins::ins::testing {

inline NavigatorConfig PerfectFootConfig(double rate_hz) {
  NavigatorConfig c;
  c.rate_hz = rate_hz;
  c.gravity_mps2 = 9.80665;
  DetectorParams p;
  p.kind = DetectorKind::kMeanAngularRate;
  p.window = 3;
  p.threshold = 1e-6;  // perfect IMU: exactly zero rate in stance
  c.detector.per_gait[Gait::kWalk] = p;
  return c;
}

}  // namespace vins::ins::testing
