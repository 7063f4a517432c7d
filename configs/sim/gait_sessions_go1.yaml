# Gait sessions of the realistic Go1 (issue 24): configs/sim/gait_sessions.yaml (the clean
# world, unchanged) with the motion of configs/sim/profiles/go1.yaml, which takes every number it
# can from the real go1_trot recording: the trot footfall at walking speeds, its stride period,
# stance-force shape and attitude, the torso vibration and touchdown bursts, the speed changes
# and the tight, slowed turns. Here beyond gait_sessions.yaml:
# - legs of 3-40 m and turns up to 120 deg: the recording's 3 m square with 90 deg corners is
#   one way a Go1 is walked indoors (gait_sessions.yaml draws 10-40 m legs, 15-110 deg);
# - pauses: after a segment that is not a run, with probability 0.3, the robot trots on the spot
#   for 2-5 s (the recording trots on the spot for 3 s before it leaves; the probability is
#   assumed: an operator who stops now and then).
# `vins_simulate --scenario configs/sim/gait_sessions_go1.yaml --out DIR`; the gait classifier
# trained on it is scored on the real go1_trot by tools/sim/scripts/classify_go1_trot.py.
# The robot's geometry and the IMUs are the code's defaults, which are gait_sessions.yaml's
# (sim_scenario_test checks that they are).
# Units are in the key names. Unknown keys are errors.
profile: profiles/go1.yaml
seed: 20240601
grid_rate_hz: 1000   # [Hz] true-time grid of the ideal signals (5x the IMU rate; impacts last ~10 ms)
truth_rate_hz: 200   # [Hz] truth samples (tau axis)

generate:
  count: 48
  name_prefix: gs
  duration_s: [130, 220]     # [s] moving time per session
  segment_s: [20, 60]        # [s] per gait segment (walks between hills: half)
  leg_m: [3, 40]            # [m] route polyline legs
  turn_deg: [15, 120]        # [deg] turn at each waypoint
  still_start_s: 3.0
  still_end_s: 2.0
  patterns: [walk, run, hill, walk_run, mixed, downhill_first]
  pause_probability: 0.3
  pause_s: [2, 5]
