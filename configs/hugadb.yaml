# HuGaDB thigh -> foot check of the virtual-IMU regressor (vins_hugadb_regress).
# Same architecture and training as configs/virtual_imu.yaml, sized for ~58.8 Hz windows.
# Hyperparameters chosen on the validation files (subject 17) only; the "-Test" files were
# not used for any choice. Across subjects the model overfits within 1-2 epochs without the
# regularization below (dropout, weight decay, augmentation).
model:
  channels: 32
  blocks: 3
  kernel: 5
  downsample: 2
  gru_hidden: 64
  gru_layers: 1
  dropout: 0.3
train:
  epochs: 8                   # cosine decay over 8 epochs; best validation loss kept
  batch_size: 32
  lr: 0.002
  weight_decay: 0.05          # AdamW, decoupled
  patience: 4
  seed: 0
  stance_weight: 1.0          # low-motion samples of a walking foot
  stance_gyro_rad_s: 0.5      # [rad/s]
  max_train_seconds: 420      # [s] cap on a shared 2-core machine
  threads: 2
augment:                      # training batches only (AugmentRegressBatch)
  probability: 1.0
  noise_acc: 0.1              # [m/s^2] white noise, thigh input
  noise_gyro: 0.02            # [rad/s]
  bias_acc: 0.2               # [m/s^2] per-window offset, thigh input
  bias_gyro: 0.02             # [rad/s]
  rotation_deg: 15            # [deg] thigh mounting rotation (subjects differ by ~10 deg)
  time_scale: 0.1             # cadence +-10 %: thigh, foot and mask resampled together
ridge:
  lambdas: [0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100]   # per channel, on validation
  max_windows: 0              # all training windows
hugadb:
  window: 64                  # [samples] ~1.1 s
  stride: 16
  rate_hz: 58.8
  input: thigh
  output: foot
  sides: [right, left]
  test_marker: "-Test"
  val_files: [HuGaDB_v1_walking_17_00.csv, HuGaDB_v1_walking_17_02.csv]
  # Left leg mirrored into the right leg's frame (y lateral: acc y, gyro x and z flip), so that
  # one mapping serves both legs; without it the pooled ridge loses most of its gyro accuracy.
  left_mirror: [1, -1, 1, -1, 1, -1]
