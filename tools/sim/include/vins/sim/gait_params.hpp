#pragma once
// Per-gait kinematic parameters of the simulated quadruped (values and their sources are in
// configs/sim/*.yaml). The gait determines the footfall pattern (duty factor, leg phase
// offsets), the stride frequency as a function of speed, the swing and touchdown of each foot,
// and the torso's attitude oscillation.
#include <array>
#include <string>

#include "vins/data/gait.hpp"
#include "vins/sim/robot.hpp"

namespace vins::sim {

struct GaitParams {
  double duty = 0.75;                 ///< [-] stance fraction of a stride (walk ~0.75, trot-run ~0.4)
  std::array<double, kNumLegs> leg_phase{0.0, 0.5, 0.75, 0.25};  ///< [cycles] FL, FR, HL, HR
  double freq_hz_at_rest = 1.0;       ///< [Hz] stride frequency extrapolated to speed 0
  double freq_hz_per_mps = 1.2;       ///< [Hz/(m/s)] stride frequency increase with speed
  double speed_min_mps = 0.2;         ///< [m/s] range the session generator draws speeds from
  double speed_max_mps = 0.8;         ///< [m/s]
  double slope_min_deg = 0.0;         ///< [deg] ground slope range (uphill > 0, downhill < 0 applied)
  double slope_max_deg = 0.0;         ///< [deg]
  double swing_height_m = 0.06;       ///< [m] foot clearance at mid-swing
  double touchdown_speed_mps = 0.3;   ///< [m/s] downward foot speed when it hits the ground
  double impact_s = 0.012;            ///< [s] time the ground takes to stop the foot
  double roll_amp_deg = 1.0;          ///< [deg] torso roll oscillation (at the stride frequency)
  double pitch_amp_deg = 0.8;         ///< [deg] torso pitch oscillation (twice the stride frequency)
  double yaw_amp_deg = 0.8;           ///< [deg] torso yaw oscillation (at the stride frequency)
  double sway_amp_m = 0.006;          ///< [m] lateral torso sway (at the stride frequency)
  double height_offset_m = 0.0;       ///< [m] torso height change w.r.t. standing (crouch < 0)
  /// [-] shape of each leg's vertical ground-reaction force over its stance: 0 a half-sine,
  /// 1 constant (same impulse), in between a blend. A controller that spreads the load evenly
  /// (MPC on a Go1) is flatter than a spring-mass half-sine.
  double grf_flatness = 0.0;

  /// Stride frequency [Hz] at forward speed v [m/s].
  double StrideFrequency(double v_mps) const { return freq_hz_at_rest + freq_hz_per_mps * v_mps; }
  bool IsValid(std::string* why = nullptr) const;
};

/// Parameters for every gait, indexed by vins::Gait.
struct GaitTable {
  std::array<GaitParams, kNumGaits> gaits;
  const GaitParams& operator[](Gait g) const { return gaits[static_cast<int>(g)]; }
  GaitParams& operator[](Gait g) { return gaits[static_cast<int>(g)]; }
  /// Defaults for a Go1-size robot (see configs/sim/gait_sessions.yaml for sources).
  static GaitTable Go1Defaults();
};

}  // namespace vins::sim
