# Per-gait maps of the signal-based clock sync (configs/dataset.yaml, sync) for the realistic
# Go1 motion (configs/sim/profiles/go1.yaml: trot footfall, torso vibration, touchdown bursts):
# `vins_dataset --sync-model configs/sync/go1_profile.yaml` (the demo's VINS_DEMO_WORLD=go1).
# The maps of configs/dataset.yaml were calibrated on the clean 4-beat walk and give up to
# 20 ms offset errors on these recordings (docs/realism.md). Calibrated on a HELD-OUT
# simulation (seed 101; the demo uses seed 1):
#   vins_simulate --scenario configs/sim/gait_sessions_go1.yaml --out CAL --seed 101
#   vins_sync_calibrate --config <configs/dataset.yaml without its three maps> --recordings CAL
gait_latency_s:
  walk: 0.00169318   # 382 segments, peak/side-lobe 7.56909, spread 0.565341 ms over 32 recordings, segment rms 1.35831 ms
  run: 0.00374515   # 293 segments, peak/side-lobe 24.2742, spread 0.679631 ms over 22 recordings, segment rms 1.71346 ms
  uphill: 0.000949033   # 216 segments, peak/side-lobe 11.292, spread 0.538877 ms over 24 recordings, segment rms 1.64228 ms
  downhill: 0.00128543   # 151 segments, peak/side-lobe 5.63512, spread 0.557225 ms over 23 recordings, segment rms 1.10002 ms
gait_latency_per_hz_s:
  walk: -2.66878e-05
  run: -0.000600046
  uphill: 0.000409617
  downhill: -6.91576e-05
gait_latency_per_peak_s:
  walk: -0.00163041
  run: -0.00296001
  uphill: -0.00416587
  downhill: 0.000573605
gait_sign:
  walk: 1
  run: 1
  uphill: 1
  downhill: 1
gait_weight:
  walk: 1
  run: 1
  uphill: 1
  downhill: 1
