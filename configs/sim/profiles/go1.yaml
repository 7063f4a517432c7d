# Realistic Unitree Go1 profile (issue 24): the robot's motion as the real recording
# ../shared/data/real/go1_trot/ shows it, for any scenario that says `profile: profiles/go1.yaml`
# (its own keys then change this key by key). The sensors stay the defaults of
# configs/sim/gait_sessions.yaml (BMI088 torso, ICM-20948 foot, 200 Hz).
# tools/sim/scripts/sim_realism.py checks it against the recording through
# configs/sim/go1_trot_realism.yaml (the recording's own motion and IMU rate).
#
# Where each number comes from. "Recording" = go1_trot_torso.csv over the steady trot that
# sim_realism.py uses (3.94-20.80 s: the longest run of front-left touchdowns < 0.8 s apart,
# 1 s trimmed each end; force threshold at 30 % of its p10..p90 range, touchdowns closer than
# 0.2 s merged), with the stride phase interpolated between front-left touchdowns and a
# least-squares fit of the stride harmonics k = 1..10 ("stride-locked"); the rest is "residual":
# - footfall: a Go1 trots at walking speed (diagonal pairs in phase: FL+HR, FR+HL; the four
#   forces' touchdowns pair up). The gait class stays `walk` as labelled (seed 000).
# - stride period 0.496 s (median of every leg's touchdown intervals, 0.496-0.498) at 0.5 m/s:
#   Unitree's controller runs a fixed gait period, so the frequency does not rise with speed here.
# - duty 0.50: stance fraction of the four force readings at the 30 % threshold 0.41 / 0.54 /
#   0.50 / 0.55 (FR, FL, RR, RL), mean 0.50.
# - grf_flatness 0.66: the recording's vertical acceleration at twice the stride frequency (the
#   stride-locked harmonic fit, k = 2) is 2.23 m/s^2, where a half-sine force per stance of a
#   duty-0.5 trot gives 2/3 g = 6.5 m/s^2: 1 - 2.23 / 6.5 = 0.66.
# - attitude at the stride harmonics, from the stride-locked fit of the gyro (rate amplitude
#   / (2 pi k f)): roll at f 0.18 deg, pitch at 2f 0.93 deg, yaw at f 0.33 deg; lateral sway
#   at f from acc_y at k = 1 (0.17 m/s^2): 1.1 mm.
# - torso_vibration: the recording's residual after the stride-locked fit (k = 1..10), RMS per
#   band and body axis while trotting (yaw 1-2.5 Hz is the same on the straights and in the
#   turns, 0.23 / 0.21 rad/s: not the square's corners, which the simulated path has itself).
#   The bands >= 5 Hz rise at each touchdown: their RMS 20-100 Hz is 3.6 / 2.9 / 4.2 m/s^2 (x y z) within 20 ms of a touchdown and 0.6 / 0.5 / 0.9
#   100-140 ms after it (floor / peak below); standing still (the first 2 s) it is
#   0.08 / 0.08 / 0.13 m/s^2, hence none while standing.
# - the turns, from the mocap poses (1610, no stamps; rate 57.5 Hz and offset -1.71 s relative
#   to the IMU clock, estimated by matching the mocap yaw to the integrated gyro: RMS mismatch
#   0.072 rad over the 6.3 rad of turning): the robot slows before each corner and turns it
#   nearly on the spot (motion: turn_*).
# - the swing clearance from the joint angles (q_*: planar leg forward kinematics, thigh and
#   calf 0.213 m): 0.085-0.087 m per leg (median per stride, swing max - stance p10 of the foot
#   below the hip); the simulated foot IMU measured the same way against the torso centre gives
#   0.072 m for swing_height_m 0.06, hence 0.075 for walk (the slopes keep theirs). The stride
#   statistics not measured here (touchdown speed, impact time) stay those of gait_sessions.yaml.
# The four gait classes keep seed 000's labels; the footfall each uses on a Go1:
# - walk, uphill, downhill: the trot measured above (the Go1 trots at walking speed), with the
#   fixed gait period; on slopes the same vibration and attitude (not measured on a slope).
# - run: a trot with flight phases (duty 0.4, stride frequency from dynamic similarity as in
#   gait_sessions.yaml: a fixed 0.5 s period would need 1.3 m strides at 2.6 m/s, beyond a Go1's
#   legs), half-sine stance forces (flights: the legs bounce); vibration and attitude as measured
#   at 0.5 m/s (no faster recording: assumed the same).
motion:
  ramp_s: 0.8                     # mocap speed 0.06 -> 0.40 -> 1.08 m/s at 3.0 / 3.5 / 4.0 s (start)
  speed_variation: 0.6            # the mocap speed on the straights (0.5 s means): std 0.19 m/s of
                                  # 0.73, 26 %; three sinusoids of amplitude 0.6 / 3 give 0.41 x 0.6
  speed_variation_period_s: 4     # assumed from the straights: 0.45 -> 1.0 m/s within 3 s, 1.07 ->
                                  # 0.77 within 1 s (too short for a spectrum)
  turn_radius_m: 0.15             # the mocap path turns its 90 deg corners nearly on the spot
  turn_yaw_rate_max_rads: 1.4     # p99 of the gyro's yaw rate (0.1 s mean) in the turns: 1.41
  turn_anticipation_m: 0.3        # the mocap speed falls from 0.76 (median on the straights) to
                                  # 0.25 m/s (median while |yaw rate| > 1 rad/s) over ~0.5 m
  stride_frequency_variation: 0.15  # stride-to-stride timing: the four feet's touchdown intervals
                                  # (force, steady trot) have a CV of 0.026-0.108 (median 0.06);
                                  # 0.15 gives 0.058 on the simulated foot (seeds 1-3)
  stride_frequency_variation_period_s: 2   # assumed: a few strides
  swing_height_cv: 0.08           # clearance per stride from the joint angles (planar leg FK,
                                  # swing max - stance p10 of the foot below the hip): CV 0.06-0.22
                                  # (median ~0.12); the simulated foot IMU's clearance, computed
                                  # against the torso, varies by 0.095 already: sqrt(0.12^2 - 0.095^2)
  torso_vibration:
    burst_floor: 0.35         # floor / (floor + 2 peak) = 0.24: 1.0 / 4.2 (z, 100-140 ms against 0-20 ms)
    burst_peak: 0.55          # per leg; a diagonal pair lands together
    burst_delay_s: 0.01
    burst_width_s: 0.03
    burst_log_std: 0.35       # the acc 20-100 Hz RMS around each front-left touchdown varies by a
                              # CV of 0.235 over the touchdowns (sim_realism.py); noise bursts of a
                              # fixed amplitude give 0.13-0.15 (seeds 1-3), 0.19 per foot 0.15-0.20
                              # (two feet land at once and average), 0.35: 0.20-0.26 (seeds 1-10)
    grid_rate_hz: 500
    bands:   # residual RMS of the recording, x y z; gyro [rad/s], acc [m/s^2]
      - {hz: [1.0, 2.5],  acc_rms_mps2: [0.46, 0.45, 0.30], gyro_rms_rads: [0.075, 0.122, 0.235]}
      - {hz: [2.5, 5.0],  acc_rms_mps2: [0.46, 0.40, 1.11], gyro_rms_rads: [0.164, 0.279, 0.144]}
      - {hz: [5.0, 10],   acc_rms_mps2: [0.44, 0.42, 1.05], gyro_rms_rads: [0.175, 0.247, 0.057], bursts: true}
      - {hz: [10, 20],    acc_rms_mps2: [1.06, 0.57, 1.39], gyro_rms_rads: [0.177, 0.169, 0.048], bursts: true}
      - {hz: [20, 40],    acc_rms_mps2: [1.89, 0.97, 1.61], gyro_rms_rads: [0.098, 0.104, 0.036], bursts: true}
      - {hz: [40, 70],    acc_rms_mps2: [1.02, 1.26, 1.78], gyro_rms_rads: [0.052, 0.044, 0.038], bursts: true}
      - {hz: [70, 100],   acc_rms_mps2: [0.69, 0.83, 1.66], gyro_rms_rads: [0.070, 0.038, 0.030], bursts: true}
gaits:
  walk:
    duty: 0.50
    leg_phase: [0.0, 0.5, 0.5, 0.0]   # FL, FR, HL, HR: trot
    freq_hz_at_rest: 2.016            # 1 / 0.496 s
    freq_hz_per_mps: 0.0
    speed_mps: [0.25, 0.8]
    swing_height_m: 0.075               # the joint angles give 0.086 m below the hip (swing max - stance p10)
    touchdown_speed_mps: 0.25
    impact_s: 0.012
    roll_amp_deg: 0.18
    pitch_amp_deg: 0.93
    yaw_amp_deg: 0.33
    sway_amp_m: 0.0011
    grf_flatness: 0.66
  uphill:
    duty: 0.50
    leg_phase: [0.0, 0.5, 0.5, 0.0]   # FL, FR, HL, HR: trot
    freq_hz_at_rest: 2.016            # 1 / 0.496 s
    freq_hz_per_mps: 0.0
    speed_mps: [0.2, 0.55]
    swing_height_m: 0.08                # higher clearance on a rising ground
    touchdown_speed_mps: 0.25
    impact_s: 0.012
    roll_amp_deg: 0.18
    pitch_amp_deg: 0.93
    yaw_amp_deg: 0.33
    sway_amp_m: 0.0011
    grf_flatness: 0.66
    slope_deg: [5.0, 20.0]
    height_offset_m: -0.02
  downhill:
    duty: 0.50
    leg_phase: [0.0, 0.5, 0.5, 0.0]   # FL, FR, HL, HR: trot
    freq_hz_at_rest: 2.016            # 1 / 0.496 s
    freq_hz_per_mps: 0.0
    speed_mps: [0.2, 0.5]
    swing_height_m: 0.05
    touchdown_speed_mps: 0.35           # feet drop onto a falling ground
    impact_s: 0.012
    roll_amp_deg: 0.18
    pitch_amp_deg: 0.93
    yaw_amp_deg: 0.33
    sway_amp_m: 0.0011
    grf_flatness: 0.66
    slope_deg: [-20.0, -5.0]
    height_offset_m: -0.03
  run:
    duty: 0.4
    leg_phase: [0.0, 0.5, 0.5, 0.0]
    freq_hz_at_rest: 1.6
    freq_hz_per_mps: 0.55
    speed_mps: [1.2, 2.6]
    swing_height_m: 0.08
    touchdown_speed_mps: 0.5
    impact_s: 0.010
    roll_amp_deg: 0.18
    pitch_amp_deg: 0.93
    yaw_amp_deg: 0.33
    sway_amp_m: 0.0011
    grf_flatness: 0.0
