# Per-gait maps of the signal-based clock sync (configs/dataset.yaml, sync) for the realistic
# Go1 motion (configs/sim/profiles/go1.yaml: trot footfall, torso vibration, touchdown bursts):
# `vins_dataset --sync-model configs/sync/go1_profile.yaml` (the demo's VINS_DEMO_WORLD=go1).
# The maps of configs/dataset.yaml were calibrated on the clean 4-beat walk and give up to
# 222 ms offset errors on these recordings (20/48 within 2 ms and 10 ppm; docs/realism.md);
# these give 4.4 ms / 21.5 ppm at most, 35/48 sessions within 2 ms and 10 ppm, on the demo's
# seed 1 (the stride-to-stride variation of the profile costs them: 2.2 ms and 42/48 without
# it). Calibrated on a HELD-OUT
# simulation (seed 101; the demo uses seed 1):
#   vins_simulate --scenario configs/sim/gait_sessions_go1.yaml --out CAL --seed 101
#   vins_sync_calibrate --config <configs/dataset.yaml without its three maps> --recordings CAL
gait_latency_s:
  walk: 0.00090386   # 382 segments, peak/side-lobe 9.60198, spread 0.784855 ms over 29 recordings, segment rms 1.52319 ms
  run: 0.00024652   # 293 segments, peak/side-lobe 9.33851, spread 0.696812 ms over 20 recordings, segment rms 1.60914 ms
  uphill: 0.000895079   # 216 segments, peak/side-lobe 7.40124, spread 0.785827 ms over 17 recordings, segment rms 1.57662 ms
  downhill: -0.000508983   # 151 segments, peak/side-lobe 8.06303, spread 0.889607 ms over 21 recordings, segment rms 1.54496 ms
gait_latency_per_hz_s:
  walk: 3.65603e-05
  run: 0.000174629
  uphill: 7.88285e-05
  downhill: 0.000268842
gait_latency_per_peak_s:
  walk: 0.00398518
  run: 0.0128032
  uphill: -0.00117828
  downhill: 0.00470916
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
