# ResNet-GRU virtual foot IMU, one model per gait (vins_train_regressor). Seed 000 §3.2.1.
# Sized for a 2-core CPU: ~30k parameters, GRU over W/downsample steps. One intra-op thread:
# on a shared machine two threads were 20-50x slower (OpenMP spin-waiting under
# oversubscription): a pooled epoch took ~100 s with 2 threads and ~5 s with 1 at load ~7.
model:
  channels: 24        # residual block feature channels
  blocks: 3           # residual blocks (2 convolutions each)
  kernel: 5           # [samples] convolution kernel
  downsample: 8       # stem stride; the head emits 8 samples per GRU step (GRU over W/8 steps)
  gru_hidden: 48
  gru_layers: 1
  dropout: 0.0
train:
  epochs: 80
  batch_size: 64
  lr: 0.003
  weight_decay: 0.0001
  patience: 12
  seed: 0
  stance_weight: 3.0          # extra weight of low-motion samples (see regress_trainer.hpp)
  stance_gyro_rad_s: 0.5      # [rad/s] true foot |omega| below which a sample counts as stance
  integral_weight: 0          # drift term (regress_trainer.hpp); 1.0 tried on walk: unstable, RMSE 3.95 vs 1.95
  max_train_seconds: 0        # [s] wall-clock cap per model (0: none; a cap makes results load-dependent)
  threads: 1
  max_train_windows: 0        # per gait, evenly spaced (0: all); pooled gets the union
  # Per-gait models fine-tuned from the pooled model (which is then trained first, also without
  # --pooled) at lr x finetune_lr_scale. Measured on the full dataset (held-out test recordings,
  # acc m/s^2 / gyro deg/s, per-gait vs pooled): walk 1.89/10.9 vs 1.96/12.8, run 3.79/29.4 vs
  # 3.89/30.7, uphill 1.68/12.7 vs 1.72/13.1, downhill 1.47/10.8 vs 1.61/12.7. From scratch
  # (false) the per-gait models won on 2 of 4 gaits (uphill gyro 17.5, walk a tie).
  init_from_pooled: true
  finetune_lr_scale: 0.3
ridge:
  lambdas: [0.00001, 0.0001, 0.001, 0.01, 0.1, 1, 10]
  max_windows: 3000
stance_detector:
  window: 9                   # [samples] moving average of |omega| (45 ms at 200 Hz)
