#include "vins/sim/gait_params.hpp"

#include <cmath>

namespace vins::sim {

bool GaitParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(duty > 0.2 && duty < 0.95)) return fail("duty must be in (0.2, 0.95)");
  for (double p : leg_phase)
    if (!(p >= 0 && p < 1)) return fail("leg_phase entries must be in [0, 1)");
  if (!(freq_hz_at_rest > 0.2 && freq_hz_at_rest < 6)) return fail("freq_hz_at_rest must be in (0.2, 6)");
  if (!(freq_hz_per_mps >= 0 && freq_hz_per_mps < 5)) return fail("freq_hz_per_mps must be in [0, 5)");
  if (!(speed_min_mps > 0 && speed_max_mps >= speed_min_mps && speed_max_mps < 6))
    return fail("speed range must satisfy 0 < speed_min_mps <= speed_max_mps < 6");
  if (!(std::abs(slope_min_deg) <= 30 && std::abs(slope_max_deg) <= 30 && slope_max_deg >= slope_min_deg))
    return fail("slope range must be within [-30, 30] deg and ordered");
  if (!(swing_height_m > 0 && swing_height_m < 0.2)) return fail("swing_height_m must be in (0, 0.2)");
  if (!(touchdown_speed_mps >= 0 && touchdown_speed_mps < 3))
    return fail("touchdown_speed_mps must be in [0, 3)");
  if (!(impact_s > 0.001 && impact_s < 0.1)) return fail("impact_s must be in (0.001, 0.1)");
  if (!(roll_amp_deg >= 0 && roll_amp_deg < 15 && pitch_amp_deg >= 0 && pitch_amp_deg < 15 &&
        yaw_amp_deg >= 0 && yaw_amp_deg < 15))
    return fail("attitude amplitudes must be in [0, 15) deg");
  if (!(sway_amp_m >= 0 && sway_amp_m < 0.05)) return fail("sway_amp_m must be in [0, 0.05)");
  if (!(std::abs(height_offset_m) < 0.1)) return fail("|height_offset_m| must be < 0.1");
  if (!(grf_flatness >= 0 && grf_flatness <= 1)) return fail("grf_flatness must be in [0, 1]");
  return true;
}

GaitTable GaitTable::Go1Defaults() {
  // Sources and reasoning: configs/sim/gait_sessions.yaml (the same numbers, commented).
  GaitTable t;
  GaitParams walk;
  walk.duty = 0.75;
  walk.leg_phase = {0.0, 0.5, 0.75, 0.25};  // lateral-sequence walk: HL, FL, HR, FR
  walk.freq_hz_at_rest = 0.9;
  walk.freq_hz_per_mps = 1.3;
  walk.speed_min_mps = 0.25;
  walk.speed_max_mps = 0.8;
  walk.swing_height_m = 0.06;
  walk.touchdown_speed_mps = 0.25;
  walk.impact_s = 0.012;
  walk.roll_amp_deg = 1.2;
  walk.pitch_amp_deg = 0.6;
  walk.yaw_amp_deg = 0.8;
  walk.sway_amp_m = 0.008;
  t[Gait::kWalk] = walk;

  GaitParams run;
  run.duty = 0.4;
  run.leg_phase = {0.0, 0.5, 0.5, 0.0};  // trot: diagonal pairs FL+HR, FR+HL
  run.freq_hz_at_rest = 1.6;
  run.freq_hz_per_mps = 0.55;
  run.speed_min_mps = 1.2;
  run.speed_max_mps = 2.6;
  run.swing_height_m = 0.08;
  run.touchdown_speed_mps = 0.5;
  run.impact_s = 0.010;
  run.roll_amp_deg = 1.5;
  run.pitch_amp_deg = 1.0;
  run.yaw_amp_deg = 1.0;
  run.sway_amp_m = 0.004;
  t[Gait::kRun] = run;

  GaitParams up = walk;
  up.speed_min_mps = 0.2;
  up.speed_max_mps = 0.55;
  up.slope_min_deg = 5;
  up.slope_max_deg = 20;
  up.duty = 0.72;
  up.swing_height_m = 0.08;
  up.touchdown_speed_mps = 0.2;
  up.height_offset_m = -0.02;
  t[Gait::kUphill] = up;

  GaitParams down = walk;
  down.speed_min_mps = 0.2;
  down.speed_max_mps = 0.5;
  down.slope_min_deg = -20;
  down.slope_max_deg = -5;
  down.duty = 0.78;
  down.swing_height_m = 0.05;
  down.touchdown_speed_mps = 0.35;
  down.height_offset_m = -0.03;
  t[Gait::kDownhill] = down;
  return t;
}

}  // namespace vins::sim
