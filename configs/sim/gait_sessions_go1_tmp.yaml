# Default simulation scenario: quadruped gait sessions for the gait classifier and the four
# virtual-foot-IMU regressors (issue 2). `vins_simulate --scenario configs/sim/gait_sessions.yaml
# --out DIR` writes DIR/<session>.h5 per session (README "Recording file").
# 48 generated sessions of 130-220 s of motion (+ 3 s still at the start, 1.5 s ramp, 2 s still
# at the end): about 2.4 h in all; patterns cycle so that every gait is well represented and
# half of the sessions switch gait as a controller does.
# Units are in the key names. Unknown keys are errors.
profile: profiles/go1.yaml
seed: 20240601
grid_rate_hz: 1000   # [Hz] true-time grid of the ideal signals (5x the IMU rate; impacts last ~10 ms)
truth_rate_hz: 200   # [Hz] truth samples (tau axis)

# Unitree Go1 geometry: URDF of unitree_ros (robots/go1_description/urdf/go1.urdf): hip joints at
# x = +-0.1881 m, y = +-0.04675 m, thigh offset 0.08 m, thigh 0.213 m, calf 0.213 m, foot sphere
# radius 0.02 m. Mass 12 kg and standing height about 0.28 m: Unitree Go1 product specification
# (dimensions 645 x 280 x 400 mm standing, weight about 12 kg). Calf + foot mass about 0.3 kg (URDF
# calf link 0.166 kg + foot 0.06 kg, plus the share of the thigh that stops with the foot).
robot:
  hip_x_m: 0.1881
  hip_y_m: 0.04675
  thigh_offset_m: 0.08
  thigh_m: 0.213
  calf_m: 0.213
  foot_radius_m: 0.02
  stand_height_m: 0.28
  body_mass_kg: 12.0
  leg_mass_kg: 0.3
  foot_imu_height_m: 0.05   # issue 2 / SYSTEM.md: 1.97 in (5 cm) above the bottom of the foot
  imu_leg: FL

motion:
  turn_radius_m: 1.5          # [m] smallest radius at corners (Go1 turns on the spot; 1.5 m keeps yaw rates ~0.5 rad/s)
  transition_s: 1.5           # [s] gait/speed blend at a schedule change (controller transition)
  ramp_s: 1.5                 # [s] start-up / stopping
  slope_blend_m: 1.5          # [m] ramp foot/top rounding
  speed_variation: 0.12       # [-] slow relative speed variation within a segment (operator joystick)
  speed_variation_period_s: 20
  grid_dt_s: 0.005

# Gait parameters. Sources: seed 000 (gaits walk, run, uphill/downhill on a quadruped);
# SYSTEM.md (walk duty about 0.75, run = trot with flight phases duty about 0.4, slopes 5-20 deg);
# Unitree Go1 specification (speeds up to about 3.5 m/s). Stride frequency f = f0 + k v: a linear
# fit of dynamic similarity for quadrupeds (Alexander & Jayes 1983, relative stride length
# lambda / h = 2.3 Fr^0.3, Fr = v^2 / (g h), hip height h = 0.3 m): walk 1.23 / 1.55 / 1.94 Hz at
# 0.25 / 0.5 / 0.8 m/s (law: 1.15 / 1.5 / 1.8 Hz), trot 2.26 / 2.7 / 3.03 Hz at 1.2 / 2 / 2.6 m/s
# (law: 2.15 / 2.63 / 2.93 Hz). Swing clearance 5-8 cm and
# touchdown speeds 0.2-0.5 m/s: typical MPC/RL controller swing trajectories on the Go1/A1
# (assumed, not measured). Impact duration 10-12 ms: rubber foot on hard ground (assumed).
# Attitude oscillations of 0.5-1.5 deg: assumed order of magnitude (no published Go1 torso log).

# IMU error models. "+-X" datasheet tolerances are taken as 3 sigma. Bias instability / random
# walk that a datasheet does not give are marked "assumed" (typical Allan-variance figures of
# that sensor class).
imu:
  torso:
    # Bosch Sensortec BMI088, data sheet BST-BMI088-DS001 (rev. 1.3/1.4).
    model: Bosch BMI088
    rate_hz: 200
    enable_errors: true
    acc:
      noise_density_ug_rthz: 175      # DS: output noise density 175 ug/sqrt(Hz) typ. (normal mode)
      bias_instability_ug: 40         # assumed (not in DS)
      bias_corr_time_s: 300
      bias_random_walk_ug_rts: 4      # assumed (not in DS)
      turn_on_bias_mg: 6.7            # DS: zero-g offset +-20 mg typ. -> sigma 20/3
      scale_error_pct: 0.33           # assumed from the DS sensitivity tolerance class (+-1 %)
      cross_axis_pct: 0.33            # DS: cross-axis sensitivity 1 % (as 3 sigma)
      range_g: 6                      # DS: ranges +-3/6/12/24 g; +-6 g configured
      sensitivity_lsb_per_g: 5460     # DS: 5460 LSB/g at +-6 g (16 bit)
      bandwidth_hz: 80                # DS: ODR 200 Hz normal mode -> 80 Hz 3 dB bandwidth
    gyro:
      noise_density_dps_rthz: 0.014   # DS: rate noise density 0.014 deg/s/sqrt(Hz)
      bias_instability_dph: 2.0       # DS: bias stability 2 deg/h
      bias_corr_time_s: 300
      bias_random_walk_dph_rth: 10    # assumed (not in DS)
      turn_on_bias_dps: 0.33          # DS: zero-rate offset +-1 deg/s -> sigma 1/3
      scale_error_pct: 0.33           # DS: sensitivity tolerance +-1 %
      cross_axis_pct: 0.33            # DS: cross-axis sensitivity +-1 %
      range_dps: 1000                 # DS: +-125 ... +-2000 deg/s; +-1000 configured
      sensitivity_lsb_per_dps: 32.768 # DS: 32.768 LSB/(deg/s) at +-1000 deg/s
      bandwidth_hz: 64                # DS: ODR 200 Hz / filter bandwidth 64 Hz setting
    clock:
      offset_s: [0.01, 0.08]          # [s] |offset| of the clock at tau = 0 (tens of ms, issue 2)
      drift_ppm: [10, 50]             # [ppm] |drift| (crystal tolerance class, tens of ppm)
      jitter_s: 5.0e-5                # [s] timestamp jitter std
      drop_prob: 0.001                # lost samples (host reads)
      drop_burst_prob: 1.0e-4
      drop_burst_max: 20
  foot:
    # TDK InvenSense ICM-20948, data sheet DS-000189 rev. 1.3.
    model: TDK InvenSense ICM-20948
    rate_hz: 200
    enable_errors: true
    acc:
      noise_density_ug_rthz: 230      # DS Table 2: noise spectral density 230 ug/sqrt(Hz)
      bias_instability_ug: 100        # assumed (not in DS)
      bias_corr_time_s: 300
      bias_random_walk_ug_rts: 10     # assumed (not in DS)
      turn_on_bias_mg: 8.3            # DS: zero-g initial tolerance +-25 mg (component) -> sigma 25/3
      scale_error_pct: 0.17           # DS: sensitivity initial tolerance +-0.5 %
      cross_axis_pct: 0.67            # DS: cross-axis sensitivity +-2 %
      range_g: 16                     # DS: +-2/4/8/16 g; +-16 g configured (touchdown impacts)
      sensitivity_lsb_per_g: 2048     # DS: 2048 LSB/g at +-16 g
      bandwidth_hz: 111.4             # DS: programmable DLPF 5.7-246 Hz; 111.4 Hz setting
    gyro:
      noise_density_dps_rthz: 0.015   # DS Table 1: rate noise spectral density 0.015 dps/sqrt(Hz)
      bias_instability_dph: 10        # assumed (not in DS; consumer MEMS class)
      bias_corr_time_s: 300
      bias_random_walk_dph_rth: 30    # assumed (not in DS)
      turn_on_bias_dps: 1.67          # DS: initial ZRO tolerance +-5 dps -> sigma 5/3
      scale_error_pct: 0.5            # DS: sensitivity initial tolerance +-1.5 %
      cross_axis_pct: 0.67            # DS: cross-axis sensitivity +-2 %
      range_dps: 2000                 # DS: +-250/500/1000/2000 dps; +-2000 configured
      sensitivity_lsb_per_dps: 16.4   # DS: 16.4 LSB/dps at +-2000 dps
      bandwidth_hz: 119.5             # DS: programmable DLPF; 119.5 Hz setting
    clock:
      offset_s: [0.01, 0.08]
      drift_ppm: [10, 50]
      jitter_s: 5.0e-5
      drop_prob: 0.002
      drop_burst_prob: 1.0e-4
      drop_burst_max: 20

generate:
  count: 48
  name_prefix: gs
  duration_s: [130, 220]     # [s] moving time per session
  segment_s: [20, 60]        # [s] per gait segment (walks between hills: half)
  leg_m: [10, 40]            # [m] route polyline legs
  turn_deg: [15, 110]        # [deg] turn at each waypoint
  still_start_s: 3.0
  still_end_s: 2.0
  patterns: [walk, run, hill, walk_run, mixed, downhill_first]
