# VINS (vins_zupt) configuration: foot-IMU strapdown INS + ESKF + gait-switched ZUPT.
# One configuration for every trial of ../shared/data/real/pyshoe_vicon (MicroStrain, 200 Hz).
# Units are in the key names. Unknown keys are errors.
rate_hz: 200                 # expected foot-IMU rate; the median rate must be within rate_tolerance
rate_tolerance: 0.1
nominal_dt: false            # integrate with the time stamps (true: 1/rate_hz, as PyShoe)
gyro_samples: point         # gyro sample = rate at t_k; the interval uses the trapezoid (zupt_navigator.hpp). PyShoe, one config: median ratio 1.18 / worst 0.399 m (interval: 1.21 / 0.400 m)
coning_correction: true     # Bortz rotation vector from 3 point samples instead of the trapezoid (zupt_navigator.hpp): PyShoe median 1.180 -> 1.171, worst 0.399 m
gravity_mps2: 9.8029         # 0: use |f| measured during the still alignment
zero_angular_rate: false     # also a zero angular-rate update at stance samples
covariance_step: 4           # covariance propagated (and ZUPTs applied) every N samples (1: PyShoe)
min_stance_samples: 3        # shorter stance runs do not start a stride
alignment:
  window_s: 0.1              # still window averaged for roll/pitch
  search_s: 10.0             # it must start within this time of the first sample
  max_gyro_radps: 0.05
  max_acc_std_mps2: 0.1
filter:                      # PyShoe's filter values (per-sample noise std, see eskf.hpp)
  sigma_acc_mps2: 0.5
  sigma_gyro_radps: 0.0087266463     # 0.5 deg/s
  sigma_acc_bias_rw: 0.0             # [m/s^2/sqrt(s)] 0: accelerometer bias off
  sigma_gyro_bias_rw: 0.0            # [rad/s/sqrt(s)] 0: gyro bias off
  sigma_zupt_mps: 0.01
  sigma_zaru_radps: 0.001
  position_step: pyshoe              # standard | pyshoe
  init_sigma_p_m: 1.0e-5
  init_sigma_v_mps: 1.0e-5
  init_sigma_att_rad: 0.0017453293   # 0.1 deg
  init_sigma_ba_mps2: 0.0
  init_sigma_bg_radps: 0.0
input:
  csv:                               # layout of a foot-IMU CSV (vins_zupt --input X.csv)
    time_column: t
    index_column: sample             # used (divided by rate_hz) when there is no time column
    acc_columns: [acc_x, acc_y, acc_z]
    gyro_columns: [gyro_x, gyro_y, gyro_z]
    acc_unit: m/s^2                  # m/s^2 | g
    gyro_unit: rad/s                 # rad/s | deg/s
zupt:
  default_gait: walk                 # gait when no labels are given
  # Per gait: SHOE (Skog 2010, PyShoe scaling) with a threshold relative to the recent stance
  # floor: gamma_k = clamp(10^margin * min_{|j-k| <= L/2} T_j, min, max)  (zero_velocity_detector.hpp).
  gaits:
    walk: &shoe_adaptive
      detector: shoe
      window: 5
      block_windows: true
      sigma_a_mps2: 0.00098
      sigma_w_radps: 8.7266463e-5
      g_mps2: 9.8029
      threshold_mode: adaptive
      threshold: 1.0e7               # used by threshold_mode: fixed
      adaptive_window_s: 1.5
      adaptive_causal: false
      adaptive_margin_log10: 0.6
      min_threshold: 1.0e6            # below: always stance (still periods)
      max_threshold: 1.0e10           # above: never stance
      min_stance_s: 0                 # [s] drop stance runs shorter than this (0: keep all)
    run: *shoe_adaptive
    uphill: *shoe_adaptive
    downhill: *shoe_adaptive
