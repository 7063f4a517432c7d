# One route of about 360 m with walking, uphill and downhill (seed 000 §4: "a three-dimensional
# route with a total distance of about 350 m, involving walking and traveling uphill and
# downhill"), for the VINS drift test of issue 5. Starts and ends with the robot standing still
# (5 s / 3 s) for the initial alignment. Robot, gaits and IMUs: the code defaults, which equal
# configs/sim/gait_sessions.yaml (Go1 geometry, BMI088 torso IMU, ICM-20948 foot IMU, 200 Hz).
# Distances are along the path; the realised distance differs by the speed variation (~1 %).
seed: 350
# The same two IMU units also go through a multi-position calibration before the route
# (DIR/route_350m_imu_calibration.h5; vins_calibrate_imu; README "IMU calibration"): 30 rests,
# the first 10 s, then 3 s each, turned by 60-150 deg about random axes in 2 s. Only the units'
# scale and cross-axis matrices are shared with the route; biases, noise and clocks are new.
imu_calibration: {poses: 30, first_hold_s: 10.0, hold_s: 3.0, turn_s: 2.0, min_turn_deg: 60, max_turn_deg: 150}
sessions:
  - name: route_350m
    waypoints: [[0, 0], [110, 0], [110, 70], [10, 70], [10, 20], [70, 20]]
    still_start_s: 5.0
    still_end_s: 3.0
    schedule:
      - {gait: walk, length_m: 80, speed_mps: 0.6}
      - {gait: uphill, length_m: 40, speed_mps: 0.4, slope_deg: 10}
      - {gait: walk, length_m: 30, speed_mps: 0.5}
      - {gait: downhill, length_m: 40, speed_mps: 0.35, slope_deg: -10}
      - {gait: walk, length_m: 70, speed_mps: 0.65}
      - {gait: uphill, length_m: 30, speed_mps: 0.35, slope_deg: 15}
      - {gait: downhill, length_m: 30, speed_mps: 0.3, slope_deg: -15}
      - {gait: walk, length_m: 40, speed_mps: 0.55}
