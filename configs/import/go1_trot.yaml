# ../shared/data/real/go1_trot: Unitree Go1 trotting at about 0.5 m/s (Cerberus2.0, as extracted
# by mrsp/serow): the robot's own torso IMU at 400 Hz with a time column in s, already in SI.
# The foot force and joint columns are ignored here (tools/sim/scripts/sim_realism.py reads
# them); go1_trot_mocap.csv beside it holds torso poses without time stamps, not an IMU log.
files: [go1_trot_torso.csv]
time:
  column: t
  units: s
streams:
  - name: torso
    sensor: Unitree Go1 torso IMU
    acc: [acc_x, acc_y, acc_z]
    gyro: [gyro_x, gyro_y, gyro_z]
