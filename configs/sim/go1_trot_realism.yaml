# The motion of the real recording ../shared/data/real/go1_trot/ (Unitree Go1, its own torso IMU,
# trotting at about 0.5 m/s around a 3 m x 3 m square, 12.8 m), simulated with the realistic
# Go1 profile, for tools/sim/scripts/sim_realism.py (issue 24): the same statistics computed the
# same way on both. Everything not given takes the defaults of configs/sim/gait_sessions.yaml.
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
#   turns, 0.23 / 0.21 rad/s: not the square's corners, which the simulated path has itself). The bands >= 5 Hz rise at each touchdown: their RMS
#   20-100 Hz is 3.6 / 2.9 / 4.2 m/s^2 (x y z) within 20 ms of a touchdown and 0.6 / 0.5 / 0.9
#   100-140 ms after it (floor / peak below); standing still (the first 2 s) it is
#   0.08 / 0.08 / 0.13 m/s^2, hence none while standing.
# - the torso IMU: 400 Hz like the recording's. The Go1's own IMU passes >100 Hz (the recording
#   has 0.7-1.3 m/s^2 per axis in 100-200 Hz), so the filter is set to the BMI088's ODR-400
#   acc bandwidth (145 Hz, data sheet) and its widest gyro setting that does not alias at
#   400 Hz (116 Hz, ODR 1000 filter, decimated); the bands compared end at 100 Hz.
seed: 42
grid_rate_hz: 2000   # [Hz] the 400 Hz torso IMU needs a finer true-time grid than 1 kHz
motion:
  turn_radius_m: 0.6          # the recording turns 90 deg corners on a 3 m square (mocap path)
  speed_variation: 0.05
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
    speed_mps: [0.4, 0.6]
    swing_height_m: 0.06
    touchdown_speed_mps: 0.25
    impact_s: 0.012
    roll_amp_deg: 0.18
    pitch_amp_deg: 0.93
    yaw_amp_deg: 0.33
    sway_amp_m: 0.0011
    grf_flatness: 0.66
imu:
  torso:
    rate_hz: 400
    acc: {bandwidth_hz: 145}
    gyro: {bandwidth_hz: 116}
sessions:
  - name: go1_trot_square
    waypoints: [[0, 0], [3, 0], [3, 3], [0, 3], [0, 0.25]]
    still_start_s: 0.5
    still_end_s: 3.0
    schedule:
      - {gait: walk, length_m: 12.5, speed_mps: 0.5}
