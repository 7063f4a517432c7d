# The motion of the real recording ../shared/data/real/go1_trot/ (Unitree Go1, its own torso IMU,
# trotting at about 0.5 m/s around a 3 m x 3 m square, 12.8 m), simulated with the realistic
# Go1 profile (configs/sim/profiles/go1.yaml, which cites the source of every number), for
# tools/sim/scripts/sim_realism.py (issue 24): the same statistics computed the same way on both.
#
# Here, as in the recording:
# - the torso IMU at 400 Hz. The Go1's own IMU passes >100 Hz (the recording has 0.7-1.3 m/s^2
#   per axis in 100-200 Hz), so the filter is set to the BMI088's ODR-400 acc bandwidth (145 Hz,
#   data sheet) and its widest gyro setting that does not alias at 400 Hz (116 Hz, ODR 1000
#   filter, decimated); the bands compared end at 100 Hz.
# - the path: the mocap's 3 m square (12.3 m of travel with its sway, ending 0.25 m from its start) at the
#   mocap's median speed on the straights, 0.76 m/s, slowed in the corners by the profile's
#   yaw-rate limit, its speed varied as the profile says. Not simulated: the ~3 s the real robot trots on the spot before it leaves.
profile: profiles/go1.yaml
seed: 42
grid_rate_hz: 2000   # [Hz] the 400 Hz torso IMU needs a finer true-time grid than 1 kHz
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
      - {gait: walk, length_m: 11.6, speed_mps: 0.76}   # the polyline with its corners cut
